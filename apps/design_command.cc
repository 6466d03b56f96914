// `flightid design`: input signals for a flight test (flightid/inputs/
// signals.h), written as CSV, with the frequency band and relative peak factor
// of each.
//  - flightid design <maneuver.yaml> --signals=inputs.csv: the maneuver's
//    inputs (flightid simulate's file);
//  - flightid design --inputs=de,da,dr --band=0.1,2 --period=20 ...: one
//    orthogonal multisine per input, on mutually exclusive harmonics of
//    1/period (input i takes harmonics first + i, first + i + n, ...), each
//    scaled so its peak reaches --limit, phases of minimized peak factor.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/core/units.h"
#include "flightid/simulate/maneuver_file.h"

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
namespace {

// The orthogonal multisines of the flag form.
std::vector<std::pair<std::string, SignalSpec>> MultisinesFromFlags(
    double* duration) {
  std::vector<std::string> names;
  std::stringstream list(FLAGS_inputs);
  for (std::string item; std::getline(list, item, ',');) {
    if (!item.empty()) names.push_back(item);
  }
  double f0 = 0, f1 = 0;
  char comma = 0;
  std::istringstream band(FLAGS_band);
  if (!(band >> f0 >> comma >> f1) || comma != ',' || !(f0 > 0 && f1 > f0))
    throw InputError("--band=" + FLAGS_band +
                     ": give f0,f1 in Hz with 0 < f0 < f1");
  if (!(FLAGS_period > 0)) throw InputError("--period must be positive (s)");
  if (!(FLAGS_limit > 0)) throw InputError("--limit must be positive");
  if (FLAGS_phases != "minimized" && FLAGS_phases != "schroeder")
    throw InputError("--phases=" + FLAGS_phases +
                     ": use minimized or schroeder");
  std::string why;
  const std::optional<Unit> unit = ParseUnit(FLAGS_unit, &why);
  if (!unit) throw InputError("--unit=" + FLAGS_unit + ": " + why);
  const int first = static_cast<int>(std::ceil(f0 * FLAGS_period - 1e-9));
  std::vector<std::pair<std::string, SignalSpec>> signals;
  for (size_t i = 0; i < names.size(); ++i) {
    SignalSpec s;
    s.kind = "multisine";
    s.f0 = f0, s.f1 = f1, s.duration = FLAGS_period;
    s.harmonic_offset = first + static_cast<int>(i);
    s.harmonic_stride = static_cast<int>(names.size());
    s.unit = FLAGS_unit, s.to_si = unit->to_si;
    if (!s.Check(&why))
      throw InputError("input " + names[i] + ": " + why + " (each of the " +
                       std::to_string(names.size()) + " inputs takes every " +
                       std::to_string(names.size()) + "th harmonic)");
    if (FLAGS_phases == "minimized")
      s.phases = MinimizePeakFactor(s, 1.0 / FLAGS_sample_rate);
    s.amplitude =
        AmplitudeForPeak(s, FLAGS_limit * unit->to_si, 0.1 / FLAGS_sample_rate);
    signals.push_back({names[i], s});
  }
  *duration = FLAGS_period;
  return signals;
}

int RunDesign(const std::vector<std::string>& positional) {
  if (positional.size() > 1 || FLAGS_signals.empty() ||
      (positional.empty() == FLAGS_inputs.empty())) {
    std::cerr << "flightid design: usage: flightid design <maneuver.yaml> "
                 "--signals=<inputs.csv>\n"
                 "   or: flightid design --inputs=de,da --band=f0,f1 "
                 "--period=T --limit=L --unit=deg --signals=<inputs.csv>\n";
    return kExitBadInput;
  }
  return Guarded("design", std::cerr, [&]() -> int {
    std::vector<std::pair<std::string, SignalSpec>> signals;
    double duration = 0, rate = FLAGS_sample_rate;
    if (!positional.empty()) {
      const ManeuverSpec m = ReadManeuverFile(positional[0]);
      signals = m.inputs;
      duration = m.duration, rate = m.sample_rate;
      if (signals.empty())
        throw InputError(positional[0], 0, 0, "the maneuver has no inputs");
    } else {
      if (!(FLAGS_sample_rate > 0))
        throw InputError("--sample_rate must be positive (Hz)");
      signals = MultisinesFromFlags(&duration);
    }
    const double dt = 1.0 / rate;
    const int n = static_cast<int>(std::floor(duration * rate + 1e-9)) + 1;
    std::vector<std::vector<double>> columns;
    std::ostringstream report;
    report << "flightid design: " << signals.size() << " input"
           << (signals.size() == 1 ? "" : "s") << ", " << n << " samples at "
           << FormatNumber("%.6g", rate) << " Hz ("
           << FormatNumber("%.6g", duration) << " s)\n";
    for (const auto& [name, s] : signals) {
      columns.push_back(SampleSignal(s, dt, n));
      // The excursion about the offset, in the signal's unit.
      std::vector<double> shape = columns.back();
      for (double& v : shape) v = (v - s.offset) / s.to_si;
      double peak = 0;
      for (double v : shape) peak = std::max(peak, std::abs(v));
      const FrequencyBand band = HalfPowerBand(shape, dt);
      // The peak factor of the active part (from start, SignalLength long).
      std::vector<double> active;
      for (int k = 0; k < n; ++k) {
        const double t = k * dt - s.start;
        if (t >= -1e-9 && t < SignalLength(s) - 1e-9)
          active.push_back(shape[static_cast<size_t>(k)]);
      }
      const std::string unit = s.unit.empty() ? "SI" : s.unit;
      char line[400];
      std::snprintf(line, sizeof(line),
                    "  %-8s %-9s band %.3g-%.3g Hz (-3 dB), peak %.4g %s",
                    name.c_str(), s.kind.c_str(), band.low, band.high, peak,
                    unit.c_str());
      report << line;
      if (s.kind != "step") {
        std::snprintf(line, sizeof(line), ", relative peak factor %.3f",
                      RelativePeakFactor(active));
        report << line;
      }
      if (s.kind == "multisine") {
        // Schroeder's phases over the same window, for comparison.
        SignalSpec schroeder = s;
        schroeder.phases.clear(), schroeder.offset = 0, schroeder.start = 0;
        const std::vector<int> h = MultisineHarmonics(s);
        std::snprintf(
            line, sizeof(line),
            " (Schroeder %.3f); %zu harmonics of %.4g Hz, %.4g-%.4g Hz",
            RelativePeakFactor(
                SampleSignal(schroeder, dt, static_cast<int>(active.size()))),
            h.size(), 1.0 / s.duration, h.front() / s.duration,
            h.back() / s.duration);
        report << line;
      }
      report << "\n";
    }
    std::ostringstream csv;
    csv << "time_s";
    for (const auto& [name, s] : signals)
      csv << "," << name << (s.unit.empty() ? "" : "_" + s.unit);
    csv << "\n";
    for (int k = 0; k < n; ++k) {
      csv << FormatNumber("%.9g", k * dt);
      for (size_t i = 0; i < signals.size(); ++i)
        csv << ","
            << FormatNumber("%.9g", columns[i][static_cast<size_t>(k)] /
                                        signals[i].second.to_si);
      csv << "\n";
    }
    WriteFilesAtomically({{FLAGS_signals, csv.str()}});
    std::cout << report.str() << "wrote " << FLAGS_signals << "\n";
    return kExitOk;
  });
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
    &RunDesign);

}  // namespace flightid::apps
