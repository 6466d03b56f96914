// `flightid trim`: the operating point of a model file by nonlinear least
// squares (flightid/trim/model_trim.h), and with --linearize the linear model
// and its modes there.
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/io/model_file.h"
#include "flightid/models/linearize.h"
#include "flightid/modes/aircraft_modes.h"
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

namespace flightid::apps {
namespace {

int RunTrim(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr
        << "flightid trim: usage: flightid trim <model.yaml> "
           "--free=a,b --zero=x_dot,... [--given=n=v,...] "
           "[--hold=output=v,...] [--operating_point=<csv>] [--linearize]\n";
    return kExitBadInput;
  }
  return Guarded("trim", std::cerr, [&]() -> int {
    TrimSpec spec;  // the flags first: a bad flag is reported before the file
    spec.given = NameValues("given", FLAGS_given);
    spec.hold = NameValues("hold", FLAGS_hold);
    spec.free = SplitList(FLAGS_free);
    spec.zero = SplitList(FLAGS_zero);
    const CompiledModel model(io::ReadModelFile(positional[0]));
    std::vector<double> parameters;
    for (const auto& p : model.definition().parameters)
      parameters.push_back(p.value);
    const TrimResult t = TrimModel(model, parameters, spec);
    const ModelDefinition& d = model.definition();
    std::cout << "trim of " << positional[0] << " (" << t.iterations
              << " iterations): residual " << t.residual_norm << " (SI)\n";
    char b[160];
    auto row = [&](const DeclaredQuantity& q, double v, const char* kind) {
      bool solved = false;
      for (const auto& f : spec.free) solved = solved || f == q.name;
      std::snprintf(b, sizeof(b), "  %-8s %-10s %16.9g  %-8s %s\n", kind,
                    q.name.c_str(), v, q.DisplayUnit().c_str(),
                    solved ? "(solved)" : "");
      std::cout << b;
    };
    for (size_t i = 0; i < d.states.size(); ++i)
      row(d.states[i], t.x[i], "state");
    for (size_t i = 0; i < d.inputs.size(); ++i)
      row(d.inputs[i], t.u[i], "input");
    for (size_t i = 0; i < d.outputs.size(); ++i)
      row(d.outputs[i], t.y[i], "output");
    if (!t.converged || t.residual_norm > 1e-6) {
      std::cerr << "flightid trim: no trim found (residual " << t.residual_norm
                << "): change the start values (--given) or the free "
                   "variables\n";
      return kExitFailure;
    }
    if (!FLAGS_operating_point.empty()) {
      std::string table = "name,value,unit,note\n# trim of " + positional[0] +
                          " (flightid trim), residual " +
                          FormatNumber("%.3g", t.residual_norm) + " SI\n";
      auto add = [&](const DeclaredQuantity& q, double v, const char* kind) {
        table += q.name + "," + FormatNumber("%.17g", v) + "," +
                 q.DisplayUnit() + "," + kind + "\n";
      };
      for (size_t i = 0; i < d.states.size(); ++i)
        add(d.states[i], t.x[i], "state");
      for (size_t i = 0; i < d.inputs.size(); ++i)
        add(d.inputs[i], t.u[i], "input");
      WriteFilesAtomically({{FLAGS_operating_point, table}});
      std::cout << "wrote " << FLAGS_operating_point << "\n";
    }
    if (FLAGS_linearize) {
      const StateSpaceModel ss = LinearizeModel(model, parameters, t.x, t.u);
      std::cout << "\n"
                << FormatModesText(
                       AnalyzeStateSpaceModes(ss, positional[0] + " at trim"),
                       ModeReportOptions());
    }
    return kExitOk;
  });
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    trim,
    "trim",
    "the operating point of a model file, and its modes there (--linearize)",
    "flightid trim <model.yaml> --free=... --zero=... [--given=...] "
    "[--hold=...] [--operating_point=<csv>] [--linearize]",
    __FILE__,
    &RunTrim);

}  // namespace flightid::apps
