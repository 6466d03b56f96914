#include "flightid/frequency/recursive_fourier.h"

#include <cmath>

#include "flightid/core/error.h"

namespace flightid {

namespace {
constexpr Eigen::Index kReanchorSamples = 1024;
}  // namespace

RecursiveFourierTransform::RecursiveFourierTransform(const Eigen::VectorXd& w,
                                                     double dt,
                                                     int channels)
    : w_(w), dt_(dt), channels_(channels) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError("recursive Fourier transform: sample period " +
                     FormatNumber("%.6g", dt) + " s is not positive");
  if (channels < 1 || !w.allFinite())
    throw InputError(
        "recursive Fourier transform: needs >= 1 channel and finite "
        "frequencies");
  rotation_.resize(w.size());
  for (Eigen::Index m = 0; m < w.size(); ++m)
    rotation_[m] = std::polar(1.0, -w[m] * dt);
  Reset();
}

void RecursiveFourierTransform::Reset() {
  samples_ = 0;
  next_phasor_ = Eigen::VectorXcd::Ones(w_.size());
  last_phasor_ = Eigen::VectorXcd::Ones(w_.size());
  sums_ = Eigen::MatrixXcd::Zero(w_.size(), channels_);
}

void RecursiveFourierTransform::Update(const double* x) {
  const Eigen::Index M = w_.size();
  if (samples_ % kReanchorSamples == 0 && samples_ > 0) {
    for (Eigen::Index m = 0; m < M; ++m)
      next_phasor_[m] =
          std::polar(1.0, -w_[m] * dt_ * static_cast<double>(samples_));
  }
  // Real-times-complex products written out on the parts (no complex
  // multiply of a real).
  double* sums = reinterpret_cast<double*>(sums_.data());
  const double* phasor = reinterpret_cast<const double*>(next_phasor_.data());
  for (int c = 0; c < channels_; ++c) {
    const double v = x[c] * dt_;
    double* column = sums + 2 * M * c;
    for (Eigen::Index m = 0; m < M; ++m) {
      column[2 * m] += v * phasor[2 * m];
      column[2 * m + 1] += v * phasor[2 * m + 1];
    }
  }
  last_phasor_ = next_phasor_;
  next_phasor_.array() *= rotation_.array();
  ++samples_;
}

bool RealTimeFrequencyRegressionOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "real-time frequency regression: " + m;
    return false;
  };
  if (frequencies_rad_per_s.size() == 0) return fail("no frequencies");
  if (!(sample_period_s > 0)) return fail("sample_period_s must be > 0");
  if (num_states < 1 || num_inputs < 0)
    return fail("num_states must be >= 1 and num_inputs >= 0");
  if (rule != FourierRule::kEuler && rule != FourierRule::kTrapezoidal)
    return fail("the rule must be euler or trapezoidal");
  if (!regressors.empty() && static_cast<int>(regressors.size()) != num_states)
    return fail("one regressor list per state equation is needed");
  for (const auto& list : regressors) {
    if (list.empty()) return fail("a state equation has no regressors");
    for (int r : list)
      if (r < 0 || r >= num_states + num_inputs)
        return fail("regressor index " + std::to_string(r) + " out of range");
  }
  return regression.IsValid(why);
}

namespace {
const RealTimeFrequencyRegressionOptions& Checked(
    const RealTimeFrequencyRegressionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  return options;
}
}  // namespace

RealTimeFrequencyRegression::RealTimeFrequencyRegression(
    const RealTimeFrequencyRegressionOptions& options)
    : options_(Checked(options)),
      transform_(options.frequencies_rad_per_s,
                 options.sample_period_s,
                 options.num_states + options.num_inputs) {
  if (options_.regressors.empty()) {
    std::vector<int> all;
    for (int r = 0; r < options_.num_states + options_.num_inputs; ++r)
      all.push_back(r);
    options_.regressors.assign(static_cast<size_t>(options_.num_states), all);
  }
  scratch_.resize(
      static_cast<size_t>(options_.num_states + options_.num_inputs));
  Reset();
}

void RealTimeFrequencyRegression::Reset() {
  transform_.Reset();
  first_ = last_ =
      Eigen::VectorXd::Zero(options_.num_states + options_.num_inputs);
}

void RealTimeFrequencyRegression::Update(const double* state,
                                         const double* input) {
  const int n = options_.num_states;
  for (int i = 0; i < n; ++i) scratch_[static_cast<size_t>(i)] = state[i];
  for (int j = 0; j < options_.num_inputs; ++j)
    scratch_[static_cast<size_t>(n + j)] = input[j];
  transform_.Update(scratch_.data());
  last_ = Eigen::Map<const Eigen::VectorXd>(
      scratch_.data(), static_cast<Eigen::Index>(scratch_.size()));
  if (transform_.samples() == 1) first_ = last_;
}

FrequencyRegressionSummary RealTimeFrequencyRegression::Solve(
    int equation) const {
  if (equation < 0 || equation >= options_.num_states)
    throw InputError("real-time frequency regression: no state equation " +
                     std::to_string(equation));
  if (transform_.samples() < 1)
    throw InputError("real-time frequency regression: no samples yet");
  const Eigen::VectorXd& w = options_.frequencies_rad_per_s;
  const Eigen::Index M = w.size();
  const double dt = options_.sample_period_s;
  const Eigen::VectorXcd& phasor = transform_.last_phasors();
  auto transform = [&](int channel) {
    Eigen::VectorXcd X = transform_.transforms().col(channel);
    if (options_.rule == FourierRule::kTrapezoidal)
      X -= 0.5 * dt *
           (Eigen::VectorXcd::Constant(M, first_[channel]) +
            last_[channel] * phasor);
    return X;
  };
  const std::vector<int>& list =
      options_.regressors[static_cast<size_t>(equation)];
  Eigen::MatrixXcd X(M, static_cast<Eigen::Index>(list.size()));
  std::vector<std::string> names;
  for (size_t r = 0; r < list.size(); ++r) {
    X.col(static_cast<Eigen::Index>(r)) = transform(list[r]);
    names.push_back(list[r] < options_.num_states
                        ? "x_" + std::to_string(list[r])
                        : "u_" + std::to_string(list[r] - options_.num_states));
  }
  const std::complex<double> j(0.0, 1.0);
  Eigen::VectorXcd Z =
      j * w.cast<std::complex<double>>().cwiseProduct(transform(equation));
  if (options_.end_terms)
    Z += last_[equation] * phasor -
         Eigen::VectorXcd::Constant(M, first_[equation]);
  return SolveFrequencyRegression(X, Z, options_.regression, names);
}

std::vector<FrequencyRegressionSummary> RealTimeFrequencyRegression::SolveAll()
    const {
  std::vector<FrequencyRegressionSummary> out;
  for (int i = 0; i < options_.num_states; ++i) out.push_back(Solve(i));
  return out;
}

}  // namespace flightid
