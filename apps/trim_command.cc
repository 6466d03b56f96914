// `flightid trim`: the operating point of a model file by nonlinear least
// squares (flightid/trim/model_trim.h), and with --linearize the linear model
// and its modes there.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "flightid/io/model_file.h"
#include "flightid/models/linearize.h"
#include "flightid/modes/aircraft_modes.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/report/mode_report.h"
#include "flightid/trim/model_trim.h"

DEFINE_string(given,
              "",
              "State and input values, SI, comma-separated name=value: the "
              "fixed ones, and the start of the free ones (others are 0).");
DEFINE_string(free, "", "States and inputs to solve for, comma-separated.");
DEFINE_string(
    zero,
    "",
    "State derivatives that must vanish, e.g. V_dot,alpha_dot,q_dot.");
DEFINE_string(
    hold,
    "",
    "Outputs to hold, SI, comma-separated name=value (e.g. V=104.67).");
DEFINE_string(operating_point,
              "",
              "Also write the trimmed states and inputs as a table "
              "(name,value,unit: flightid linearize --at reads it).");
DEFINE_bool(linearize,
            false,
            "Also linearize the model at the trim point and print its modes.");
DECLARE_string(parameters);  // shared_flags.cc

namespace flightid::apps {

int RunTrim(const TrimCommand& c, std::ostream& out, std::ostream& err) {
  if (c.model.empty() && c.parameters.empty()) {
    err << "flightid trim: usage: flightid trim <model.yaml> "
           "--free=a,b --zero=x_dot,... [--given=n=v,...] "
           "[--hold=output=v,...] [--operating_point=<csv>] [--linearize] "
           "[--parameters=DIR]\n";
    return kExitBadInput;
  }
  return Guarded("trim", err, [&]() -> int {
    TrimOptions options;  // the flags first: a bad flag is reported before
                          // the file
    options.given = NameValues("given", c.given);
    options.hold = NameValues("hold", c.hold);
    options.free = SplitList(c.free);
    options.zero = SplitList(c.zero);
    const ModelAtValues m = LoadModelAtValues(c.model, c.parameters);
    const CompiledModel& model = *m.model;
    const std::vector<double>& values = m.values;
    const std::string& source = m.description;
    const TrimSummary t = TrimModel(model, values, options);
    out << "trim of " << source << " (" << t.iterations
        << " iterations): residual " << t.residual_norm << " (SI)\n"
        << FormatTrim(model, t);
    if (!t.IsSolutionUsable()) {
      err << "flightid trim: " << t.message << "\n";
      return kExitFailure;
    }
    if (!c.operating_point.empty()) {
      WriteOutputFiles("trim", {{c.operating_point, "--operating_point",
                                 OperatingPointTable(model, t, source)}});
      out << "wrote " << c.operating_point << "\n";
    }
    if (c.linearize) {
      const StateSpaceModel ss = LinearizeModel(model, values, t.x, t.u);
      out << "\n"
          << FormatModesText(AnalyzeStateSpaceModes(ss, source + " at trim"),
                             ModeReportOptions());
    }
    return kExitOk;
  });
}

namespace {
int TrimFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() > 1) {
    std::cerr << "flightid trim: expected one model file\n";
    return kExitBadInput;
  }
  TrimCommand c;
  c.model = positional.empty() ? "" : positional[0];
  c.given = FLAGS_given;
  c.free = FLAGS_free;
  c.zero = FLAGS_zero;
  c.hold = FLAGS_hold;
  c.operating_point = FLAGS_operating_point;
  c.linearize = FLAGS_linearize;
  c.parameters = FLAGS_parameters;
  return RunTrim(c, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    trim,
    "trim",
    "the operating point of a model file, and its modes there (--linearize)",
    "flightid trim <model.yaml> --free=... --zero=... [--given=...] "
    "[--hold=...] [--operating_point=<csv>] [--linearize] [--parameters=DIR]",
    __FILE__,
    &TrimFromFlags,
    {"parameters"});

}  // namespace flightid::apps
