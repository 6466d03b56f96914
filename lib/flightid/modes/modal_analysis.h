// Modal analysis of a linear model x' = A x + B u (Etkin & Reid ch. 8 and 9;
// Nelson ch. 4-5).
//
// For an eigenvalue lambda = sigma + j omega_d of A:
//   natural frequency  wn = |lambda|              damping ratio  zeta = -sigma
//   / wn damped frequency   wd = |omega_d|             period         T = 2 pi
//   / wd time constant      tau = -1 / sigma           time to half   ln 2 /
//   (-sigma)  (sigma < 0) inverse time constant 1/tau = -sigma          time to
//   double ln 2 / sigma     (sigma > 0)
// Classification (longitudinal: short period, phugoid; lateral: roll, spiral,
// Dutch roll) is by root magnitude within the family the state names reveal,
// with the unusual cases named: a phugoid or short period split into two real
// roots, roll and spiral coupled into one oscillation (decided on the
// eigenvector: phi/beta is large for roll-spiral, small for Dutch roll),
// unstable modes. When the pattern does not fit, modes are "unclassified" and a
// warning says why.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "flightid/core/state_space.h"

namespace flightid {

enum class ModeKind {
  kShortPeriod,
  kPhugoid,
  kRoll,
  kSpiral,
  kDutchRoll,
  kRollSpiral,
  kUnclassified
};
std::string ToString(ModeKind kind);     // "short_period", ...
std::string DisplayName(ModeKind kind);  // "short period", ...
bool FromString(const std::string& name, ModeKind* kind);

enum class ModeFamily { kLongitudinal, kLateral, kUnknown };
ModeFamily FamilyFromStates(const std::vector<Signal>& states);

// Characteristics of one eigenvalue (of the upper member of a conjugate pair).
struct ModeCharacteristics {
  std::complex<double> eigenvalue;
  bool oscillatory = false;
  double natural_frequency = 0;      // rad/s
  double damping_ratio = 0;          // -
  double damped_frequency = 0;       // rad/s
  double period = 0;                 // s (infinite for a real root)
  double time_constant = 0;          // s (-1/sigma; infinite for sigma = 0)
  double inverse_time_constant = 0;  // 1/s (-sigma)
  double time_to_half = 0;           // s (NaN when not decaying)
  double time_to_double = 0;         // s (NaN when not growing)
  bool stable() const { return eigenvalue.real() < 0.0; }
};
ModeCharacteristics Characterize(std::complex<double> eigenvalue);

struct Mode {
  ModeKind kind = ModeKind::kUnclassified;
  ModeCharacteristics characteristics;
  Eigen::VectorXcd
      eigenvector;   // right eigenvector of `characteristics.eigenvalue`
  std::string note;  // e.g. "phugoid split into two real roots"
};

struct ModalAnalysis {
  ModeFamily family = ModeFamily::kUnknown;
  std::vector<Mode> modes;  // one per real root or conjugate pair
  std::vector<std::string> warnings;
  // The first mode of `kind`, or nullptr.
  const Mode* Find(ModeKind kind) const;
};

ModalAnalysis AnalyzeModes(const StateSpaceModel& model);
// With an explicit family (e.g. for models whose state names are not
// recognized).
ModalAnalysis AnalyzeModes(const StateSpaceModel& model, ModeFamily family);

// An eigenvector component as a phasor, after normalizing on one state.
struct Phasor {
  std::string state;
  double magnitude =
      0;  // relative to the normalizing state (units: state unit / its unit)
  double phase_deg = 0;  // relative phase, degrees in (-180, 180]
};
// Normalizes on state `normalize_on` (its index); -1 or a near-zero component
// falls back to the largest component.
std::vector<Phasor> EigenvectorPhasors(const Mode& mode,
                                       const StateSpaceModel& model,
                                       int normalize_on);

// Steady-state gain G(0) = C (-A^-1 B) + D. Throws NumericalError when A is
// singular (a pure integrator such as heading).
Eigen::MatrixXd SteadyStateGain(const StateSpaceModel& model);

}  // namespace flightid
