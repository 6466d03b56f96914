#include "flightid/identify/fit_metrics.h"

#include <algorithm>
#include <cmath>

namespace flightid {

namespace {

// Normalized cross-covariance at lag tau (b shifted later by tau) of two
// demeaned sequences with norm = |da| |db|.
double CrossCorrelation(const Eigen::VectorXd& da,
                        const Eigen::VectorXd& db,
                        double norm,
                        Eigen::Index tau) {
  if (!(norm > 0)) return 0.0;
  const Eigen::Index m = da.size() - std::abs(tau);
  const double s =
      tau >= 0 ? da.head(m).dot(db.tail(m)) : da.tail(m).dot(db.head(m));
  return s / norm;
}

}  // namespace

std::vector<OutputFit> ComputeFitMetrics(
    const Experiment& e,
    const std::vector<Eigen::MatrixXd>& model_outputs,
    const std::vector<std::string>& names,
    const std::vector<std::string>& units,
    int max_lag) {
  std::vector<OutputFit> fits;
  const ModelDefinition& def = e.model->definition();
  for (size_t s = 0; s < e.segments.size(); ++s) {
    const Segment& seg = e.segments[s];
    for (Eigen::Index j = 0; j < seg.measured.cols(); ++j) {
      const Eigen::VectorXd z = seg.measured.col(j),
                            y = model_outputs[s].col(j), v = z - y;
      OutputFit f;
      f.segment = seg.name;
      f.output = names[static_cast<size_t>(j)];
      f.unit = units[static_cast<size_t>(j)];
      f.samples = static_cast<int>(z.size());
      const double n = static_cast<double>(z.size());
      f.rms = std::sqrt(v.squaredNorm() / n);
      const double denominator =
          std::sqrt(z.squaredNorm() / n) + std::sqrt(y.squaredNorm() / n);
      f.theil = denominator > 0 ? f.rms / denominator : 0.0;
      const double variance = (z.array() - z.mean()).square().sum();
      f.r_squared =
          variance > 0 ? 1.0 - v.squaredNorm() / variance : std::nan("");
      f.lags = std::min<int>(max_lag, f.samples / 4);
      f.correlation_bound = 2.0 / std::sqrt(n);
      const Eigen::VectorXd dv = v.array() - v.mean();
      int outside = 0;
      for (int tau = 1; tau <= f.lags; ++tau) {
        outside += std::abs(CrossCorrelation(dv, dv, dv.squaredNorm(), tau)) >
                   f.correlation_bound;
      }
      f.whiteness_outside =
          f.lags > 0 ? static_cast<double>(outside) / f.lags : 0.0;
      for (Eigen::Index i = 0; i < seg.inputs.cols(); ++i) {
        const Eigen::VectorXd du =
            seg.inputs.col(i).array() - seg.inputs.col(i).mean();
        const double norm = std::sqrt(dv.squaredNorm() * du.squaredNorm());
        for (int tau = -f.lags; tau <= f.lags; ++tau) {
          const double c = std::abs(CrossCorrelation(dv, du, norm, tau));
          if (c > f.max_input_correlation) {
            f.max_input_correlation = c;
            f.most_correlated_input = def.inputs[static_cast<size_t>(i)].name;
          }
        }
      }
      fits.push_back(f);
    }
  }
  return fits;
}

}  // namespace flightid
