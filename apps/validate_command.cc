// `flightid validate`: identified derivatives and modes against a reference
// table.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/validate/validation.h"

DEFINE_string(
    estimates,
    "",
    "Output folder of 'flightid fit --out=DIR' (reads DIR/fit.json).");
DEFINE_string(
    reference,
    "",
    "Reference table (CSV name,value,unit[,note][,sigma][,tolerance]).");
DEFINE_double(
    sigma_limit,
    3.0,
    "Pass when |estimate - reference| is below this many combined sigma "
    "(a table's tolerance column overrides it for its rows).");

namespace flightid::apps {

int RunValidate(const std::string& estimates,
                const std::string& reference,
                double sigma_limit,
                std::ostream& out,
                std::ostream& err) {
  if (estimates.empty() || reference.empty()) {
    err << "flightid validate: usage: flightid validate --estimates=DIR "
           "--reference=table.csv\n";
    return kExitBadInput;
  }
  if (!(sigma_limit > 0)) {
    err << "flightid validate: --sigma_limit must be positive\n";
    return kExitBadInput;
  }
  return Guarded("validate", err, [&]() -> int {
    const ValidationReport report =
        Validate(ReadFitResult(estimates), reference, sigma_limit);
    WriteFilesAtomically({{estimates + "/validation.json", report.ToJson()}});
    out << report.FormatText();
    out << "wrote " << estimates << "/validation.json\n";
    return report.failed() == 0 ? kExitOk : kExitFailure;
  });
}

namespace {
int ValidateFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid validate: unexpected argument '" << positional[0]
              << "'\n";
    return kExitBadInput;
  }
  return RunValidate(FLAGS_estimates, FLAGS_reference, FLAGS_sigma_limit,
                     std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    validate,
    "validate",
    "compare identified derivatives and modes with a reference table (exit 1 "
    "if any fails)",
    "flightid validate --estimates=DIR --reference=table.csv [--sigma_limit=3]",
    __FILE__,
    &ValidateFromFlags);

}  // namespace flightid::apps
