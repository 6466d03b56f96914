#include "flightid/pipeline/equivalent_system_fit.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <optional>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/frequency/transfer_function.h"

namespace flightid {

namespace {

using Complex = std::complex<double>;

// The starts of the multi-start equivalent-system fit: the characteristic
// frequency wc at 8 log-spaced values of the band; zeros at wc (0.5, 0.25,
// ...), the second-order pairs at wc (1, 2, ...) with zeta 0.5, a first-order
// pole at wc, tau 0.02 s; K matched to the data's mean magnitude and phase.
std::vector<EquivalentSystemParameters> Starts(const EquivalentSystemRequest& r,
                                               const Eigen::VectorXd& w,
                                               const Eigen::VectorXcd& H) {
  std::vector<EquivalentSystemParameters> starts;
  const double lo = std::max(r.min_frequency_rad_per_s, w.minCoeff());
  const double hi = std::min(r.max_frequency_rad_per_s, w.maxCoeff());
  const int count = r.denominator + r.numerator > 0 ? 8 : 1;
  for (int c = 0; c < count; ++c) {
    const double wc =
        count == 1
            ? std::sqrt(lo * hi)
            : lo * std::pow(hi / lo, (c + 0.5) / static_cast<double>(count));
    EquivalentSystemParameters p;
    for (int i = 0; i < r.numerator; ++i)
      p.zeros_rad_per_s.push_back(wc * std::pow(0.5, i + 1));
    for (int j = 0; j < r.denominator / 2; ++j) {
      p.natural_frequencies_rad_per_s.push_back(wc * std::pow(2.0, j));
      p.damping_ratios.push_back(0.5);
    }
    if (r.denominator % 2 == 1) p.poles_rad_per_s.push_back(wc);
    p.delay_s = 0.02;
    // K: the mean dB difference and the circular mean phase difference over
    // the band.
    double db = 0;
    Complex phase(0, 0);
    int n = 0;
    for (Eigen::Index m = 0; m < w.size(); ++m) {
      if (w[m] < lo || w[m] > hi || !std::isfinite(std::abs(H[m]))) continue;
      double mag, deg;
      EquivalentSystemResponse(p, w[m], &mag, &deg);
      db += 20 * std::log10(std::abs(H[m])) - mag;
      phase += std::polar(1.0, std::arg(H[m]) - deg * M_PI / 180);
      ++n;
    }
    if (n == 0) break;
    p.gain = std::pow(10.0, db / n / 20.0) *
             (std::abs(std::arg(phase)) > M_PI / 2 ? -1.0 : 1.0);
    starts.push_back(p);
  }
  return starts;
}

}  // namespace

EquivalentSystemRequest ParseEquivalentSystem(const std::string& flag,
                                              const std::string& text) {
  auto fail = [&](const std::string& why) -> EquivalentSystemRequest {
    throw InputError("--" + flag + "=" + text + ": " + why + " (e.g. --" +
                     flag +
                     "=q/de:1/2 for K (s + z) e^{-tau s} "
                     "/ (s^2 + 2 zeta wn s + wn^2), optionally ,band=0.1-10 "
                     "in rad/s)");
  };
  EquivalentSystemRequest r;
  std::string spec = text, band;
  const size_t comma = text.find(',');
  if (comma != std::string::npos) {
    spec = text.substr(0, comma);
    band = text.substr(comma + 1);
  }
  const size_t slash = spec.find('/'), colon = spec.find(':');
  if (slash == std::string::npos || colon == std::string::npos || colon < slash)
    return fail("expected output/input:numerator/denominator");
  r.output = spec.substr(0, slash);
  r.input = spec.substr(slash + 1, colon - slash - 1);
  const std::string orders = spec.substr(colon + 1);
  const size_t over = orders.find('/');
  if (r.output.empty() || r.input.empty() || over == std::string::npos)
    return fail("expected output/input:numerator/denominator");
  auto order = [&](const std::string& s) {
    if (s.size() != 1 || s[0] < '0' || s[0] > '4')
      fail("the orders are whole numbers from 0 to 4");
    return s[0] - '0';
  };
  r.numerator = order(orders.substr(0, over));
  r.denominator = order(orders.substr(over + 1));
  if (!band.empty()) {
    double lo = 0, hi = 0;
    char dash = 0, rest = 0;
    if (band.rfind("band=", 0) != 0 ||
        std::sscanf(band.c_str() + 5, "%lf%c%lf%c", &lo, &dash, &hi, &rest) !=
            3 ||
        dash != '-' || !(lo > 0) || !(hi > lo))
      return fail("the band is band=w0-w1 in rad/s with 0 < w0 < w1");
    r.min_frequency_rad_per_s = lo;
    r.max_frequency_rad_per_s = hi;
  }
  return r;
}

EquivalentSystemFit FitEquivalentSystemTo(
    const EquivalentSystemRequest& r,
    const Eigen::VectorXd& w,
    const Eigen::VectorXcd& response,
    const Eigen::VectorXd& coherence_in,
    const Eigen::VectorXd& data_phase_deg) {
  const Eigen::Index M = w.size();
  EquivalentSystemOptions eo;
  eo.min_frequency_rad_per_s = r.min_frequency_rad_per_s;
  eo.max_frequency_rad_per_s = r.max_frequency_rad_per_s;
  Eigen::VectorXd coherence = coherence_in;
  for (Eigen::Index m = 0; m < M; ++m)
    if (!std::isfinite(coherence[m])) coherence[m] = 0.0;
  std::optional<EquivalentSystemSummary> best;
  for (const auto& start : Starts(r, w, response)) {
    EquivalentSystemSummary s =
        FitEquivalentSystem(w, response, coherence, start, eo);
    const bool better = !best ||
                        (s.IsSolutionUsable() && !best->IsSolutionUsable()) ||
                        (s.IsSolutionUsable() == best->IsSolutionUsable() &&
                         s.cost < best->cost);
    if (better) best = std::move(s);
  }
  if (!best)
    throw InputError(
        "--equivalent: no frequency of " + r.output + "/" + r.input + " in " +
        FormatNumber("%.4g", r.min_frequency_rad_per_s) + " to " +
        FormatNumber("%.4g", r.max_frequency_rad_per_s) + " rad/s");
  EquivalentSystemFit fit;
  fit.request = r;
  fit.summary = std::move(*best);
  fit.magnitude_db.resize(M);
  fit.phase_deg.resize(M);
  for (Eigen::Index m = 0; m < M; ++m)
    EquivalentSystemResponse(fit.summary.estimates, w[m], &fit.magnitude_db[m],
                             &fit.phase_deg[m]);
  fit.phase_deg = AlignPhaseDeg(data_phase_deg, fit.phase_deg);
  return fit;
}

std::string EquivalentSystemFit::Formula() const {
  const EquivalentSystemParameters& p = summary.estimates;
  std::ostringstream o;
  o << FormatSignificant(p.gain, 5);
  for (double z : p.zeros_rad_per_s)
    o << " (s + " << FormatSignificant(z, 4) << ")";
  // e^{-tau s}; a negative estimated tau (a lead, not physical) as e^(+...).
  o << (p.delay_s < 0 ? " e^(+" : " e^(-")
    << FormatSignificant(std::abs(p.delay_s), 3) << " s) / [";
  bool first = true;
  for (size_t j = 0; j < p.natural_frequencies_rad_per_s.size(); ++j) {
    const double wn = p.natural_frequencies_rad_per_s[j],
                 zeta = p.damping_ratios[j];
    o << (first ? "" : " ") << "(s^2 + " << FormatSignificant(2 * zeta * wn, 4)
      << " s + " << FormatSignificant(wn * wn, 4) << ")";
    first = false;
  }
  for (double pole : p.poles_rad_per_s) {
    o << (first ? "" : " ") << "(s + " << FormatSignificant(pole, 4) << ")";
    first = false;
  }
  if (first) o << "1";
  o << "]";
  return o.str();
}

std::vector<EquivalentSystemFit::NamedValue> EquivalentSystemFit::Parameters(
    const std::string& response_unit) const {
  const EquivalentSystemParameters &p = summary.estimates,
                                   &s = summary.standard_errors;
  // H = K s^(num - den) at high frequency: K is in (unit of H) (1/s)^(den -
  // num).
  const int excess = request.denominator - request.numerator;
  std::vector<NamedValue> v;
  v.push_back({"K", p.gain, s.gain,
               response_unit.empty()
                   ? (excess ? "s^" + std::to_string(-excess) : "-")
                   : response_unit +
                         (excess ? " * s^" + std::to_string(-excess) : "")});
  const bool pitch = request.numerator == 1 && request.denominator == 2;
  for (size_t i = 0; i < p.zeros_rad_per_s.size(); ++i)
    v.push_back({"zero " + std::to_string(i + 1) +
                     (pitch ? " (1/T_theta2 for pitch rate)" : ""),
                 p.zeros_rad_per_s[i], s.zeros_rad_per_s[i], "rad/s"});
  for (size_t j = 0; j < p.natural_frequencies_rad_per_s.size(); ++j) {
    const std::string k = std::to_string(j + 1);
    v.push_back({"wn " + k, p.natural_frequencies_rad_per_s[j],
                 s.natural_frequencies_rad_per_s[j], "rad/s"});
    v.push_back({"zeta " + k, p.damping_ratios[j], s.damping_ratios[j], "-"});
  }
  for (size_t l = 0; l < p.poles_rad_per_s.size(); ++l)
    v.push_back({"pole " + std::to_string(l + 1), p.poles_rad_per_s[l],
                 s.poles_rad_per_s[l], "rad/s"});
  v.push_back({"tau", p.delay_s, s.delay_s, "s"});
  return v;
}

std::string EquivalentSystemFit::FormatText(
    const std::string& response_unit) const {
  std::ostringstream o;
  o << "low-order equivalent system " << request.output << "/" << request.input
    << " (numerator " << request.numerator << ", denominator "
    << request.denominator << ") over " << summary.frequencies_used
    << " frequencies in "
    << FormatNumber("%.4g", request.min_frequency_rad_per_s) << " to "
    << FormatNumber("%.4g", request.max_frequency_rad_per_s)
    << " rad/s, coherence-weighted:\n  " << Formula() << "\n";
  char line[200];
  for (const NamedValue& p : Parameters(response_unit)) {
    std::snprintf(line, sizeof(line), "  %-32s = %s +- %s %s\n", p.name.c_str(),
                  FormatSignificant(p.value, 5).c_str(),
                  FormatSignificant(p.sigma, 2).c_str(), p.unit.c_str());
    o << line;
  }
  o << "  mismatch cost J = " << FormatNumber("%.4g", summary.cost)
    << (summary.IsGoodMatch()
            ? " <= 100: the low-order form describes the response "
            : " > 100: the low-order form does not describe the response ")
    << "(MIL-STD-1797A; Tischler & Remple 2012, ch. 12: J <= 100 is a good "
       "match)\n";
  o << "  (sigma from the residual variance of the fit, not a Cramer-Rao "
       "bound)\n";
  return o.str();
}

}  // namespace flightid
