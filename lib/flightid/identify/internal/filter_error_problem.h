// The filter-error problem (filter_error.h): the Ceres problem over theta, F,
// R (or ln R) and the per-segment unknowns, the steady-state Kalman filters of
// a pass (FilterCost) and their innovations, and the units and names of the
// process-noise terms. Used by filter_error.cc only.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/cost_functions/filter_cost.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/internal/output_error_core.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/parameter_layout.h"

namespace flightid::internal {

// The unit of F_i: (state unit)/sqrt(s).
inline std::string NoiseUnit(const std::string& state_unit) {
  if (state_unit == "-" || state_unit.empty()) return "1/s^0.5";
  const std::string per_second = "/s";
  if (state_unit.size() > per_second.size() &&
      state_unit.compare(state_unit.size() - per_second.size(),
                         per_second.size(), per_second) == 0)
    return state_unit.substr(0, state_unit.size() - per_second.size()) +
           "/s^1.5";
  return state_unit + "/s^0.5";
}

// The unit of the F of an input's noise: (input unit) sqrt(s).
inline std::string InputNoiseUnit(const std::string& input_unit) {
  if (input_unit == "-" || input_unit.empty()) return "s^0.5";
  const std::string per_second = "/s";
  if (input_unit.size() > per_second.size() &&
      input_unit.compare(input_unit.size() - per_second.size(),
                         per_second.size(), per_second) == 0)
    return input_unit + "^0.5";
  return input_unit + "*s^0.5";
}

// The state or input of term t.
inline std::string NoiseTermName(const ModelDefinition& def,
                                 const FilterShared& shared,
                                 size_t t) {
  const int state = shared.noise_states[t];
  return state >= 0
             ? def.states[static_cast<size_t>(state)].name
             : def.inputs[static_cast<size_t>(shared.noise_inputs[t])].name;
}

inline ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return o;
}

// The filter of every segment at the current values.
struct FilterPass {
  std::vector<Eigen::MatrixXd> innovations;  // samples x ny per segment
  std::vector<FilterDiagnostics> filters;
  Eigen::MatrixXd S;     // (1/N) sum nu nu^T
  Eigen::MatrixXd B, M;  // sample-weighted means of B and C P C^T
  double det_b = std::numeric_limits<double>::quiet_NaN();  // det of B
  bool ok = false;
  std::string failure;  // why not
};

class FilterErrorProblem {
 public:
  FilterErrorProblem(const Experiment& e,
                     const ParameterSet& start,
                     const FilterErrorOptions& options)
      : e_(e),
        layout_(e, start),
        problem_(ProblemOptions()),
        solver_(options.solver) {
    if (e.segments.empty())
      throw InputError(e.spec.path, 0, 0, "no data segments to fit");
    if (!e.model->has_tape() && !e.model->is_affine()) {
      throw InputError(e.spec.path, 0, 0,
                       "filter error linearizes a nonlinear model by nested "
                       "Jets over its tape, and this C++ model has none (" +
                           e.model->why_no_tape() +
                           "): give the model as a model file, or write the "
                           "class without that");
    }
    shared_.model = e.model.get();
    shared_.outputs = e.fit_outputs;
    shared_.interpolation = options.interpolation;
    shared_.parameter_values = layout_.parameters().ModelValues();
    shared_.free_parameters = layout_.shared();
    const int ny = static_cast<int>(e.fit_outputs.size());
    shared_.measurement_variance = Eigen::VectorXd::Ones(ny);
    theta_ = layout_.SharedStart();
    local_ = layout_.LocalStart();
  }

  // The process-noise terms (per term a state, or -1 and an input), their
  // start values F_t and whether they are estimated (as q_t = F_t^2 >= 0,
  // FilterShared); with `measurement_noise`
  // also the R_j of every output but the first as unknowns ln R_j (the
  // concentrated likelihood, filter_error.h), starting there. Then the costs
  // and the Ceres problem.
  void SetUp(const std::vector<int>& states,
             const std::vector<int>& inputs,
             const std::vector<double>& start,
             bool estimate,
             const Eigen::VectorXd* measurement_noise = nullptr) {
    shared_.noise_states = states;
    shared_.noise_inputs = inputs;
    shared_.noise_intensities = Intensities(start);
    shared_.free_noise.clear();
    if (estimate) {
      for (size_t t = 0; t < states.size(); ++t) {
        shared_.free_noise.push_back(static_cast<int>(t));
        theta_.push_back(shared_.noise_intensities[t]);
      }
    }
    shared_.free_measurement_noise.clear();
    if (measurement_noise) {
      shared_.measurement_variance = *measurement_noise;
      for (int j = 1; j < num_outputs(); ++j) {
        shared_.free_measurement_noise.push_back(j);
        theta_.push_back(std::log((*measurement_noise)[j]));
      }
    }
    const int k = shared_.num_shared();
    if (k + layout_.num_local_total() == 0)
      throw InputError(e_.spec.path, 0, 0,
                       "nothing to estimate: every parameter is fixed");
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (int s = 0; s < layout_.num_segments(); ++s) {
      costs_.push_back(std::make_unique<FilterSegmentCost>(
          &shared_, &e_.segments[static_cast<size_t>(s)], layout_.segment(s)));
      // Ceres evaluates the segments on solver_.num_threads threads; with
      // fewer segments than threads each one's sensitivities take the rest.
      if (layout_.num_segments() < solver_.num_threads)
        costs_.back()->set_column_threads(solver_.num_threads);
      compressed_.push_back(
          std::make_unique<CompressedFilterCost>(costs_.back().get()));
      std::vector<double*> blocks;
      if (k > 0) blocks.push_back(theta_.data());
      if (!local_[static_cast<size_t>(s)].empty()) {
        blocks.push_back(local_[static_cast<size_t>(s)].data());
        ordering->AddElementToGroup(local_[static_cast<size_t>(s)].data(), 0);
      }
      problem_.AddResidualBlock(compressed_.back().get(), nullptr, blocks);
    }
    const int km = layout_.num_shared();
    if (k > 0) {
      ordering->AddElementToGroup(theta_.data(), 1);
      for (int i = 0; i < km; ++i) {
        const Parameter& p =
            layout_.parameters()[layout_.shared()[static_cast<size_t>(i)]];
        if (p.lower)
          problem_.SetParameterLowerBound(theta_.data(), i, *p.lower);
        if (p.upper)
          problem_.SetParameterUpperBound(theta_.data(), i, *p.upper);
        if (p.prior_mean) {
          priors_.push_back(
              std::make_unique<PriorCost>(k, i, *p.prior_mean, *p.prior_sigma));
          problem_.AddResidualBlock(priors_.back().get(), nullptr,
                                    theta_.data());
        }
      }
      // q_t = F_t^2 >= 0.
      const int kf = km + static_cast<int>(shared_.free_noise.size());
      for (int i = km; i < kf; ++i)
        problem_.SetParameterLowerBound(theta_.data(), i, 0.0);
    }
    if (layout_.num_local_total() > 0) {
      solver_.linear_solver_type =
          e_.segments.size() > 20 ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
      solver_.linear_solver_ordering = ordering;
    }
  }

  const Experiment& experiment() const { return e_; }
  const ParameterLayout& layout() const { return layout_; }
  const FilterShared& shared() const { return shared_; }
  const std::vector<double>& theta() const { return theta_; }
  const std::vector<std::vector<double>>& local() const { return local_; }
  const std::vector<std::unique_ptr<FilterSegmentCost>>& costs() const {
    return costs_;
  }
  const ceres::Solver::Options& solver_options() const { return solver_; }
  int num_outputs() const { return static_cast<int>(e_.fit_outputs.size()); }

  // The current F_t = sqrt(q_t) (free ones from theta).
  std::vector<double> NoiseValues() const {
    std::vector<double> q = shared_.noise_intensities;
    const size_t km = shared_.free_parameters.size();
    for (size_t i = 0; i < shared_.free_noise.size(); ++i)
      q[static_cast<size_t>(shared_.free_noise[i])] = theta_[km + i];
    return Deviations(q);
  }
  // The start values F_t.
  std::vector<double> NoiseStart() const {
    return Deviations(shared_.noise_intensities);
  }
  // Sets every F (the fixed values; for a problem without free ones).
  void SetNoise(const std::vector<double>& values) {
    shared_.noise_intensities = Intensities(values);
    Invalidate();
  }
  // Multiplies every free F_t by `factor` (q_t by its square).
  void ScaleFreeNoise(double factor) {
    const size_t km = shared_.free_parameters.size();
    for (size_t i = 0; i < shared_.free_noise.size(); ++i)
      theta_[km + i] *= factor * factor;
    Invalidate();
  }
  // Multiplies every free q_t and R (the fixed R_j, and the estimated ones
  // through ln R_j) by c: the concentrated likelihood's common scale.
  void ScaleConcentratedNoise(double c) {
    ScaleFreeNoise(std::sqrt(c));
    shared_.measurement_variance *= c;
    const size_t kr = MeasurementNoiseOffset();
    for (size_t i = 0; i < shared_.free_measurement_noise.size(); ++i)
      theta_[kr + i] += std::log(c);
    Invalidate();
  }
  // Lower bounds R_j >= floor[j] on the estimated R_j (as ln R_j), in the
  // problem's current scale; each estimated R_j starts at least there.
  void SetMeasurementNoiseFloor(const Eigen::VectorXd& floor) {
    const size_t kr = MeasurementNoiseOffset();
    floor_.assign(shared_.free_measurement_noise.size(),
                  -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < shared_.free_measurement_noise.size(); ++i) {
      const double f = floor[shared_.free_measurement_noise[i]];
      if (!(f > 0) || !std::isfinite(f)) continue;
      floor_[i] = std::log(f);
      theta_[kr + i] = std::max(theta_[kr + i], floor_[i]);
      problem_.SetParameterLowerBound(theta_.data(), static_cast<int>(kr + i),
                                      floor_[i]);
    }
    Invalidate();
  }
  // The outputs whose estimated R_j is at its floor.
  std::vector<int> MeasurementNoiseAtFloor() const {
    std::vector<int> at;
    const size_t kr = MeasurementNoiseOffset();
    for (size_t i = 0; i < floor_.size(); ++i) {
      if (theta_[kr + i] <= floor_[i] + 1e-9)
        at.push_back(shared_.free_measurement_noise[i]);
    }
    return at;
  }
  void SetMeasurementNoise(const Eigen::VectorXd& R) {
    shared_.measurement_variance = R;
    Invalidate();
  }
  // The current R (estimated ones from theta).
  Eigen::VectorXd MeasurementNoise() const {
    Eigen::VectorXd R = shared_.measurement_variance;
    const size_t kr = MeasurementNoiseOffset();
    for (size_t i = 0; i < shared_.free_measurement_noise.size(); ++i)
      R[shared_.free_measurement_noise[i]] = std::exp(theta_[kr + i]);
    return R;
  }
  // The weighting of the concentrated likelihood (on), or the fixed one.
  void SetConcentrated(bool on) {
    shared_.concentrated = on;
    Invalidate();
  }
  // After the concentrated fit: R held at `R` and no longer an unknown (the
  // shared block keeps its size, its trailing ln R_j unused), for the
  // uncertainty and the summary. The problem is not solved again.
  void HoldMeasurementNoise(const Eigen::VectorXd& R) {
    shared_.free_measurement_noise.clear();
    SetMeasurementNoise(R);
  }
  // The weighting of each segment: L with L^T L = B^-1 (L = chol(B)^-1,
  // lower triangular).
  void SetWeighting(const std::vector<FilterDiagnostics>& filters) {
    for (size_t s = 0; s < costs_.size(); ++s) {
      const Eigen::MatrixXd& B = filters[s].innovation_covariance;
      const Eigen::LLT<Eigen::MatrixXd> llt(B);
      const Eigen::MatrixXd L = llt.matrixL();
      costs_[s]->SetWhitening(L.triangularView<Eigen::Lower>().solve(
          Eigen::MatrixXd::Identity(B.rows(), B.cols())));
    }
    Invalidate();
  }

  // The filter of every segment at the current values, with the pooled
  // innovation statistics.
  FilterPass Run(std::vector<Eigen::MatrixXd>* states = nullptr) const {
    FilterPass pass;
    const int ny = num_outputs();
    pass.S = Eigen::MatrixXd::Zero(ny, ny);
    pass.B = Eigen::MatrixXd::Zero(ny, ny);
    pass.M = Eigen::MatrixXd::Zero(ny, ny);
    double total = 0;
    if (states) states->resize(costs_.size());
    for (size_t s = 0; s < costs_.size(); ++s) {
      Eigen::MatrixXd nu;
      FilterDiagnostics d;
      if (!costs_[s]->Innovations(theta_.data(), local_[s].data(), &nu, &d,
                                  states ? &(*states)[s] : nullptr)) {
        pass.failure = "segment '" + e_.segments[s].name + "' (" +
                       e_.segments[s].file +
                       "): the filter failed (no stabilizing solution of the "
                       "Riccati equation, or a state that is not finite)";
        return pass;
      }
      const double n = static_cast<double>(nu.rows());
      pass.S += nu.transpose() * nu;
      AddFilter(n, std::move(d), &pass);
      total += n;
      pass.innovations.push_back(std::move(nu));
    }
    pass.S /= total;
    return Pooled(total, std::move(pass));
  }

  // The steady-state filter of every segment without the runs over the
  // samples: B, M and det B of Run (no innovations, S unset); not ok when a
  // Riccati equation has no stabilizing solution.
  FilterPass SteadyState() const {
    FilterPass pass;
    const int ny = num_outputs();
    pass.B = Eigen::MatrixXd::Zero(ny, ny);
    pass.M = Eigen::MatrixXd::Zero(ny, ny);
    double total = 0;
    for (size_t s = 0; s < costs_.size(); ++s) {
      FilterDiagnostics d;
      if (!costs_[s]->SteadyState(theta_.data(), local_[s].data(), &d)) {
        pass.failure = "segment '" + e_.segments[s].name +
                       "': no stabilizing solution of the Riccati equation";
        return pass;
      }
      const double n = static_cast<double>(e_.segments[s].samples());
      AddFilter(n, std::move(d), &pass);
      total += n;
    }
    return Pooled(total, std::move(pass));
  }

  void Solve(const ceres::Solver::Options& options,
             ceres::Solver::Summary* summary) {
    ceres::Solve(options, &problem_, summary);
  }

 private:
  // A segment's filter (n samples) into the pass's sums of B and M.
  static void AddFilter(double n, FilterDiagnostics&& d, FilterPass* pass) {
    pass->B += n * d.innovation_covariance;
    pass->M += n * d.output_covariance;
    pass->filters.push_back(std::move(d));
  }
  // The sample-weighted means of B and M over `total` samples, and det B.
  static FilterPass Pooled(double total, FilterPass pass) {
    pass.B /= total;
    pass.M /= total;
    pass.det_b = pass.B.determinant();
    pass.ok = std::isfinite(pass.det_b) && pass.det_b > 0;
    if (!pass.ok) pass.failure = "the innovation covariance is singular";
    return pass;
  }

  void Invalidate() {
    for (auto& c : compressed_) c->Invalidate();
  }
  static std::vector<double> Intensities(const std::vector<double>& F) {
    std::vector<double> q(F.size());
    for (size_t t = 0; t < F.size(); ++t) q[t] = F[t] * F[t];
    return q;
  }
  static std::vector<double> Deviations(const std::vector<double>& q) {
    std::vector<double> F(q.size());
    for (size_t t = 0; t < q.size(); ++t) F[t] = std::sqrt(std::max(0.0, q[t]));
    return F;
  }
  // Where the estimated ln R_j begin in theta.
  size_t MeasurementNoiseOffset() const {
    return shared_.free_parameters.size() + shared_.free_noise.size();
  }

  const Experiment& e_;
  ParameterLayout layout_;
  FilterShared shared_;
  // [free model parameters | free q_t = F_t^2 | free ln R_j]
  std::vector<double> theta_;
  std::vector<std::vector<double>> local_;
  std::vector<double> floor_;  // ln of the estimated R_j's floors
  std::vector<std::unique_ptr<FilterSegmentCost>> costs_;
  std::vector<std::unique_ptr<CompressedFilterCost>> compressed_;
  std::vector<std::unique_ptr<ceres::CostFunction>> priors_;
  ceres::Problem problem_;
  ceres::Solver::Options solver_;
};

}  // namespace flightid::internal
