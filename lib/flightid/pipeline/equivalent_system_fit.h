// A low-order equivalent system of one pair of a frequency response
// (`flightid frequency-response --equivalent`, the report's section): the
// request as the flag gives it, the multi-start coherence-weighted fit
// (flightid/frequency/equivalent_system.h; Tischler & Remple, "Aircraft and
// Rotorcraft System Identification", 2nd ed., AIAA 2012, ch. 12;
// MIL-STD-1797A) and its text.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/frequency/equivalent_system.h"

namespace flightid {

// A low-order equivalent system of one pair, output/input:
//   K prod_i (s + z_i) e^{-tau s} / [prod_j (s^2 + 2 zeta_j wn_j s + wn_j^2)
//   prod_l (s + p_l)]
// with `numerator` first-order zeros and a denominator of order `denominator`
// (denominator / 2 second-order pairs, one first-order pole if odd), fitted
// over [min, max] rad/s (default 0.1-10 rad/s, the MIL-STD-1797A band).
struct EquivalentSystemRequest {
  std::string output, input;
  int numerator = 1;
  int denominator = 2;
  double min_frequency_rad_per_s = 0.1;
  double max_frequency_rad_per_s = 10.0;
};

// "q/de:1/2" (output/input:numerator/denominator, orders 0-4), optionally
// ",band=0.5-15" (rad/s). Throws InputError naming --flag and the text.
EquivalentSystemRequest ParseEquivalentSystem(const std::string& flag,
                                              const std::string& text);

struct EquivalentSystemFit {
  EquivalentSystemRequest request;
  EquivalentSystemSummary summary;
  // The equivalent system's Bode values at every analysis frequency.
  Eigen::VectorXd magnitude_db, phase_deg;
  // "K (s + z1) e^{-tau s} / (s^2 + 2 zeta wn s + wn^2)" with the values.
  std::string Formula() const;
  struct NamedValue {
    std::string name;
    double value, sigma;
    std::string unit;
  };
  // K, the zeros (1/T_theta2 for the 1/2 form), wn and zeta of each pair, the
  // poles and tau, with sigma and unit; `response_unit` is that of H (e.g.
  // "(rad/s)/rad"), K's follows from the orders.
  std::vector<NamedValue> Parameters(const std::string& response_unit) const;
  // The parameters with sigma and unit, J and the MIL-STD-1797A guidance.
  std::string FormatText(const std::string& response_unit = "") const;
};

// The fit of `request` to the response H at w (rad/s) weighted by its
// coherence (NaN counts as 0), from 8 starts spread over the band (the best
// usable one), with its Bode values at every w, the phase aligned with
// `data_phase_deg`. Throws InputError when no frequency lies in the band.
EquivalentSystemFit FitEquivalentSystemTo(
    const EquivalentSystemRequest& request,
    const Eigen::VectorXd& w,
    const Eigen::VectorXcd& response,
    const Eigen::VectorXd& coherence,
    const Eigen::VectorXd& data_phase_deg);

}  // namespace flightid
