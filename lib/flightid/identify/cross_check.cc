#include "flightid/identify/cross_check.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/equation_error.h"
#include "flightid/models/linearize.h"

namespace flightid {

namespace {

double Sigma(const EstimatedParameter& p) {
  return std::isfinite(p.corrected_standard_error) &&
                 p.corrected_standard_error > 0
             ? p.corrected_standard_error
             : p.standard_error;
}

std::string ModeList(const std::vector<std::complex<double>>& modes) {
  std::string text;
  for (const auto& lambda : modes) {
    if (lambda.imag() < 0) continue;  // one of each complex pair
    text += (text.empty() ? "" : "; ") + DescribeMode(lambda);
  }
  return text.empty() ? "none" : text;
}

// The first sample of the first segment: its initial state and inputs, the
// trim the maneuver starts from.
void FirstSample(const Experiment& e,
                 std::vector<double>* x0,
                 std::vector<double>* u0) {
  const Segment& first = e.segments.front();
  x0->assign(first.initial_state.data(),
             first.initial_state.data() + first.initial_state.size());
  u0->resize(static_cast<size_t>(first.inputs.cols()));
  for (Eigen::Index j = 0; j < first.inputs.cols(); ++j)
    (*u0)[static_cast<size_t>(j)] = first.inputs(0, j);
}

}  // namespace

std::vector<std::complex<double>> ModelEigenvalues(
    const Experiment& e, const ParameterSet& parameters) {
  if (e.segments.empty()) return {};
  std::vector<double> x0, u0;
  FirstSample(e, &x0, &u0);
  StateSpaceModel linear;
  try {
    linear = LinearizeModel(*e.model, parameters.ModelValues(), x0, u0);
  } catch (const NumericalError&) {
    return {};  // not finite there: the fit's own checks name the cause
  }
  if (linear.A.size() == 0 || !linear.A.allFinite()) return {};
  const Eigen::VectorXcd lambda =
      Eigen::EigenSolver<Eigen::MatrixXd>(linear.A, false).eigenvalues();
  std::vector<std::complex<double>> sorted(lambda.data(),
                                           lambda.data() + lambda.size());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return sorted;
}

double LongestSegment(const Experiment& e) {
  double longest = 0;
  for (const Segment& s : e.segments) {
    if (s.time.size() > 1)
      longest = std::max(longest, s.time.back() - s.time.front());
  }
  return longest;
}

std::vector<std::complex<double>> UnstableModes(
    const std::vector<std::complex<double>>& eigenvalues, double duration_s) {
  std::vector<std::complex<double>> unstable;
  for (const auto& lambda : eigenvalues) {
    if (lambda.real() * duration_s > kModeGrowth) unstable.push_back(lambda);
  }
  return unstable;
}

std::string DescribeMode(const std::complex<double>& lambda) {
  const double re = lambda.real(), im = std::abs(lambda.imag());
  if (im == 0.0) {
    std::string text = FormatNumber("%+.4g", re) + " 1/s";
    if (re > 0) {
      text +=
          " (doubles in " + FormatNumber("%.3g", std::log(2.0) / re) + " s)";
    }
    return text;
  }
  const double wn = std::abs(lambda);
  return FormatNumber("%+.4g", re) + " +- " + FormatNumber("%.4g", im) +
         "j 1/s (zeta " + FormatNumber("%.3g", -re / wn) + ", wn " +
         FormatNumber("%.4g", wn) + " rad/s)";
}

std::string CrossCheck::Warning() const {
  if (!disagrees()) return "";
  std::string text =
      "output error and the independent equation-error estimate disagree";
  if (stability_disagrees) {
    text += " on stability: the output-error model has " +
            std::to_string(UnstableModes(fit_modes, duration_s).size()) +
            " unstable mode(s) (modes " + ModeList(fit_modes) +
            "), equation error " +
            std::to_string(UnstableModes(regression_modes, duration_s).size()) +
            " (modes " + ModeList(regression_modes) + ")";
  }
  if (!disagreeing_estimates.empty()) {
    text += stability_disagrees ? "; and on " : " on ";
    for (size_t i = 0; i < disagreeing_estimates.size(); ++i)
      text += (i ? "; " : "") + disagreeing_estimates[i];
  }
  return text;
}

CrossCheck RunIndependentEstimate(const Experiment& e,
                                  const ParameterSet& start) {
  try {
    return CrossCheckWith(e, start, EstimateEquationError(e, start));
  } catch (const InputError& error) {
    CrossCheck check;
    check.skipped = error.what();
    return check;
  } catch (const NumericalError& error) {
    CrossCheck check;
    check.skipped = error.what();
    return check;
  }
}

CrossCheck CrossCheckWith(const Experiment& e,
                          const ParameterSet& start,
                          FitSummary regression) {
  CrossCheck check;
  check.duration_s = LongestSegment(e);
  check.regression = std::move(regression);
  check.available = true;
  check.regression_parameters = check.regression.MovedTo(start);
  check.regression_modes = ModelEigenvalues(e, check.regression_parameters);
  return check;
}

void CompareWithIndependentEstimate(const Experiment& e,
                                    const FitSummary& fit,
                                    CrossCheck* check) {
  check->stability_disagrees = false;
  check->disagreeing_estimates.clear();
  if (!check->available) return;
  check->fit_modes = ModelEigenvalues(e, fit.FittedParameters());
  if (!check->fit_modes.empty() && !check->regression_modes.empty()) {
    check->stability_disagrees =
        UnstableModes(check->fit_modes, check->duration_s).size() !=
        UnstableModes(check->regression_modes, check->duration_s).size();
  }
  for (const EstimatedParameter& oe : fit.estimates) {
    if (oe.kind != ParameterKind::kModel || !oe.free || !oe.identifiable)
      continue;
    const EstimatedParameter* ee = check->regression.Find(oe.name);
    if (!ee || !ee->free || !ee->identifiable) continue;
    const double difference = oe.value - ee->value;
    const double sigma = std::hypot(Sigma(oe), Sigma(*ee));
    const double scale = std::max(std::abs(oe.value), std::abs(ee->value));
    if (!(std::abs(difference) > 5.0 * sigma) ||
        !(std::abs(difference) > 0.1 * scale))
      continue;
    check->disagreeing_estimates.push_back(
        oe.name + " (output error " + FormatSignificant(oe.value, 4) + " +- " +
        FormatSignificant(Sigma(oe), 2) + ", equation error " +
        FormatSignificant(ee->value, 4) + " +- " +
        FormatSignificant(Sigma(*ee), 2) + " " + oe.unit + ": " +
        FormatNumber("%.3g", std::abs(difference) / sigma) + " sigma)");
  }
}

double LargestColoredRatio(const FitSummary& fit, std::string* name) {
  double largest = 1.0;
  for (const EstimatedParameter& p : fit.estimates) {
    if (!p.free || !p.identifiable || !(p.standard_error > 0) ||
        !std::isfinite(p.corrected_standard_error))
      continue;
    const double ratio = p.corrected_standard_error / p.standard_error;
    if (ratio > largest) {
      largest = ratio;
      if (name) *name = p.name;
    }
  }
  return largest;
}

std::optional<std::string> UnstableModelWarning(const Experiment& e,
                                                const ParameterSet& parameters,
                                                const std::string& what) {
  const double duration = LongestSegment(e);
  const std::vector<std::complex<double>> unstable =
      UnstableModes(ModelEigenvalues(e, parameters), duration);
  if (unstable.empty()) return std::nullopt;
  const std::complex<double>& worst = unstable.front();
  return what + " is unstable (modes " + ModeList(unstable) + "): flown open " +
         "loop over the " + FormatNumber("%.3g", duration) +
         " s segment its response, and output error's sensitivities with it, "
         "grow by e^(lambda T) = " +
         FormatNumber("%.2g", std::exp(worst.real() * duration)) +
         "; output error's estimates rest on a simulation this sensitive: "
         "multiple shooting (fit: multiple_shooting: always) or filter error "
         "keep it bounded (README, \"The methods\")";
}

std::optional<std::string> WhitenessWarning(const FitSummary& fit) {
  std::string name;
  const double ratio = LargestColoredRatio(fit, &name);
  if (!(ratio > kColoredRatio)) return std::nullopt;
  return "residuals far from white: the colored-residual standard error of " +
         name + " is " + FormatNumber("%.3g", ratio) +
         " times its Cramer-Rao bound (the bundled fits of good models give "
         "1.0 to 7.0); the data hold dynamics the model misses (turbulence, an "
         "unmodelled mode, feedback through an input) or the fit is at a "
         "wrong minimum: quote the corrected sigma, and check the model";
}

std::vector<std::string> ClosedLoopWarnings(const Experiment& e) {
  std::vector<std::string> warnings;
  if (e.segments.empty()) return warnings;
  const ModelDefinition& def = e.model->definition();
  // Which state equations an input enters directly (B != 0 at the start
  // values): a state an input drives directly, such as an actuator, follows it
  // by causation, not by feedback, and is left out of that input's
  // regressors, unless the input drives every state.
  std::vector<double> x0, u0;
  FirstSample(e, &x0, &u0);
  Eigen::MatrixXd B;
  try {
    B = LinearizeModel(*e.model, e.parameters.ModelValues(), x0, u0).B;
  } catch (const NumericalError&) {
    return warnings;
  }
  for (const Segment& seg : e.segments) {
    const Eigen::Index n = seg.inputs.rows();
    for (Eigen::Index j = 0; j < seg.inputs.cols(); ++j) {
      const Eigen::VectorXd u = seg.inputs.col(j);
      const double total = (u.array() - u.mean()).matrix().squaredNorm();
      // A constant input (a thrust held by a step at t = 0) has nothing to
      // explain: its rounding would look explained.
      if (!u.allFinite() || !(std::sqrt(total / static_cast<double>(n)) >
                              1e-9 * u.cwiseAbs().maxCoeff()))
        continue;
      std::vector<Eigen::Index> states;
      for (int pass = 0; pass < 2 && states.empty(); ++pass) {
        for (Eigen::Index i = 0; i < seg.measured_states.cols(); ++i) {
          const bool driven = B.rows() > i && B.cols() > j && B(i, j) != 0.0;
          if (seg.measured_states.col(i).allFinite() && (pass == 1 || !driven))
            states.push_back(i);
        }
      }
      if (states.empty() || n <= static_cast<Eigen::Index>(states.size()) + 1)
        continue;
      Eigen::MatrixXd X(n, static_cast<Eigen::Index>(states.size()) + 1);
      std::string state_names;
      for (size_t k = 0; k < states.size(); ++k) {
        X.col(static_cast<Eigen::Index>(k)) =
            seg.measured_states.col(states[k]);
        state_names +=
            (k ? ", " : "") + def.states[static_cast<size_t>(states[k])].name;
      }
      X.col(X.cols() - 1).setOnes();
      const double r2 =
          1.0 -
          (u - X * X.colPivHouseholderQr().solve(u)).squaredNorm() / total;
      if (r2 < kClosedLoopR2) continue;
      warnings.push_back(
          "closed loop? in segment " + seg.name + " the measured states (" +
          state_names + ") explain input " +
          def.inputs[static_cast<size_t>(j)].name +
          " to R^2 = " + FormatNumber("%.3f", r2) +
          ": if it is fed back from them (a flight control system), output "
          "error flown from it can trade the derivatives against the "
          "feedback and land on a wrong model (Klein & Morelli 2006, sec. "
          "9.5); put the control law in the model with the pilot input "
          "measured");
    }
  }
  return warnings;
}

double OutputErrorCost(const FitSummary& fit) {
  double samples = 0;
  for (const SegmentTimeHistory& s : fit.segments) samples += s.samples();
  double log_det = 0;
  for (Eigen::Index j = 0; j < fit.noise_variance.size(); ++j) {
    if (!(fit.noise_variance[j] > 0) || !std::isfinite(fit.noise_variance[j]))
      return std::numeric_limits<double>::infinity();
    log_det += std::log(fit.noise_variance[j]);
  }
  return 0.5 * samples * log_det;
}

}  // namespace flightid
