// `flightid design`: input signals for a flight test (flightid/inputs/
// signals.h) sampled over a record, with what a test engineer checks of each:
// the -3 dB band, the peak about the trim offset and the relative peak factor
// (against Schroeder's phases for a multisine).
//  - from a maneuver file (flightid simulate's): its inputs;
//  - orthogonal multisines: one per input on mutually exclusive harmonics of
//    1/period (input i of n takes harmonics first + i, first + i + n, ...,
//    first = ceil(f0 * period)), each scaled so its peak reaches the limit,
//    phases of minimized peak factor (or Schroeder's).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "flightid/inputs/signals.h"
#include "flightid/simulate/maneuver_file.h"

namespace flightid {

struct MultisineDesignOptions {
  // The inputs excited at once (one multisine each).
  std::vector<std::string> inputs;
  // The band, Hz, 0 < f0 < f1 < the Nyquist frequency sample_rate / 2.
  double f0_hz = 0.1, f1_hz = 2.0;
  // The period, s: the harmonics are multiples of 1/period.
  double period_s = 20.0;
  double sample_rate_hz = 50.0;
  // The peak of each multisine, in `unit`.
  double limit = 1.0;
  std::string unit = "deg";
  // Phases of minimized peak factor; false: Schroeder's.
  bool minimize_peak_factor = true;
  bool IsValid(std::string* why) const;
};

struct DesignedSignal {
  std::string name;
  SignalSpec spec;
  std::vector<double> samples;       // SI
  FrequencyBand band;                // Hz, -3 dB
  double peak = 0;                   // about the offset, in the signal's unit
  double relative_peak_factor = 0;   // NaN for a step
  double schroeder_peak_factor = 0;  // NaN but for multisines
};

struct DesignSummary {
  double duration_s = 0, sample_rate_hz = 0;
  int samples = 0;
  std::vector<DesignedSignal> signals;
  // The lines `flightid design` prints.
  std::string Report() const;
  // time_s, then one column per input in its unit (9 significant digits).
  std::string Csv() const;
};

// Throws InputError for a maneuver without inputs, or invalid options (a band
// above the Nyquist frequency, too many samples, ...).
DesignSummary DesignManeuverInputs(const ManeuverSpec& maneuver);
DesignSummary DesignMultisines(const MultisineDesignOptions& options);

}  // namespace flightid
