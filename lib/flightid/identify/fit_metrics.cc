#include "flightid/identify/fit_metrics.h"

#include <algorithm>
#include <cmath>

#include "flightid/identify/information.h"

namespace flightid {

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
      // Normalized auto- and cross-covariances of the demeaned residuals
      // (and inputs), by FFT (LaggedProducts).
      const Eigen::VectorXd dv = v.array() - v.mean();
      const double vv = dv.squaredNorm();
      int outside = 0;
      if (f.lags > 0 && vv > 0) {
        const std::vector<double> auto_sums = LaggedProducts(dv, dv, f.lags);
        for (int tau = 1; tau <= f.lags; ++tau) {
          outside += std::abs(auto_sums[static_cast<size_t>(f.lags + tau)] /
                              vv) > f.correlation_bound;
        }
      }
      f.whiteness_outside =
          f.lags > 0 ? static_cast<double>(outside) / f.lags : 0.0;
      for (Eigen::Index i = 0; i < seg.inputs.cols(); ++i) {
        const Eigen::VectorXd du =
            seg.inputs.col(i).array() - seg.inputs.col(i).mean();
        const double norm = std::sqrt(vv * du.squaredNorm());
        if (!(norm > 0)) continue;
        // sum_k dv_k du_(k+tau): the input shifted later by tau.
        const std::vector<double> sums = LaggedProducts(dv, du, f.lags);
        for (double sum : sums) {
          const double c = std::abs(sum / norm);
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
