#include "flightid/pipeline/recursive_fit_pipeline.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/frequency_estimators.h"

namespace flightid {

RecursiveFitReport RunRecursiveFit(const Experiment& e, double interval_s) {
  if (!e.spec.fit.has_band())
    throw InputError(e.spec.path, e.spec.fit.source_line, 0,
                     "--recursive needs the frequency band of the real-time "
                     "estimator: fit: band: [f0, f1] (Hz)");
  const FrequencyEstimatorOptions options =
      FrequencyEstimatorOptions::From(e.spec.fit, e);
  RecursiveFitReport r;
  r.history = ReplayRecursiveFrequencyEquationError(e, e.parameters, options,
                                                    interval_s);
  r.batch = EstimateFrequencyDomainEquationError(e, e.parameters, options);
  return r;
}

double RecursiveFitReport::MaxRelativeDifference() const {
  if (history.estimates.empty() || !history.estimates.back().usable)
    return std::numeric_limits<double>::quiet_NaN();
  const RecursiveFrequencyEstimate& end = history.estimates.back();
  double worst = 0;
  for (size_t a = 0; a < history.parameters.size(); ++a) {
    const double b =
        batch.estimates[static_cast<size_t>(history.parameters[a])].value;
    worst =
        std::max(worst, std::abs(end.values[static_cast<Eigen::Index>(a)] - b) /
                            std::abs(b));
  }
  return worst;
}

std::string RecursiveFitReport::FormatText() const {
  std::ostringstream o;
  const RecursiveFrequencyHistory& h = history;
  o << "real-time frequency-domain equation error (recursive Fourier "
       "transforms, updated every sample; Morelli 2000): estimate (sigma)\n";
  for (const auto& n : h.notes) o << "note: " << n << "\n";
  char b[64];
  std::snprintf(b, sizeof(b), "  %8s %-10s", "t (s)", "maneuver");
  o << b;
  for (const auto& name : h.names) {
    std::snprintf(b, sizeof(b), " %20s", name.c_str());
    o << b;
  }
  o << "\n";
  auto cell = [&](double v, double s) {
    const std::string text =
        std::isfinite(v)
            ? FormatSignificant(v, 5) + " (" + FormatSignificant(s, 2) + ")"
            : "-";
    std::snprintf(b, sizeof(b), " %20s", text.c_str());
    return std::string(b);
  };
  for (const RecursiveFrequencyEstimate& est : h.estimates) {
    std::snprintf(b, sizeof(b), "  %8.2f %-10s", est.time_s,
                  h.segments[static_cast<size_t>(est.maneuver)].c_str());
    o << b;
    for (Eigen::Index a = 0; a < est.values.size(); ++a)
      o << cell(est.values[a], est.standard_errors[a]);
    o << (est.usable ? "" : "  (" + est.message + ")") << "\n";
  }
  std::snprintf(b, sizeof(b), "  %8s %-10s", "batch", "all");
  o << b;
  for (int i : h.parameters) {
    const EstimatedParameter& e = batch.estimates[static_cast<size_t>(i)];
    o << cell(e.value, e.standard_error);
  }
  o << "\n  the end of the recursion against the batch estimate on the same "
       "frequencies: largest relative difference "
    << FormatNumber("%.2g", MaxRelativeDifference()) << "\n";
  o << "  update cost: "
    << FormatNumber("%.3g", 1e6 * h.update_seconds_per_sample)
    << " us per sample (wall clock, regressors by autodiff and the transforms "
       "of "
    << h.names.size() << " parameters' regressors)\n";
  return o.str();
}

}  // namespace flightid
