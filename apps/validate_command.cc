// `flightid validate`: identified derivatives and modes against a reference
// table.
#include <gflags/gflags.h>

#include <iostream>
#include <memory>

#include "command.h"
#include "commands.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/validate_pipeline.h"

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

int RunValidate(const ValidateCommand& c,
                std::ostream& out,
                std::ostream& err) {
  if (c.estimates.empty() || c.reference.empty()) {
    err << "flightid validate: usage: flightid validate --estimates=DIR "
           "--reference=table.csv\n";
    return kExitBadInput;
  }
  const ValidationOptions options{c.sigma_limit};
  std::string why;
  if (!options.IsValid(&why)) {
    err << "flightid validate: --sigma_limit: " << why << "\n";
    return kExitBadInput;
  }
  return Guarded("validate", err, [&]() -> int {
    // DIR locked before the fit is read: the validation joins the set it
    // was made from.
    const std::unique_ptr<OutputFolder> folder =
        AmendFitFolder(c.estimates, "validate", "--estimates");
    const FittedModel fitted = LoadFittedModel(c.estimates);
    const FitValidation v = ValidateFit(fitted, c.reference, options);
    folder->Write("validation.json", v.report.ToJson(c.estimates));
    ReportOptions report;
    report.reference = c.reference;
    report.sigma_limit = c.sigma_limit;
    const bool rewrote = RewriteReport(fitted, report, folder.get());
    folder->Commit();
    out << v.report.FormatText();
    out << "wrote " << c.estimates << "/validation.json"
        << (rewrote ? ", report.html and report.md (with the validation)" : "")
        << "\n";
    return v.report.failed() == 0 ? kExitOk : kExitFailure;
  });
}

namespace {
int ValidateFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid validate: unexpected argument '" << positional[0]
              << "'\n";
    return kExitBadInput;
  }
  return RunValidate({FLAGS_estimates, FLAGS_reference, FLAGS_sigma_limit},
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
