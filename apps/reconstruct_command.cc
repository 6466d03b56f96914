// `flightid reconstruct`: flight-path reconstruction (the data-compatibility
// check) of an experiment on a kinematic model, and the corrected log.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"
#include "flightid/pipeline/reconstruct_pipeline.h"

DECLARE_string(out);  // shared_flags.cc
DECLARE_bool(quiet);  // shared_flags.cc

namespace flightid::apps {

int RunReconstruct(const ReconstructCommand& c,
                   std::ostream& out,
                   std::ostream& err) {
  if (c.experiment.empty()) {
    err << "flightid reconstruct: give the experiment file: flightid "
           "reconstruct experiment.yaml --out=DIR\n";
    return kExitBadInput;
  }
  return Guarded("reconstruct", err, [&]() -> int {
    const Experiment experiment = LoadExperiment(c.experiment);
    FitPipelineOptions options;
    options.fit = experiment.spec.fit;
    options.threads = c.threads;
    const ReconstructionSummary r = ReconstructFlightPath(experiment, options);
    std::vector<std::string> inputs = {c.experiment,
                                       experiment.spec.model_file};
    for (const auto& d : experiment.spec.data) {
      for (const auto& f : d.Files()) inputs.push_back(f);
    }
    if (!c.out.empty()) WriteReconstructionFolder(r, c.out, inputs);
    if (c.quiet) {
      out << r.fit.BriefReport() << "\n";
    } else {
      out << r.fit.log << r.fit.FullReport() << r.Note();
      if (!c.out.empty())
        out << "wrote " << c.out
            << "/log.csv (the corrected channels), reconstruction.txt, "
               "fit.json, estimates.csv, timehistories.csv\n";
    }
    return r.fit.converged() ? kExitOk : kExitFailure;
  });
}

namespace {
int ReconstructFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid reconstruct: expected one experiment file "
                 "(flightid reconstruct experiment.yaml --out=DIR)\n";
    return kExitBadInput;
  }
  ReconstructCommand c;
  c.experiment = positional[0];
  c.out = FLAGS_out;
  c.quiet = FLAGS_quiet;
  return RunReconstruct(c, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    reconstruct,
    "reconstruct",
    "flight-path reconstruction: fit a kinematic model driven by the IMU to "
    "the air data, attitude and altitude (sensor biases, scale factors, "
    "delays) and write the corrected log (--out=DIR, --quiet as for fit)",
    "flightid reconstruct <experiment.yaml> [--out=DIR] [--quiet]",
    __FILE__,
    &ReconstructFromFlags,
    {"out", "quiet"});

}  // namespace flightid::apps
