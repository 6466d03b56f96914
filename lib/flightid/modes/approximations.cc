#include "flightid/modes/approximations.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstdio>

namespace flightid {

std::vector<ModeCharacteristics> RootsOf2x2(double a,
                                            double b,
                                            double c,
                                            double d) {
  // lambda^2 - (a + d) lambda + (ad - bc) = 0
  const double trace = a + d, det = a * d - b * c;
  const double disc = trace * trace / 4.0 - det;
  if (disc < 0.0) return {Characterize({trace / 2.0, std::sqrt(-disc)})};
  const double s = std::sqrt(disc);
  return {Characterize({trace / 2.0 - s, 0.0}),
          Characterize({trace / 2.0 + s, 0.0})};
}

std::vector<ModeApproximation> LongitudinalApproximations(
    const FlightCondition& fc, const LongitudinalStabilityDerivatives& d) {
  const double V = fc.airspeed, g = fc.gravity;
  std::vector<ModeApproximation> out;
  out.push_back(
      {"2-state short period", ModeKind::kShortPeriod,
       RootsOf2x2(d.Za / V, 1.0, d.Ma + d.Madot * d.Za / V, d.Mq + d.Madot),
       ""});
  // lambda^2 - (Mq + Madot) lambda - Ma = 0 as the companion matrix [[0, 1],
  // [Ma, Mq + Madot]].
  out.push_back({"crude short period (sqrt(-Ma))", ModeKind::kShortPeriod,
                 RootsOf2x2(0.0, 1.0, d.Ma, d.Mq + d.Madot),
                 d.Ma > 0
                     ? "Ma > 0: statically unstable, wn = sqrt(-Ma) is not real"
                     : ""});
  out.push_back({"2-state phugoid", ModeKind::kPhugoid,
                 RootsOf2x2(d.Xu, -g / V, -d.Zu, 0.0), ""});
  out.push_back({"Lanchester phugoid",
                 ModeKind::kPhugoid,
                 {Characterize({0.0, std::sqrt(2.0) * g / V})},
                 "zeta = 0 by construction"});
  return out;
}

std::vector<ModeApproximation> LateralApproximations(
    const FlightCondition& fc,
    const LateralPrimedDerivatives& d,
    const StateSpaceModel& full_lateral) {
  (void)fc;
  std::vector<ModeApproximation> out;
  std::string roll_note;
  for (const auto& c : d.controls) {
    if (c.name == "da" && d.Lp != 0.0) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "p_ss = %.4g (rad/s)/rad of da",
                    -c.L / d.Lp);
      roll_note = buf;
    }
  }
  out.push_back({"1-state roll",
                 ModeKind::kRoll,
                 {Characterize({d.Lp, 0.0})},
                 roll_note});
  // Characteristic polynomial coefficients from the eigenvalues of the full
  // model: det(lambda I - A) = prod (lambda - lambda_i); a0 = prod(-lambda_i),
  // a1 = sum_i prod_{j!=i}.
  const Eigen::VectorXcd ev = full_lateral.A.eigenvalues();
  std::complex<double> a0 = 1.0, a1 = 0.0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    a0 *= -ev[i];
    std::complex<double> term = 1.0;
    for (Eigen::Index j = 0; j < ev.size(); ++j) {
      if (j != i) term *= -ev[j];
    }
    a1 += term;
  }
  if (std::abs(a1) > 0.0) {
    out.push_back({"spiral (-a0/a1)",
                   ModeKind::kSpiral,
                   {Characterize({-(a0 / a1).real(), 0.0})},
                   ""});
  }
  out.push_back({"2-state Dutch roll", ModeKind::kDutchRoll,
                 RootsOf2x2(d.Yv, d.Yr_star - 1.0, d.Nb, d.Nr), ""});
  return out;
}

}  // namespace flightid
