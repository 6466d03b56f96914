#include "flightid/identify/monte_carlo.h"

#include <cmath>
#include <random>

#include "flightid/core/error.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

MonteCarloSummary RunMonteCarlo(const Experiment& e,
                                const OutputErrorOptions& options,
                                const OutputErrorSummary& fit,
                                int runs,
                                unsigned long long seed) {
  if (runs < 2) throw InputError("montecarlo: at least 2 runs are needed");
  const CompiledModel& model = *e.model;
  const int np = model.num_parameters();
  // The truth: the fitted parameters, initial states and biases.
  std::vector<double> truth(static_cast<size_t>(np));
  for (int i = 0; i < np; ++i)
    truth[static_cast<size_t>(i)] = fit.estimates[static_cast<size_t>(i)].value;
  std::vector<Eigen::MatrixXd> clean;
  for (const Segment& seg : e.segments) {
    Eigen::VectorXd x0 = seg.initial_state;
    Eigen::VectorXd bias = Eigen::VectorXd::Zero(seg.measured.cols());
    for (const auto& est : fit.estimates) {
      if (est.segment != seg.name) continue;
      if (est.kind == "initial_state") {
        const int i = model.FindState(est.name.substr(0, est.name.size() - 1));
        if (i >= 0) x0[i] = est.value;
      } else if (est.kind == "bias") {
        for (size_t j = 0; j < fit.output_names.size(); ++j) {
          if ("bias_" + fit.output_names[j] == est.name)
            bias[static_cast<Eigen::Index>(j)] = est.value;
        }
      }
    }
    const Eigen::Index ny = static_cast<Eigen::Index>(e.fit_outputs.size());
    std::vector<double> y(static_cast<size_t>(seg.samples() * ny)), w;
    if (SimulateOutputs(model, seg.inputs, seg.dt, options.interpolation,
                        truth.data(), x0.data(), e.fit_outputs, w,
                        y.data()) >= 0) {
      throw NumericalError(
          "montecarlo: the fitted model diverges on segment '" + seg.name +
          "'");
    }
    Eigen::MatrixXd z(seg.samples(), ny);
    for (int k = 0; k < seg.samples(); ++k) {
      for (Eigen::Index j = 0; j < ny; ++j)
        z(k, j) = y[static_cast<size_t>(k * ny + j)] + bias[j];
    }
    clean.push_back(z);
  }
  MonteCarloSummary mc;
  mc.runs = runs;
  std::vector<int> free;
  for (int i = 0; i < np; ++i) {
    const auto& est = fit.estimates[static_cast<size_t>(i)];
    if (!est.free || !est.identifiable) continue;
    free.push_back(i);
    MonteCarloParameter p;
    p.name = est.name, p.unit = est.unit, p.truth = est.value;
    mc.parameters.push_back(p);
  }
  std::vector<double> sum(free.size(), 0), sum2(free.size(), 0);
  std::vector<int> covered(free.size(), 0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int run = 0; run < runs; ++run) {
    Experiment copy = e;
    for (size_t s = 0; s < copy.segments.size(); ++s) {
      Eigen::MatrixXd& z = copy.segments[s].measured;
      for (Eigen::Index k = 0; k < z.rows(); ++k) {
        for (Eigen::Index j = 0; j < z.cols(); ++j)
          z(k, j) =
              clean[s](k, j) + std::sqrt(fit.noise_variance[j]) * normal(rng);
      }
    }
    const OutputErrorSummary r = EstimateOutputError(copy, options);
    if (!r.converged) continue;
    ++mc.converged_runs;
    for (size_t q = 0; q < free.size(); ++q) {
      const auto& est = r.estimates[static_cast<size_t>(free[q])];
      const double d = est.value - mc.parameters[q].truth;
      sum[q] += d, sum2[q] += d * d;
      mc.parameters[q].mean_sigma += est.standard_error;
      covered[q] += std::abs(d) < 1.959964 * est.standard_error;
    }
  }
  const double n = mc.converged_runs;
  int total_covered = 0;
  for (size_t q = 0; q < free.size() && n > 1; ++q) {
    MonteCarloParameter& p = mc.parameters[q];
    const double mean = sum[q] / n;
    p.mean = p.truth + mean;
    p.scatter = std::sqrt(std::max(0.0, (sum2[q] - n * mean * mean) / (n - 1)));
    p.mean_sigma /= n;
    p.coverage = covered[q] / n;
    total_covered += covered[q];
  }
  if (n > 1 && !free.empty())
    mc.coverage = total_covered / (n * static_cast<double>(free.size()));
  return mc;
}

}  // namespace flightid
