#include "flightid/core/fit_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "flightid/core/enum_names.h"
#include "flightid/core/format.h"

namespace flightid {

namespace {
constexpr EnumName<FitTermination> kTerminations[] = {
    {FitTermination::kConverged, "converged"},
    {FitTermination::kNoConvergence, "no_convergence"},
    {FitTermination::kFailure, "failure"},
    {FitTermination::kFailedCheck, "failed_check"},
};
}  // namespace

std::string ToString(FitTermination v) { return NameOf(kTerminations, v); }
bool FromString(std::string_view s, FitTermination* v) {
  return ValueOf(kTerminations, s, v);
}

EstimatedParameter EstimatedParameter::Declared(const Parameter& p) {
  EstimatedParameter e;
  static_cast<Parameter&>(e) = p;
  e.start = p.value;
  e.standard_error = p.free ? std::numeric_limits<double>::quiet_NaN() : 0.0;
  e.corrected_standard_error = e.standard_error;
  return e;
}

Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& c) {
  Eigen::MatrixXd r = c;
  for (Eigen::Index a = 0; a < c.rows(); ++a) {
    for (Eigen::Index b = 0; b < c.cols(); ++b) {
      const double d = std::sqrt(c(a, a) * c(b, b));
      r(a, b) = d > 0 ? c(a, b) / d : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return r;
}

bool FitSummary::IsSolutionUsable() const {
  if (!converged()) return false;
  for (const auto& e : estimates) {
    if (e.free && !e.identifiable) return false;
  }
  return true;
}

Eigen::MatrixXd FitSummary::Correlation() const {
  return CorrelationFromCovariance(covariance);
}

ParameterSet FitSummary::FittedParameters() const {
  ParameterSet set;
  for (const auto& e : estimates) {
    if (e.kind == ParameterKind::kModel)
      set.Add(static_cast<const Parameter&>(e));
  }
  return set;
}

ParameterSet FitSummary::MovedTo(const ParameterSet& start) const {
  ParameterSet moved = start;
  for (const auto& e : estimates) {
    if (e.kind == ParameterKind::kModel) moved.SetValue(e.name, e.value);
    if (e.kind == ParameterKind::kShift) {  // a channel's time shift
      const int i = moved.Find(e.name, ParameterKind::kShift);
      if (i >= 0) {
        moved[i].value = e.value;
      } else {
        moved.Add(e);
      }
    }
  }
  return moved;
}

const EstimatedParameter* FitSummary::Find(const std::string& name) const {
  for (const auto& e : estimates) {
    if (e.kind == ParameterKind::kModel && e.name == name) return &e;
  }
  return nullptr;
}

std::string FitSummary::BriefReport() const {
  std::ostringstream o;
  if (IsFrequencyDomain(method)) {  // flightid/identify/frequency_estimators.h
    o << (method == FitMethod::kFrequencyEquationError
              ? "frequency-domain equation error: "
              : "frequency-domain output error: ")
      << (converged() ? "" : "NOT converged: ") << message << ", "
      << FormatNumber("%.3g", wall_time_s * 1000.0) << " ms";
    return o.str();
  }
  if (method == FitMethod::kEquationError ||
      method == FitMethod::kStepwiseRegression) {
    o << (method == FitMethod::kEquationError ? ""
                                              : "stepwise regression, then ")
      << "equation error: " << message << ", "
      << FormatNumber("%.3g", wall_time_s * 1000.0) << " ms";
    return o.str();
  }
  o << (method == FitMethod::kFlightPathReconstruction
            ? "flight-path reconstruction (output error): "
        : method == FitMethod::kFilterError ? "filter error: "
                                            : "output error: ")
    << (converged() ? "converged"
        : termination == FitTermination::kFailedCheck
            ? "converged, but NOT TO BE TRUSTED"
            : "NOT converged")
    << " after " << relaxations << " noise relaxations, " << solver_iterations
    << " solver iterations, " << FormatNumber("%.3g", wall_time_s * 1000.0)
    << " ms; " << message;
  if (robust_loss != RobustLoss::kNone) {
    o << "; robust " << ToString(robust_loss)
      << " loss: " << FormatNumber("%.2f", 100.0 * downweighted_fraction)
      << " % of the samples weighted below 0.5";
  }
  return o.str();
}

std::string FitSummary::FullReport() const {
  std::ostringstream o;
  o << BriefReport() << "\n\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "  %-12s %-10s %14s %12s %12s %8s %14s  %s\n",
                "parameter", "segment", "estimate", "std error", "corrected",
                "% sigma", "start", "unit");
  o << buf;
  for (const auto& e : estimates) {
    if (!e.free) {
      std::snprintf(buf, sizeof(buf),
                    "  %-12s %-10s %14.6g %12s %12s %8s %14.6g  %s (fixed)\n",
                    e.name.c_str(), e.segment.c_str(), e.value, "-", "-", "-",
                    e.start, e.unit.c_str());
    } else if (!e.identifiable) {
      std::snprintf(buf, sizeof(buf),
                    "  %-12s %-10s %14.6g %12s %12s %8s %14.6g  %s\n",
                    e.name.c_str(), e.segment.c_str(), e.value, "not identif.",
                    "-", "-", e.start, e.unit.c_str());
    } else {
      std::snprintf(
          buf, sizeof(buf),
          "  %-12s %-10s %14.6g %12.3g %12.3g %8.2f %14.6g  %s%s\n",
          e.name.c_str(), e.segment.c_str(), e.value, e.standard_error,
          e.corrected_standard_error,
          100.0 * e.standard_error / std::max(1e-300, std::abs(e.value)),
          e.start, e.unit.c_str(), e.at_bound ? " (at bound)" : "");
    }
    o << buf;
  }
  o << "\n  noise covariance R (diagonal):";
  for (Eigen::Index j = 0; j < noise_variance.size(); ++j) {
    o << " " << output_names[static_cast<size_t>(j)] << " "
      << FormatNumber("%.4g", noise_variance[j]) << " ("
      << output_units[static_cast<size_t>(j)] << ")^2";
  }
  o << "\n\n";
  std::snprintf(buf, sizeof(buf), "  %-10s %-8s %8s %14s %8s %8s\n", "segment",
                "output", "samples", "rms", "Theil", "R^2");
  o << buf;
  for (const auto& f : fits) {
    std::snprintf(buf, sizeof(buf),
                  "  %-10s %-8s %8d %10.4g %-3s %8.4f %8.4f\n",
                  f.segment.c_str(), f.output.c_str(), f.samples, f.rms,
                  f.unit.c_str(), f.theil, f.r_squared);
    o << buf;
  }
  for (const auto& w : warnings) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace flightid
