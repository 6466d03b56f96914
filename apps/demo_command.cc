// `flightid demo`: the main job on the bundled data, what `make demo` runs.
//   1. fit the NT-33A longitudinal 3-2-1-1 and the lateral doublets
//   (flight-test-like logs
//      with sensor noise, datasets/flights/) by output error;
//   2. validate the estimates against the NT-33A reference table (NASA CR-2144)
//   and compare the
//      identified short-period, phugoid, roll, spiral and Dutch-roll modes with
//      the published ones;
//   3. predict a maneuver not used in the fit (an elevator multisine) with the
//   identified model;
//   4. write the HTML reports.
#include <gflags/gflags.h>

#include <iostream>
#include <sstream>

#include "command.h"
#include "fit_command.h"

DEFINE_string(datasets, "datasets", "The bundled datasets folder.");
DEFINE_string(demo_out,
              "build/demo",
              "Folder for the demo's fit results and reports.");

namespace flightid::apps {
namespace {

int RunDemo(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid demo: takes no arguments (flags: --datasets, "
                 "--demo_out)\n";
    return kExitBadInput;
  }
  const std::string reference =
      FLAGS_datasets + "/aircraft/nt33a/derivatives.csv";
  const struct {
    const char* name;
    const char* experiment;
  } jobs[] = {
      {"longitudinal", "/experiments/nt33a-longitudinal/experiment.yaml"},
      {"lateral", "/experiments/nt33a-lateral/experiment.yaml"}};
  std::cout << "flightid demo: NT-33A (NASA CR-2144, flight condition 1), two "
               "flight-test-like maneuvers\n";
  int status = kExitOk;
  for (const auto& job : jobs) {
    const std::string out = FLAGS_demo_out + "/" + job.name;
    std::cout << "\n=== " << job.name << ": flightid fit " << FLAGS_datasets
              << job.experiment << " --out=" << out << "\n";
    const int fit = RunFit({FLAGS_datasets + job.experiment, out, false, false},
                           std::cout, std::cerr);
    if (fit == kExitBadInput) return fit;
    std::cout << "\n=== " << job.name
              << ": flightid validate --estimates=" << out
              << " --reference=" << reference << "\n";
    const int validate = RunValidate(out, reference, 3.0, std::cout, std::cerr);
    if (validate == kExitBadInput) return validate;
    if (fit != kExitOk || validate != kExitOk) status = kExitFailure;
    if (std::string(job.name) == "longitudinal") {
      const std::string prediction =
          FLAGS_datasets +
          "/experiments/nt33a-longitudinal-multisine/experiment.yaml";
      std::cout << "\n=== " << job.name << ": flightid predict " << prediction
                << " --parameters=" << out << "\n";
      if (RunPredict(prediction, out, std::cout, std::cerr) != kExitOk)
        status = kExitFailure;
    }
    if (WriteReport(out, "", std::cout, std::cerr) != kExitOk)
      return kExitBadInput;
  }
  std::cout << "\nopen " << FLAGS_demo_out << "/longitudinal/report.html and "
            << FLAGS_demo_out << "/lateral/report.html in a browser\n";
  return status;
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    demo,
    "demo",
    "the main job on the bundled data: fit, validate against the reference "
    "table, report",
    "flightid demo [--datasets=datasets] [--demo_out=build/demo]",
    __FILE__,
    &RunDemo);

}  // namespace flightid::apps
