#include "flightid/identify/monte_carlo.h"

#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <thread>

#include "flightid/core/error.h"
#include "flightid/core/parallel_for.h"
#include "flightid/identify/filter_error.h"
#include "flightid/io/flight_log.h"
#include "flightid/simulate/model_simulation.h"
#include "flightid/simulate/synthetic_log.h"

namespace flightid {
namespace {

struct RunResult {
  bool converged = false;
  std::vector<double> value, sigma;  // per Monte Carlo parameter
};

// Runs fit(r) for r = 0 .. runs-1 on `threads` threads and reduces the
// results in run order. mc.parameters[q] holds name, unit and truth of the
// model parameter index[q]; fit(r) returns run r's estimates.
MonteCarloSummary Reduce(MonteCarloSummary mc,
                         const std::vector<int>& index,
                         const MonteCarloOptions& options,
                         const std::function<FitSummary(int run)>& fit) {
  if (options.runs < 2)
    throw InputError("montecarlo: at least 2 runs are needed");
  mc.runs = options.runs;
  std::vector<RunResult> results(static_cast<size_t>(options.runs));
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (int r = next++; r < options.runs && !failed; r = next++) {
      try {
        const FitSummary s = fit(r);
        RunResult& out = results[static_cast<size_t>(r)];
        out.converged = s.converged();
        for (size_t q = 0; q < index.size(); ++q) {
          const size_t i = static_cast<size_t>(index[q]);
          // Every refit lays out its estimates as the first (model
          // parameters, then the estimated shifts, then per segment).
          if (i >= s.estimates.size() ||
              s.estimates[i].name != mc.parameters[q].name) {
            throw NumericalError("montecarlo: refit " + std::to_string(r) +
                                 " has no estimate '" + mc.parameters[q].name +
                                 "' in its place");
          }
          out.value.push_back(s.estimates[i].value);
          out.sigma.push_back(s.estimates[i].standard_error);
        }
      } catch (...) {
        if (!failed.exchange(true)) failure = std::current_exception();
      }
    }
  };
  const int threads = std::max(
      1, std::min(options.runs,
                  options.threads > 0
                      ? options.threads
                      : static_cast<int>(std::thread::hardware_concurrency())));
  RunOnThreads(threads, worker);
  if (failure) std::rethrow_exception(failure);

  const size_t p = index.size();
  std::vector<double> sum(p, 0), sum2(p, 0);
  std::vector<int> covered(p, 0);
  for (const RunResult& r : results) {
    if (!r.converged) continue;
    ++mc.converged_runs;
    for (size_t q = 0; q < p; ++q) {
      const double d = r.value[q] - mc.parameters[q].truth;
      sum[q] += d, sum2[q] += d * d;
      mc.parameters[q].mean_sigma += r.sigma[q];
      covered[q] += std::abs(d) < 1.959964 * r.sigma[q];
    }
  }
  const double n = mc.converged_runs;
  int total_covered = 0;
  for (size_t q = 0; q < p && n > 1; ++q) {
    MonteCarloParameter& m = mc.parameters[q];
    const double mean = sum[q] / n;
    m.mean = m.truth + mean;
    m.scatter = std::sqrt(std::max(0.0, (sum2[q] - n * mean * mean) / (n - 1)));
    m.mean_sigma /= n;
    m.coverage = covered[q] / n;
    total_covered += covered[q];
  }
  if (n > 1 && p > 0)
    mc.coverage = total_covered / (n * static_cast<double>(p));
  return mc;
}

}  // namespace

MonteCarloSummary RunMonteCarlo(const Experiment& e,
                                const OutputErrorOptions& options,
                                const FitSummary& fit,
                                const MonteCarloOptions& mc_options) {
  if (mc_options.runs < 2)
    throw InputError("montecarlo: at least 2 runs are needed");
  const CompiledModel& model = *e.model;
  const int np = model.num_parameters();
  // The truth: the fitted parameters, initial states and biases.
  std::vector<double> truth(static_cast<size_t>(np));
  for (int i = 0; i < np; ++i)
    truth[static_cast<size_t>(i)] = fit.estimates[static_cast<size_t>(i)].value;
  // The fitted shifts are part of the truth: the clean outputs are the fitted
  // model's, driven by the inputs as the fit shifted them (channel_shift.h).
  ParameterSet fitted_shifts;
  for (const auto& est : fit.estimates) {
    if (est.kind == ParameterKind::kShift) fitted_shifts.Add(est);
  }
  const std::vector<double> shift = ShiftValues(e, fitted_shifts);
  const Experiment shifted =
      WithShiftsApplied(e, shift, ShiftedChannels::kInputs);
  std::vector<Eigen::MatrixXd> clean;
  // Per segment and estimated shift of a fitted output, its clean record: the
  // clean output moved back by the shift, src(t) = y(t + s), which the
  // estimator compares with the model at t + s (inputs keep their recorded
  // samples, the truth's inputs).
  std::vector<std::vector<Eigen::VectorXd>> clean_sources;
  for (const Segment& seg : shifted.segments) {
    Eigen::VectorXd x0 = seg.initial_state;
    Eigen::VectorXd bias = Eigen::VectorXd::Zero(seg.measured.cols());
    for (const auto& est : fit.estimates) {
      if (est.segment != seg.name) continue;
      if (est.kind == ParameterKind::kInitialState) x0[est.index] = est.value;
      if (est.kind == ParameterKind::kBias) bias[est.index] = est.value;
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
    std::vector<Eigen::VectorXd> sources(e.shifts.size());
    for (size_t q = 0; q < e.shifts.size(); ++q) {
      if (e.shifts[q].input) continue;
      const Eigen::VectorXd y_j = z.col(e.shifts[q].index);
      sources[q].resize(z.rows());
      for (Eigen::Index k = 0; k < z.rows(); ++k) {
        sources[q][k] = CatmullRom(y_j.data(), static_cast<int>(y_j.size()),
                                   static_cast<double>(k) + shift[q] / seg.dt);
      }
    }
    // The estimator compares the recorded sample with the model at t + s:
    // the record of a shifted output is that source itself.
    for (size_t q = 0; q < e.shifts.size(); ++q) {
      if (!e.shifts[q].input) z.col(e.shifts[q].index) = sources[q];
    }
    clean.push_back(z);
    clean_sources.push_back(std::move(sources));
  }
  MonteCarloSummary mc;
  std::vector<int> index;
  // The model parameters and the shifts (they follow the np parameters).
  for (size_t i = 0; i < fit.estimates.size(); ++i) {
    const auto& est = fit.estimates[i];
    if (est.kind != ParameterKind::kShift &&
        (est.kind != ParameterKind::kModel || static_cast<int>(i) >= np))
      continue;
    if (!est.free || !est.identifiable) continue;
    index.push_back(static_cast<int>(i));
    MonteCarloParameter p;
    p.name = est.name, p.unit = est.unit, p.truth = est.value;
    mc.parameters.push_back(p);
  }
  const auto seed = mc_options.seed;
  return Reduce(mc, index, mc_options, [&](int run) {
    std::seed_seq seq{static_cast<unsigned>(seed),
                      static_cast<unsigned>(seed >> 32),
                      static_cast<unsigned>(run)};
    std::mt19937_64 rng(seq);
    std::normal_distribution<double> normal(0.0, 1.0);
    Experiment copy = e;
    for (size_t s = 0; s < copy.segments.size(); ++s) {
      Eigen::MatrixXd& z = copy.segments[s].measured;
      for (Eigen::Index k = 0; k < z.rows(); ++k) {
        for (Eigen::Index j = 0; j < z.cols(); ++j)
          z(k, j) =
              clean[s](k, j) + std::sqrt(fit.noise_variance[j]) * normal(rng);
      }
      // A shifted output's record: its clean record and the same noise.
      for (size_t q = 0; q < e.shifts.size(); ++q) {
        if (e.shifts[q].input) continue;
        const Eigen::Index j = e.shifts[q].index;
        copy.segments[s].shift_sources[q] =
            ShiftSource{std::make_shared<const Eigen::VectorXd>(
                            clean_sources[s][q] + (z.col(j) - clean[s].col(j))),
                        0};
      }
    }
    return EstimateOutputError(copy, e.parameters, options);
  });
}

MonteCarloSummary RunPlannedMonteCarlo(const ExperimentSpec& spec,
                                       const ManeuverSpec& maneuver,
                                       const MonteCarloOptions& mc_options) {
  // Run 0 first: it checks the maneuver against the experiment before any
  // thread starts, and gives the model, the options and the truth.
  auto fly = [&](int run) {
    SyntheticLog flight = GenerateSyntheticLog(
        maneuver, mc_options.seed + static_cast<unsigned long long>(run));
    std::map<std::string, io::FlightLog> logs;
    for (const auto& d : spec.data) logs.emplace(d.file, flight.log);
    return std::make_pair(LoadExperiment(spec, logs), std::move(flight.truth));
  };
  if (mc_options.runs < 2)
    throw InputError("montecarlo: at least 2 runs are needed");
  const auto flown = fly(0);
  const Experiment& first = flown.first;
  const ParameterSet& truth = flown.second;
  const OutputErrorOptions options =
      OutputErrorOptions::From(first.spec.fit, first);
  MonteCarloSummary mc;
  std::vector<int> index;
  const ParameterSet& parameters = first.parameters;
  for (int i = 0; i < parameters.size(); ++i) {
    if (!parameters[i].free) continue;
    const int t = truth.Find(parameters[i].name);
    if (t < 0) {
      throw InputError(maneuver.path, 0, 0,
                       "the maneuver's model has no parameter '" +
                           parameters[i].name +
                           "', a free parameter of the experiment's model: "
                           "there is no truth to compare its estimates with");
    }
    index.push_back(i);
    MonteCarloParameter p;
    p.name = parameters[i].name;
    p.unit = parameters[i].unit;
    p.truth = truth[t].value;
    mc.parameters.push_back(p);
  }
  // The estimated shifts (after the model parameters in every fit): the truth
  // of shift_<channel> is minus the delay the maneuver's sensor of that
  // column records with (a sensor that lags by tau has shift -tau), 0 for a
  // sensor without one.
  for (size_t q = 0; q < first.shifts.size(); ++q) {
    const std::string& channel = first.shifts[q].channel;
    std::string column;
    for (const ChannelSpec& c : spec.channels) {
      if (c.model_name == channel) column = c.column;
    }
    const SensorSpec* sensor = nullptr;
    for (const SensorSpec& m : maneuver.channels) {
      if (!column.empty() && m.column == column) sensor = &m;
    }
    if (sensor == nullptr) {
      throw InputError(spec.path, first.shifts[q].line, 0,
                       "channel " + channel +
                           ": its shift is estimated, but no channel of the "
                           "maneuver records the column '" +
                           column + "': there is no truth to compare shift_" +
                           channel + " with");
    }
    index.push_back(parameters.size() + static_cast<int>(q));
    MonteCarloParameter p;
    p.name = first.shifts[q].Name();
    p.unit = "s";
    p.truth = -sensor->delay;
    mc.parameters.push_back(p);
  }
  if (first.spec.fit.method == FitMethod::kFilterError) {
    // Filter error: flights with process noise (a maneuver's turbulence).
    const FilterErrorOptions filter =
        FilterErrorOptions::From(first.spec.fit, first);
    return Reduce(mc, index, mc_options, [&](int run) {
      return EstimateFilterError(run == 0 ? first : fly(run).first, filter);
    });
  }
  return Reduce(mc, index, mc_options, [&](int run) {
    return EstimateOutputError(run == 0 ? first : fly(run).first, options);
  });
}

std::string FormatMonteCarlo(const MonteCarloSummary& mc,
                             const std::string& experiment,
                             const std::string& truth) {
  std::string text = "Monte Carlo of " + experiment + ": " +
                     std::to_string(mc.converged_runs) + " of " +
                     std::to_string(mc.runs) +
                     " refits converged (truth: " + truth + ")\n";
  char b[200];
  std::snprintf(b, sizeof(b), "  %-10s %14s %14s %12s %12s %8s %9s  %s\n",
                "parameter", "truth", "mean", "scatter", "mean sigma", "ratio",
                "95% cov.", "unit");
  text += b;
  for (const auto& p : mc.parameters) {
    std::snprintf(b, sizeof(b),
                  "  %-10s %14.6g %14.6g %12.3g %12.3g %8.3f %9.3f  %s\n",
                  p.name.c_str(), p.truth, p.mean, p.scatter, p.mean_sigma,
                  p.scatter / p.mean_sigma, p.coverage, p.unit.c_str());
    text += b;
  }
  std::snprintf(b, sizeof(b),
                "  95 %% intervals cover the truth in %.1f %% of %d cases\n",
                100 * mc.coverage,
                mc.converged_runs * static_cast<int>(mc.parameters.size()));
  return text + b;
}

}  // namespace flightid
