// `flightid predict`: the identified model against maneuvers not used in the
// fit.
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>

#include "command.h"
#include "fit_command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/identify/prediction.h"
#include "flightid/report/fit_report.h"
#include "flightid/validate/validation.h"

DEFINE_string(parameters,
              "",
              "Output folder of the fit whose estimates are flown (DIR of "
              "'flightid fit --out=DIR').");

namespace flightid::apps {

int RunPredict(const std::string& experiment_file,
               const std::string& fit_dir,
               std::ostream& out,
               std::ostream& err) {
  if (experiment_file.empty() || fit_dir.empty()) {
    err << "flightid predict: usage: flightid predict <experiment.yaml> "
           "--parameters=DIR\n";
    return kExitBadInput;
  }
  return Guarded("predict", err, [&]() -> int {
    const FitResult fit = ReadFitResult(fit_dir);
    const Experiment e = LoadExperiment(experiment_file);
    std::map<std::string, double> values;
    for (const auto& p : fit.estimates) {
      if (p.kind == "parameter") values[p.name] = p.value;
    }
    const PredictionSummary p = Predict(e, values);
    WriteFilesAtomically(
        {{fit_dir + "/prediction.json", PredictionJson(e, fit_dir, p)}});
    out << "prediction of " << experiment_file << " with the estimates of "
        << fit_dir << "\n";
    char b[200];
    std::snprintf(b, sizeof(b),
                  "  %-12s %-8s %8s %12s %-7s %8s %8s %10s %14s\n", "segment",
                  "output", "samples", "rms", "unit", "Theil", "R^2",
                  "white (%)", "max |r(v,u)|");
    out << b;
    for (const auto& f : p.fits) {
      std::snprintf(
          b, sizeof(b),
          "  %-12s %-8s %8d %12.4g %-7s %8.4f %8.4f %10.0f %8.3f %s\n",
          f.segment.c_str(), f.output.c_str(), f.samples, f.rms, f.unit.c_str(),
          f.theil, f.r_squared, 100 * f.whiteness_outside,
          f.max_input_correlation, f.most_correlated_input.c_str());
      out << b;
    }
    if (!p.parameters_not_given.empty()) {
      out << "  kept at the model file's values (not in the fit):";
      for (const auto& n : p.parameters_not_given) out << " " << n;
      out << "\n";
    }
    out << "wrote " << fit_dir << "/prediction.json\n";
    return kExitOk;
  });
}

namespace {
int PredictFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid predict: usage: flightid predict <experiment.yaml> "
                 "--parameters=DIR\n";
    return kExitBadInput;
  }
  return RunPredict(positional[0], FLAGS_parameters, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(predict,
                          "predict",
                          "fly the identified model through maneuvers not used "
                          "in the fit and report the fit metrics",
                          "flightid predict <experiment.yaml> --parameters=DIR",
                          __FILE__,
                          &PredictFromFlags);

}  // namespace flightid::apps
