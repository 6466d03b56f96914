#include "flightid/identify/recursive_frequency_estimator.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "flightid/core/error.h"
#include "flightid/identify/internal/frequency_core.h"
#include "flightid/identify/internal/state_regressors.h"

namespace flightid {

RecursiveFrequencyEquationError::RecursiveFrequencyEquationError(
    std::shared_ptr<const CompiledModel> model,
    const ParameterSet& start,
    FourierRule rule)
    : model_(std::move(model)), start_(start.ModelParameters()), rule_(rule) {
  FLIGHTID_CHECK(start_.size() == model_->num_parameters());
  if (rule_ == FourierRule::kCubic)
    throw InputError(
        "the recursive frequency-domain estimator applies the Euler or the "
        "trapezoidal rule (the cubic end weights need the last four samples "
        "at every solve)");
  for (int i = 0; i < start_.size(); ++i) {
    if (start_[i].free) free_.push_back(i);
  }
  if (free_.empty())
    throw InputError("nothing to estimate: every parameter is fixed");
  regressors_ = std::make_unique<internal::StateRegressors>(
      *model_, free_, start_.ModelValues());
}

RecursiveFrequencyEquationError::~RecursiveFrequencyEquationError() = default;

Eigen::Index RecursiveFrequencyEquationError::samples() const {
  return transform_ ? transform_->samples() : 0;
}

void RecursiveFrequencyEquationError::StartManeuver(
    double sample_period_s, const Eigen::VectorXd& frequencies_rad_per_s) {
  for (auto& rows : CurrentRows()) done_.push_back(std::move(rows));
  ++maneuver_;
  dt_ = sample_period_s;
  frequencies_ = frequencies_rad_per_s;
  transform_.reset();  // made at the first sample (the channels need the
                       // structure of the regressors)
}

void RecursiveFrequencyEquationError::Update(const double* x, const double* u) {
  FLIGHTID_CHECK(maneuver_ >= 0);
  regressors_->Evaluate(x, u, &phi_, &constant_);
  if (!layout_) {
    const int n = model_->num_states(), m = model_->num_inputs();
    Eigen::VectorXd free_start(static_cast<Eigen::Index>(free_.size()));
    for (size_t j = 0; j < free_.size(); ++j)
      free_start[static_cast<Eigen::Index>(j)] = start_[free_[j]].value;
    layout_ =
        std::make_unique<internal::RegressorLayout>(internal::AnalyzeRegressors(
            *regressors_, Eigen::Map<const Eigen::VectorXd>(x, n),
            Eigen::Map<const Eigen::VectorXd>(u, m), free_start));
    for (int j : layout_->estimated)
      estimated_.push_back(free_[static_cast<size_t>(j)]);
  }
  if (!transform_)
    transform_ = std::make_unique<RecursiveFourierTransform>(
        frequencies_, dt_, layout_->channels());
  const ModelDefinition& def = model_->definition();
  if (!regressors_->IsLinearAt(x, u, phi_, constant_)) {
    throw InputError(def.file, 0, 0,
                     "frequency_equation_error needs state equations linear "
                     "in the free parameters; " +
                         def.name + " is not (use method: output_error)");
  }
  last_.resize(layout_->channels());
  if (!layout_->Fill(x, phi_, constant_, last_.data())) {
    throw InputError(def.file, 0, 0,
                     "frequency_equation_error: a regressor of " + def.name +
                         " that is zero at the first sample is not zero at "
                         "sample " +
                         std::to_string(transform_->samples()) +
                         " of maneuver " + std::to_string(maneuver_ + 1));
  }
  transform_->Update(last_.data());
  if (transform_->samples() == 1) first_ = last_;
}

std::vector<internal::EquationRows>
RecursiveFrequencyEquationError::CurrentRows() const {
  if (!transform_ || transform_->samples() < 2) return {};
  const int n = model_->num_states();
  const Eigen::VectorXd& w = transform_->frequencies_rad_per_s();
  Eigen::MatrixXcd T = transform_->transforms();
  if (rule_ == FourierRule::kTrapezoidal) {
    const Eigen::VectorXcd& phasor = transform_->last_phasors();
    for (Eigen::Index c = 0; c < T.cols(); ++c)
      T.col(c) -=
          0.5 * dt_ *
          (Eigen::VectorXcd::Constant(w.size(), first_[c]) + last_[c] * phasor);
  }
  const double duration = static_cast<double>(transform_->samples() - 1) * dt_;
  return internal::TransformedEquations(*layout_, T, w, first_.head(n),
                                        last_.head(n), duration,
                                        1.0 / std::sqrt(dt_ * duration));
}

RecursiveFrequencyEstimate RecursiveFrequencyEquationError::Solve() const {
  RecursiveFrequencyEstimate out;
  out.maneuver = maneuver_;
  out.time_s =
      transform_ ? static_cast<double>(transform_->samples() - 1) * dt_ : 0.0;
  const Eigen::Index k = static_cast<Eigen::Index>(estimated_.size());
  out.values = out.standard_errors =
      Eigen::VectorXd::Constant(k, std::numeric_limits<double>::quiet_NaN());
  std::vector<internal::EquationRows> rows = done_;
  for (auto& r : CurrentRows()) rows.push_back(std::move(r));
  if (rows.empty() || k == 0) {
    out.message = "too few samples";
    return out;
  }
  try {
    const internal::FrequencyEquationSolution s =
        internal::SolveFrequencyEquations(rows, model_->num_states(),
                                          static_cast<int>(k));
    out.usable = s.usable;
    out.message = s.message;
    if (s.usable) {
      out.values = s.theta;
      out.covariance = s.covariance;
      out.standard_errors = s.covariance.diagonal().cwiseSqrt();
    }
  } catch (const InputError& e) {
    out.message = e.what();  // fewer equations than parameters so far
  }
  return out;
}

RecursiveFrequencyHistory ReplayRecursiveFrequencyEquationError(
    const Experiment& e,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options,
    double interval_s) {
  std::string why;
  if (!options.IsValid(&why))
    throw InputError(e.spec.path, 0, 0, "fit: " + why);
  if (!(interval_s > 0))
    throw InputError("the interval between printed estimates must be > 0 s");
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  RecursiveFrequencyHistory h;
  std::vector<int> free;
  for (int i = 0; i < model.num_parameters(); ++i) {
    if (start[i].free) free.push_back(i);
  }
  std::string log;
  const std::vector<Eigen::MatrixXd> states =
      internal::StatesForEquationError(e, start.ModelValues(), free, &log);
  if (!log.empty()) h.notes.push_back(log.substr(0, log.size() - 1));
  RecursiveFrequencyEquationError estimator(e.model, start, options.rule);
  double seconds = 0;
  long updates = 0;
  for (size_t g = 0; g < e.segments.size(); ++g) {
    const Segment& seg = e.segments[g];
    Eigen::VectorXd w;
    try {
      w = AnalysisFrequencies(seg, options);
    } catch (const InputError& error) {
      throw InputError(e.spec.path, e.spec.fit.source_line, 0, error.what());
    }
    estimator.StartManeuver(seg.dt, w);
    h.segments.push_back(seg.name);
    const Eigen::MatrixXd x = states[g];
    const Eigen::MatrixXd u = seg.inputs;
    Eigen::VectorXd xk(x.cols()), uk(u.cols());
    double next = interval_s;
    for (Eigen::Index k = 0; k < seg.samples(); ++k) {
      xk = x.row(k).transpose();
      uk = u.row(k).transpose();
      const auto t0 = std::chrono::steady_clock::now();
      estimator.Update(xk.data(), uk.data());
      seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
              .count();
      ++updates;
      const double t = static_cast<double>(k) * seg.dt;
      const bool last = k + 1 == seg.samples();
      if (last || t >= next - 1e-9 * seg.dt) {
        h.estimates.push_back(estimator.Solve());
        while (next <= t + 1e-9 * seg.dt) next += interval_s;
      }
    }
  }
  h.parameters = estimator.estimated();
  for (int i : h.parameters) {
    h.names.push_back(def.parameters[static_cast<size_t>(i)].name);
    h.units.push_back(start[i].unit);
  }
  h.update_seconds_per_sample =
      updates > 0 ? seconds / static_cast<double>(updates) : 0.0;
  return h;
}

}  // namespace flightid
