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
  const FftPlanScope plans;  // one plan per transform length for all outputs
  for (size_t s = 0; s < e.segments.size(); ++s) {
    const Segment& seg = e.segments[s];
    const int samples = static_cast<int>(seg.measured.rows());
    const int lags = std::min<int>(max_lag, samples / 4);
    const double n = static_cast<double>(samples);
    // Normalized auto- and cross-covariances of the demeaned residuals and
    // inputs, by FFT: each input is transformed once for all outputs.
    const LagCorrelator correlator(samples, lags);
    std::vector<LagCorrelator::Spectrum> input_spectra;
    std::vector<double> input_norms;
    for (Eigen::Index i = 0; i < seg.inputs.cols(); ++i) {
      const Eigen::VectorXd du =
          seg.inputs.col(i).array() - seg.inputs.col(i).mean();
      input_norms.push_back(du.norm());
      input_spectra.push_back(input_norms.back() > 0
                                  ? correlator.Transform(du)
                                  : LagCorrelator::Spectrum());
    }
    for (Eigen::Index j = 0; j < seg.measured.cols(); ++j) {
      const Eigen::VectorXd z = seg.measured.col(j),
                            y = model_outputs[s].col(j), v = z - y;
      OutputFit f;
      f.segment = seg.name;
      f.output = names[static_cast<size_t>(j)];
      f.unit = units[static_cast<size_t>(j)];
      f.samples = samples;
      f.rms = std::sqrt(v.squaredNorm() / n);
      const double denominator =
          std::sqrt(z.squaredNorm() / n) + std::sqrt(y.squaredNorm() / n);
      f.theil = denominator > 0 ? f.rms / denominator : 0.0;
      const double variance = (z.array() - z.mean()).square().sum();
      f.r_squared =
          variance > 0 ? 1.0 - v.squaredNorm() / variance : std::nan("");
      f.lags = lags;
      f.correlation_bound = 2.0 / std::sqrt(n);
      const Eigen::VectorXd dv = v.array() - v.mean();
      const double vv = dv.squaredNorm();
      int outside = 0;
      if (vv > 0) {
        const LagCorrelator::Spectrum residual = correlator.Transform(dv);
        if (lags > 0) {
          const std::vector<double> auto_sums =
              correlator.Products(residual, residual);
          for (int tau = 1; tau <= lags; ++tau) {
            outside += std::abs(auto_sums[static_cast<size_t>(lags + tau)] /
                                vv) > f.correlation_bound;
          }
        }
        for (size_t i = 0; i < input_spectra.size(); ++i) {
          const double norm = std::sqrt(vv) * input_norms[i];
          if (!(norm > 0)) continue;
          // sum_k dv_k du_(k+tau): the input shifted later by tau.
          const std::vector<double> sums =
              correlator.Products(residual, input_spectra[i]);
          for (double sum : sums) {
            const double c = std::abs(sum / norm);
            if (c > f.max_input_correlation) {
              f.max_input_correlation = c;
              f.most_correlated_input = def.inputs[i].name;
            }
          }
        }
      }
      f.whiteness_outside =
          lags > 0 ? static_cast<double>(outside) / lags : 0.0;
      fits.push_back(f);
    }
  }
  return fits;
}

std::vector<double> ResidualAutocorrelation(const Eigen::VectorXd& v,
                                            int lags) {
  const Eigen::Index n = v.size();
  lags = static_cast<int>(
      std::min<Eigen::Index>(lags, std::max<Eigen::Index>(n - 1, 0)));
  std::vector<double> r(static_cast<size_t>(lags) + 1, 0.0);
  if (n == 0) return r;
  const Eigen::VectorXd dv = v.array() - v.mean();
  const double vv = dv.squaredNorm();
  if (!(vv > 0)) return r;
  const LagCorrelator correlator(n, lags);
  const LagCorrelator::Spectrum spectrum = correlator.Transform(dv);
  const std::vector<double> sums = correlator.Products(spectrum, spectrum);
  for (int tau = 0; tau <= lags; ++tau)
    r[static_cast<size_t>(tau)] = sums[static_cast<size_t>(lags + tau)] / vv;
  return r;
}

}  // namespace flightid
