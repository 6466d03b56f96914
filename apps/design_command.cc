// `flightid design`: input signals for a flight test
// (flightid/pipeline/design_pipeline.h), written as CSV, with the frequency
// band and relative peak factor of each.
//  - flightid design <maneuver.yaml> --signals=inputs.csv: the maneuver's
//    inputs (flightid simulate's file);
//  - flightid design --inputs=de,da,dr --band=0.1,2 --period=20 ...: one
//    orthogonal multisine per input, on mutually exclusive harmonics of
//    1/period, each scaled so its peak reaches --limit, phases of minimized
//    peak factor.
#include <gflags/gflags.h>

#include <iostream>
#include <sstream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/design_pipeline.h"

DEFINE_string(signals,
              "",
              "Output CSV: time_s, then one column per input in its unit.");
DEFINE_string(inputs,
              "",
              "Without a maneuver file: the inputs to excite at once, "
              "comma-separated (one multisine each).");
DEFINE_string(band, "0.1,2", "Multisine band f0,f1 in Hz.");
DEFINE_double(period,
              20.0,
              "Multisine period in s: the harmonics are multiples of "
              "1/period.");
DEFINE_double(sample_rate, 50.0, "Sample rate of the signals, Hz.");
DEFINE_double(limit, 1.0, "Peak of each multisine, in --unit.");
DEFINE_string(unit, "deg", "Unit of the signals (deg, rad, N, ...).");
DEFINE_string(phases,
              "minimized",
              "Multisine phases: minimized (relative peak factor) or "
              "schroeder.");

namespace flightid::apps {

int RunDesign(const DesignCommand& c, std::ostream& out, std::ostream& err) {
  if (c.signals.empty() || c.maneuver.empty() == c.inputs.empty()) {
    err << "flightid design: usage: flightid design <maneuver.yaml> "
           "--signals=<inputs.csv>\n"
           "   or: flightid design --inputs=de,da --band=f0,f1 "
           "--period=T --limit=L --unit=deg --signals=<inputs.csv>\n";
    return kExitBadInput;
  }
  return Guarded("design", err, [&]() -> int {
    DesignSummary design;
    if (!c.maneuver.empty()) {
      design = DesignManeuverInputs(ReadManeuverFile(c.maneuver));
    } else {
      MultisineDesignOptions o;
      o.inputs = SplitList(c.inputs);
      char comma = 0;
      std::istringstream band(c.band);
      if (!(band >> o.f0_hz >> comma >> o.f1_hz) || comma != ',' || !band.eof())
        throw InputError("--band=" + c.band + ": give f0,f1 in Hz");
      o.period_s = c.period;
      o.sample_rate_hz = c.sample_rate;
      o.limit = c.limit;
      o.unit = c.unit;
      if (c.phases != "minimized" && c.phases != "schroeder")
        throw InputError("--phases=" + c.phases +
                         ": use minimized or schroeder");
      o.minimize_peak_factor = c.phases == "minimized";
      design = DesignMultisines(o);
    }
    WriteOutputFiles("design", {{c.signals, "--signals", design.Csv()}});
    out << design.Report() << "wrote " << c.signals << "\n";
    return kExitOk;
  });
}

namespace {
int DesignFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() > 1) {
    std::cerr << "flightid design: expected at most one maneuver file\n";
    return kExitBadInput;
  }
  DesignCommand c;
  c.maneuver = positional.empty() ? "" : positional[0];
  c.signals = FLAGS_signals;
  c.inputs = FLAGS_inputs;
  c.band = FLAGS_band;
  c.period = FLAGS_period;
  c.sample_rate = FLAGS_sample_rate;
  c.limit = FLAGS_limit;
  c.unit = FLAGS_unit;
  c.phases = FLAGS_phases;
  return RunDesign(c, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    design,
    "design",
    "input signals for a flight test (multisines of minimized peak factor, "
    "3-2-1-1, doublets, sweeps) as CSV, with their band and peak factor",
    "flightid design <maneuver.yaml> --signals=<inputs.csv> | flightid design "
    "--inputs=de,da --band=f0,f1 --period=T --limit=L --signals=<inputs.csv>",
    __FILE__,
    &DesignFromFlags);

}  // namespace flightid::apps
