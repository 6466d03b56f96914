#include "fit_command.h"

#include <gflags/gflags.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/identify/equation_error.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/prediction.h"
#include "flightid/identify/stepwise_regression.h"
#include "flightid/report/fit_report.h"

DEFINE_string(
    out,
    "",
    "Folder for estimates.csv, fit.json and timehistories.csv (written "
    "atomically: complete or not at all). Empty: print the summary only.");
DEFINE_bool(quiet, false, "Print only the one-line summary.");
DEFINE_bool(report, false, "Also write DIR/report.html (needs --out).");

namespace flightid::apps {

int RunFit(const FitOptions& options, std::ostream& out, std::ostream& err) {
  if (options.experiment.empty()) {
    err << "flightid fit: give the experiment file: flightid fit "
           "experiment.yaml --out=DIR\n";
    return kExitBadInput;
  }
  return Guarded("fit", err, [&]() -> int {
    Experiment experiment = LoadExperiment(options.experiment);
    const io::FitSpec& fit = experiment.spec.fit;
    OutputErrorSummary summary;
    if (fit.method == "stepwise_regression") {
      // Choose the terms, then estimate the chosen model by equation error
      // with the others fixed at 0.
      const StepwiseResult chosen =
          SelectTermsStepwise(experiment, {fit.f_in, fit.f_out});
      out << FormatStepwise(chosen);
      experiment = WithoutDroppedTerms(experiment, chosen);
    }
    const bool regression =
        fit.method == "equation_error" || fit.method == "stepwise_regression";
    if (regression || fit.start_values == "equation_error") {
      summary = EstimateEquationError(experiment);
      // Fly the equation-error estimates through the data: time histories and
      // fit metrics.
      std::map<std::string, double> values;
      for (const auto& p : summary.estimates) values[p.name] = p.value;
      if (regression) {
        summary.method = fit.method;
        const PredictionSummary flown = Predict(experiment, values);
        summary.model_outputs = flown.model_outputs;
        summary.fits = flown.fits;
        summary.output_names = flown.output_names;
        summary.output_units = flown.output_units;
        // R of the flown estimates (the regression's own residuals are per
        // state equation).
        summary.noise_variance = Eigen::VectorXd::Zero(
            static_cast<Eigen::Index>(flown.output_names.size()));
        Eigen::Index samples = 0;
        for (size_t g = 0; g < experiment.segments.size(); ++g) {
          summary.noise_variance +=
              (experiment.segments[g].measured - flown.model_outputs[g])
                  .colwise()
                  .squaredNorm()
                  .transpose();
          samples += experiment.segments[g].measured.rows();
        }
        summary.noise_variance /= static_cast<double>(samples);
      } else {
        out << "start values from equation error (" << summary.estimates.size()
            << " parameters)\n";
        ModelDefinition def = experiment.model->definition();
        for (auto& p : def.parameters) p.value = values[p.name];
        experiment.model = std::make_shared<const CompiledModel>(def);
      }
    }
    if (fit.method == "output_error") {
      OutputErrorOptions oe = OutputErrorOptionsFromExperiment(experiment);
      // Several maneuvers: Ceres evaluates their residual blocks on every
      // core (bench/RESULTS.md, BM_FitManeuversAllCores). `batch` runs whole
      // fits in parallel instead and asks for one thread each.
      if (experiment.segments.size() > 1) {
        oe.solver.num_threads =
            options.threads > 0
                ? options.threads
                : std::max(
                      1, static_cast<int>(std::thread::hardware_concurrency()));
      }
      summary = EstimateOutputError(experiment, oe);
    }
    if (!options.out.empty()) {
      const std::string dir = options.out + "/";
      WriteFilesAtomically(
          {{dir + "estimates.csv", EstimatesCsv(summary)},
           {dir + "fit.json", FitJson(experiment, summary)},
           {dir + "timehistories.csv", TimeHistoriesCsv(experiment, summary)}});
    }
    out << (options.quiet ? summary.BriefReport() + "\n"
                          : summary.FullReport());
    if (!options.out.empty() && !options.quiet) {
      out << "wrote " << options.out
          << "/estimates.csv, fit.json, timehistories.csv\n";
    }
    if (options.report) {
      if (options.out.empty()) {
        err << "flightid fit: --report needs --out=DIR\n";
        return kExitBadInput;
      }
      const int code = WriteReport(options.out, "", out, err);
      if (code != kExitOk) return code;
    }
    return summary.converged ? kExitOk : kExitFailure;
  });
}

int RunCheck(const std::string& experiment,
             std::ostream& out,
             std::ostream& err) {
  if (experiment.empty()) {
    err << "flightid check: give the experiment file: flightid check "
           "experiment.yaml\n";
    return kExitBadInput;
  }
  return Guarded("check", err, [&]() -> int {
    out << DescribeExperiment(LoadExperiment(experiment))
        << "ok: model, data and channel map are consistent\n";
    return kExitOk;
  });
}

namespace {

int FitFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid fit: expected one experiment file (flightid fit "
                 "experiment.yaml --out=DIR)\n";
    return kExitBadInput;
  }
  return RunFit({positional[0], FLAGS_out, FLAGS_quiet, FLAGS_report},
                std::cout, std::cerr);
}

int CheckFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid check: expected one experiment file (flightid check "
                 "experiment.yaml)\n";
    return kExitBadInput;
  }
  return RunCheck(positional[0], std::cout, std::cerr);
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    fit,
    "fit",
    "estimate the free parameters of a model from flight data (output error, "
    "equation error, stepwise regression)",
    "flightid fit <experiment.yaml> [--out=DIR] [--report] [--quiet]",
    __FILE__,
    &FitFromFlags);
// `check` takes no flags of its own; its help lists none.
FLIGHTID_REGISTER_COMMAND(
    check,
    "check",
    "validate an experiment's model, data and channel map without fitting",
    "flightid check <experiment.yaml>",
    "check (no flags)",
    &CheckFromFlags);

}  // namespace flightid::apps
