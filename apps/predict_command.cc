// `flightid predict`: the identified model against maneuvers not used in the
// fit.
#include <gflags/gflags.h>

#include <iostream>
#include <memory>

#include "command.h"
#include "commands.h"
#include "flightid/core/output_set.h"
#include "flightid/io/fit_files.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/predict_pipeline.h"

DECLARE_string(parameters);  // shared_flags.cc

namespace flightid::apps {

int RunPredict(const PredictCommand& c, std::ostream& out, std::ostream& err) {
  if (c.experiment.empty() || c.parameters.empty()) {
    err << "flightid predict: usage: flightid predict <experiment.yaml> "
           "--parameters=DIR\n";
    return kExitBadInput;
  }
  return Guarded("predict", err, [&]() -> int {
    // DIR locked before the fit is read: the prediction joins the set it
    // was made from.
    const std::unique_ptr<OutputFolder> folder =
        AmendFitFolder(c.parameters, "predict", "--parameters");
    const FittedModel fitted = LoadFittedModel(c.parameters);
    const Experiment e = LoadExperiment(c.experiment);
    const PredictionSummary p = PredictWithFit(fitted, e);
    ReportOptions report;
    report.prediction_experiment = c.experiment;
    const bool rewrote = RewriteReport(fitted, report, folder.get());
    folder->Write("prediction.json",
                  io::PredictionJson(c.experiment, p.parameters_not_given,
                                     p.fits, c.parameters));
    folder->Commit();
    out << "prediction of " << c.experiment << " with the estimates of "
        << c.parameters << "\n"
        << FormatPrediction(p) << "wrote " << c.parameters << "/prediction.json"
        << (rewrote ? ", report.html and report.md (with the prediction)" : "")
        << "\n";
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
  return RunPredict({positional[0], FLAGS_parameters}, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(predict,
                          "predict",
                          "fly the identified model through maneuvers not used "
                          "in the fit and report the fit metrics",
                          "flightid predict <experiment.yaml> --parameters=DIR",
                          __FILE__,
                          &PredictFromFlags,
                          {"parameters"});

}  // namespace flightid::apps
