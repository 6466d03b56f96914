// Input design: the classic flight-test maneuvers as sampled signals (Klein &
// Morelli, "Aircraft System Identification", AIAA 2006, ch. 9; Jategaonkar
// 2015, ch. 2).
//   step, pulse, doublet (+a for T, -a for T), 3-2-1-1 (+a 3T, -a 2T, +a T, -a
//   T), linear and logarithmic frequency sweeps between f0 and f1, and
//   Schroeder-phased multisines (phi_k = phi_1 - pi k^2 / M) with harmonics
//   chosen per input so several inputs are excited at once on mutually
//   exclusive frequencies.
// The 3-2-1-1 time unit follows the mode to excite: T ~ 1.6 / wn puts the band
// of the maneuver around wn (Jategaonkar 2015, sec. 2.5.2).
#pragma once

#include <string>
#include <vector>

namespace flightid {

struct SignalSpec {
  std::string kind =
      "step";  // step | pulse | doublet | 3211 | sweep | log_sweep | multisine
  double start = 0.0;      // s
  double amplitude = 0.0;  // SI (rad, N, ...)
  double time_unit = 1.0;  // s: pulse width, doublet half-period, 3-2-1-1 unit
  double f0 = 0.1, f1 = 2.0;  // Hz, sweeps and multisines
  double duration = 10.0;     // s, sweeps and multisines
  int harmonic_offset =
      0;  // multisine: this input uses harmonics offset, offset + stride, ...
  int harmonic_stride = 1;
  bool Check(std::string* why) const;
};

// The 3-2-1-1 time unit for a mode of natural frequency wn (rad/s).
double TimeUnitFor3211(double natural_frequency);

// Value at time t.
double SignalValue(const SignalSpec& spec, double t);

// Samples at t = 0, dt, ...; the relative peak factor (max - min) / (2 sqrt(2)
// rms), 1 for a single sinusoid (Schroeder phases keep multisines
// near 1.0-1.5).
std::vector<double> SampleSignal(const SignalSpec& spec,
                                 double dt,
                                 int samples);
double RelativePeakFactor(const std::vector<double>& samples);

}  // namespace flightid
