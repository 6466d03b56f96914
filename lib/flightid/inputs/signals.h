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
  // Multisine phases per harmonic (rad); empty: Schroeder's.
  std::vector<double> phases;
  double offset = 0.0;  // SI, added at all times (a trim value)
  std::string unit;     // for display: the unit the signal was given in
  double to_si = 1.0;   // of that unit
  bool Check(std::string* why) const;
};

// The harmonics k (frequencies k / duration) a multisine excites.
std::vector<int> MultisineHarmonics(const SignalSpec& spec);

// Phases of a multisine with a lower relative peak factor than Schroeder's,
// the same harmonics and the same amplitude on each: the time-frequency
// swapping algorithm of Van der Ouderaa, Schoukens & Renneboog, "Peak factor
// minimization using a time-frequency domain swapping algorithm", IEEE Trans.
// Instrum. Meas. 37(1), 1988 (used by Morelli for flight-test multisines,
// Klein & Morelli 2006, sec. 9.4). From Schroeder's phases, the signal over
// one period (sampled at dt) is clipped to a fraction of its peak, and the
// phases of the clipped signal's harmonics are kept (`iterations` rounds);
// from the best of those, L-BFGS descends on the p-norm of the signal,
// (1/N sum u^q)^(1/q) for q = 8 ... 128, a smooth surrogate of its peak
// (Guillaume et al., "Crest-factor minimization using nonlinear Chebyshev
// approximation methods", IEEE Trans. Instrum. Meas. 40(6), 1991). The phases
// of the lowest relative peak factor met are returned.
std::vector<double> MinimizePeakFactor(const SignalSpec& spec,
                                       double dt,
                                       int iterations = 400);

// The 3-2-1-1 time unit for a mode of natural frequency wn (rad/s).
double TimeUnitFor3211(double natural_frequency);

// How long the signal is active from its start (s): 7 time units for a
// 3-2-1-1, the duration for sweeps and multisines.
double SignalLength(const SignalSpec& spec);

// The amplitude that makes the signal's largest excursion about its offset
// equal `peak` (SI), sampled every `step` seconds over its active length:
// how a maneuver's `limit:` and `flightid design --limit` scale a signal.
double AmplitudeForPeak(SignalSpec spec, double peak, double step);

// Value at time t.
double SignalValue(const SignalSpec& spec, double t);

// Samples at t = 0, dt, ...; the relative peak factor (max - min) / (2 sqrt(2)
// rms), 1 for a single sinusoid (Schroeder phases keep multisines
// near 1.0-1.5).
std::vector<double> SampleSignal(const SignalSpec& spec,
                                 double dt,
                                 int samples);
double RelativePeakFactor(const std::vector<double>& samples);

// The band (Hz) where the energy spectrum |U(f)|^2 of the samples (a direct
// Fourier transform on a grid four times finer than 1/(N dt), up to the
// Nyquist frequency) is at least half its largest value: the -3 dB band.
struct FrequencyBand {
  double low = 0, high = 0;  // Hz
};
FrequencyBand HalfPowerBand(const std::vector<double>& samples, double dt);

}  // namespace flightid
