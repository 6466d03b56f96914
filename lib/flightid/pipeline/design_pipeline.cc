#include "flightid/pipeline/design_pipeline.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/units.h"

namespace flightid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A design longer than this many samples is refused before it is sampled
// (10^7 samples: 80 MB per input).
constexpr double kMaxSamples = 1e7;

// The number of samples of a record, refused before anything is sampled when
// it exceeds kMaxSamples.
int SampleCount(double duration, double rate) {
  const double count = std::floor(duration * rate + 1e-9) + 1;
  if (!(count <= kMaxSamples)) {
    throw InputError(
        "design: " + FormatNumber("%.3g", count) + " samples (" +
        FormatNumber("%.6g", duration) + " s at " + FormatNumber("%.6g", rate) +
        " Hz) are over the limit of " + FormatNumber("%.0e", kMaxSamples) +
        ": shorten the record or lower the sample rate");
  }
  return static_cast<int>(count);
}

DesignSummary Sample(std::vector<std::pair<std::string, SignalSpec>> signals,
                     double duration,
                     double rate) {
  DesignSummary d;
  d.duration_s = duration;
  d.sample_rate_hz = rate;
  d.samples = SampleCount(duration, rate);
  const double dt = 1.0 / rate;
  const int n = d.samples;
  for (auto& [name, s] : signals) {
    DesignedSignal out;
    out.name = name;
    out.samples = SampleSignal(s, dt, n);
    // The excursion about the offset, in the signal's unit.
    std::vector<double> shape = out.samples;
    for (double& v : shape) v = (v - s.offset) / s.to_si;
    for (double v : shape) out.peak = std::max(out.peak, std::abs(v));
    out.band = HalfPowerBand(shape, dt);
    // The peak factor of the active part (from start, SignalLength long).
    std::vector<double> active;
    for (int k = 0; k < n; ++k) {
      const double t = k * dt - s.start;
      if (t >= -1e-9 && t < SignalLength(s) - 1e-9)
        active.push_back(shape[static_cast<size_t>(k)]);
    }
    out.relative_peak_factor =
        s.kind != "step" ? RelativePeakFactor(active) : kNaN;
    out.schroeder_peak_factor = kNaN;
    if (s.kind == "multisine") {
      // Schroeder's phases over the same window, for comparison.
      SignalSpec schroeder = s;
      schroeder.phases.clear(), schroeder.offset = 0, schroeder.start = 0;
      out.schroeder_peak_factor = RelativePeakFactor(
          SampleSignal(schroeder, dt, static_cast<int>(active.size())));
    }
    out.spec = std::move(s);
    d.signals.push_back(std::move(out));
  }
  return d;
}

}  // namespace

bool MultisineDesignOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (inputs.empty()) return fail("give the inputs to excite");
  if (!(f0_hz > 0 && f1_hz > f0_hz && std::isfinite(f1_hz)))
    return fail("the band " + FormatNumber("%.6g", f0_hz) + "," +
                FormatNumber("%.6g", f1_hz) +
                " Hz needs 0 < f0 < f1: give the band as f0,f1");
  if (!(sample_rate_hz > 0) || !std::isfinite(sample_rate_hz))
    return fail("the sample rate must be positive (Hz)");
  if (!(f1_hz < sample_rate_hz / 2))
    return fail("the band ends at " + FormatNumber("%.6g", f1_hz) +
                " Hz, above the Nyquist frequency " +
                FormatNumber("%.6g", sample_rate_hz / 2) +
                " Hz of the sample rate: lower f1 or raise the rate");
  if (!(period_s > 0) || !std::isfinite(period_s))
    return fail("the period must be positive (s)");
  if (!(limit > 0) || !std::isfinite(limit))
    return fail("the limit must be positive");
  return true;
}

DesignSummary DesignManeuverInputs(const ManeuverSpec& m) {
  if (m.inputs.empty())
    throw InputError(m.path, 0, 0, "the maneuver has no inputs");
  return Sample(m.inputs, m.duration, m.sample_rate);
}

DesignSummary DesignMultisines(const MultisineDesignOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const std::optional<Unit> unit = ParseUnit(o.unit, &why);
  if (!unit) throw InputError("design: unit " + o.unit + ": " + why);
  SampleCount(o.period_s, o.sample_rate_hz);  // before the phase search
  const int first = static_cast<int>(std::ceil(o.f0_hz * o.period_s - 1e-9));
  const int n = static_cast<int>(o.inputs.size());
  std::vector<std::pair<std::string, SignalSpec>> signals;
  for (int i = 0; i < n; ++i) {
    SignalSpec s;
    s.kind = "multisine";
    s.f0 = o.f0_hz, s.f1 = o.f1_hz, s.duration = o.period_s;
    s.harmonic_offset = first + i;
    s.harmonic_stride = n;
    s.unit = o.unit, s.to_si = unit->to_si;
    if (!s.Check(&why))
      throw InputError("design: input " + o.inputs[static_cast<size_t>(i)] +
                       ": " + why + " (each of the " + std::to_string(n) +
                       " inputs takes every " + std::to_string(n) +
                       "th harmonic)");
    if (o.minimize_peak_factor)
      s.phases = MinimizePeakFactor(s, 1.0 / o.sample_rate_hz);
    s.amplitude =
        AmplitudeForPeak(s, o.limit * unit->to_si, 0.1 / o.sample_rate_hz);
    signals.push_back({o.inputs[static_cast<size_t>(i)], s});
  }
  return Sample(std::move(signals), o.period_s, o.sample_rate_hz);
}

std::string DesignSummary::Report() const {
  std::ostringstream report;
  report << "flightid design: " << signals.size() << " input"
         << (signals.size() == 1 ? "" : "s") << ", " << samples
         << " samples at " << FormatNumber("%.6g", sample_rate_hz) << " Hz ("
         << FormatNumber("%.6g", duration_s) << " s)\n";
  for (const auto& d : signals) {
    const SignalSpec& s = d.spec;
    const std::string unit = s.unit.empty() ? "SI" : s.unit;
    char line[400];
    std::snprintf(line, sizeof(line),
                  "  %-8s %-9s band %.3g-%.3g Hz (-3 dB), peak %.4g %s",
                  d.name.c_str(), s.kind.c_str(), d.band.low, d.band.high,
                  d.peak, unit.c_str());
    report << line;
    if (s.kind != "step") {
      std::snprintf(line, sizeof(line), ", relative peak factor %.3f",
                    d.relative_peak_factor);
      report << line;
    }
    if (s.kind == "multisine") {
      const std::vector<int> h = MultisineHarmonics(s);
      std::snprintf(line, sizeof(line),
                    " (Schroeder %.3f); %zu harmonics of %.4g Hz, %.4g-%.4g Hz",
                    d.schroeder_peak_factor, h.size(), 1.0 / s.duration,
                    h.front() / s.duration, h.back() / s.duration);
      report << line;
    }
    report << "\n";
  }
  return report.str();
}

std::string DesignSummary::Csv() const {
  CsvWriter csv;
  csv.Text("time_s");
  for (const auto& d : signals)
    csv.Text(d.name + (d.spec.unit.empty() ? "" : "_" + d.spec.unit));
  csv.EndRow();
  const double dt = 1.0 / sample_rate_hz;
  for (int k = 0; k < samples; ++k) {
    csv.Number(k * dt, "%.9g");
    for (const auto& d : signals)
      csv.Number(d.samples[static_cast<size_t>(k)] / d.spec.to_si, "%.9g");
    csv.EndRow();
  }
  return csv.Release();
}

}  // namespace flightid
