// `flightid demo`: the main job on the bundled data, what `make demo` runs.
//   1. fit the NT-33A longitudinal 3-2-1-1 and the lateral doublets
//      (flight-test-like logs with sensor noise, datasets/flights/) by output
//      error;
//   2. validate the estimates against the NT-33A reference table (NASA
//      CR-2144) and compare the identified short-period, phugoid, roll, spiral
//      and Dutch-roll modes with the published ones;
//   3. predict a maneuver not used in the fit (an elevator multisine) with the
//      identified model;
//   4. write the HTML reports.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"

DEFINE_string(datasets, "datasets", "The bundled datasets folder.");
DEFINE_string(demo_out,
              "build/demo",
              "Folder for the demo's fit results and reports.");

namespace flightid::apps {

int RunDemo(const DemoCommand& c, std::ostream& out, std::ostream& err) {
  const std::string reference = c.datasets + "/aircraft/nt33a/derivatives.csv";
  const struct {
    const char* name;
    const char* experiment;
  } jobs[] = {
      {"longitudinal", "/experiments/nt33a-longitudinal/experiment.yaml"},
      {"lateral", "/experiments/nt33a-lateral/experiment.yaml"}};
  out << "flightid demo: NT-33A (NASA CR-2144, flight condition 1), two "
         "flight-test-like maneuvers\n";
  int status = kExitOk;
  for (const auto& job : jobs) {
    const std::string dir = c.out + "/" + job.name;
    out << "\n=== " << job.name << ": flightid fit " << c.datasets
        << job.experiment << " --out=" << dir << "\n";
    FitCommand fit;
    fit.experiment = c.datasets + job.experiment;
    fit.out = dir;
    const int fitted = RunFit(fit, out, err);
    if (fitted == kExitBadInput) return fitted;
    out << "\n=== " << job.name << ": flightid validate --estimates=" << dir
        << " --reference=" << reference << "\n";
    const int validated = RunValidate({dir, reference, 3.0}, out, err);
    if (validated == kExitBadInput) return validated;
    if (fitted != kExitOk || validated != kExitOk) status = kExitFailure;
    if (std::string(job.name) == "longitudinal") {
      const std::string prediction =
          c.datasets +
          "/experiments/nt33a-longitudinal-multisine/experiment.yaml";
      out << "\n=== " << job.name << ": flightid predict " << prediction
          << " --parameters=" << dir << "\n";
      if (RunPredict({prediction, dir}, out, err) != kExitOk)
        status = kExitFailure;
    }
    if (RunReport({dir, "", ""}, out, err) != kExitOk) return kExitBadInput;
  }
  out << "\nopen " << c.out << "/longitudinal/report.html and " << c.out
      << "/lateral/report.html in a browser\n";
  return status;
}

namespace {
int DemoFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid demo: takes no arguments (flags: --datasets, "
                 "--demo_out)\n";
    return kExitBadInput;
  }
  return RunDemo({FLAGS_datasets, FLAGS_demo_out}, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    demo,
    "demo",
    "the main job on the bundled data: fit, validate against the reference "
    "table, report",
    "flightid demo [--datasets=datasets] [--demo_out=build/demo]",
    __FILE__,
    &DemoFromFlags);

}  // namespace flightid::apps
