// The options of the batch frequency-domain estimators and their analysis
// frequencies (flightid/identify/frequency_estimators.h).
#include "flightid/identify/frequency_estimators.h"

#include <algorithm>
#include <cmath>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/internal/frequency_fit_common.h"

namespace flightid {

namespace {
std::string Hz(double f) { return FormatNumber("%.4g", f); }
}  // namespace

FrequencyEstimatorOptions FrequencyEstimatorOptions::From(const FitOptions& f,
                                                          const Experiment& e) {
  FrequencyEstimatorOptions o;
  o.min_frequency_hz = f.band_min_hz;
  o.max_frequency_hz = f.band_max_hz;
  o.spacing_hz = f.frequency_spacing_hz;
  o.output_error.solver.max_num_iterations = f.max_iterations;
  o.output_error.relaxation_tolerance = f.convergence;
  o.output_error.max_relaxations = 30;
  o.output_error.estimate_noise = f.estimate_noise;
  if (!f.estimate_noise)
    o.output_error.noise_spectral_variance =
        f.FixedNoiseVariances(e.FittedOutputNames(), e.spec.path);
  return o;
}

bool FrequencyEstimatorOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!(min_frequency_hz >= 0) || !(max_frequency_hz > min_frequency_hz) ||
      !std::isfinite(max_frequency_hz))
    return fail("the band must be [f0, f1] Hz with 0 <= f0 < f1");
  if (!(spacing_hz >= 0) || !std::isfinite(spacing_hz))
    return fail("the frequency spacing must be >= 0 Hz");
  if (!(correlation_warning > 0 && correlation_warning <= 1))
    return fail("correlation_warning must be in (0, 1]");
  return output_error.IsValid(why);
}

Eigen::VectorXd AnalysisFrequencies(const Segment& s,
                                    const FrequencyEstimatorOptions& o) {
  const double nyquist = 0.5 / s.dt;
  if (!(o.max_frequency_hz < nyquist)) {
    throw InputError("fit: band: f1 = " + Hz(o.max_frequency_hz) +
                     " Hz is not below the Nyquist frequency " + Hz(nyquist) +
                     " Hz of segment " + s.name);
  }
  std::vector<double> f;
  if (o.spacing_hz > 0) {
    for (double x = o.min_frequency_hz; x <= o.max_frequency_hz * (1 + 1e-12);
         x += o.spacing_hz) {
      if (x > 0) f.push_back(x);
    }
  } else {
    const double df = 1.0 / internal::Duration(s);
    const long first = std::max(
        1L, static_cast<long>(std::ceil(o.min_frequency_hz / df - 1e-9)));
    for (long k = first; k * df <= o.max_frequency_hz * (1 + 1e-12); ++k)
      f.push_back(static_cast<double>(k) * df);
  }
  if (f.empty()) {
    throw InputError("fit: band: no analysis frequency in " +
                     internal::BandText(o) + " for segment " + s.name + " (" +
                     FormatNumber("%.4g", internal::Duration(s)) +
                     " s long: resolution " + Hz(1.0 / internal::Duration(s)) +
                     " Hz)");
  }
  Eigen::VectorXd w(static_cast<Eigen::Index>(f.size()));
  for (size_t i = 0; i < f.size(); ++i)
    w[static_cast<Eigen::Index>(i)] = 2.0 * M_PI * f[i];
  return w;
}

}  // namespace flightid
