#include "flightid/identify/internal/frequency_fit_common.h"

#include <cmath>
#include <limits>

#include "flightid/core/error.h"
#include "flightid/core/format.h"

namespace flightid::internal {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
std::string Hz(double f) { return FormatNumber("%.4g", f); }
}  // namespace

double Duration(const Segment& s) {
  return static_cast<double>(s.samples() - 1) * s.dt;
}
// The row scale 1/sqrt(dt T): white noise of variance r per sample has
// E|X|^2 = dt^2 r (N - 3/2) ~ dt T r under the trapezoidal rule.
double RowScale(const Segment& s) {
  return 1.0 / std::sqrt(s.dt * Duration(s));
}

std::string BandText(const FrequencyEstimatorOptions& o) {
  return Hz(o.min_frequency_hz) + " to " + Hz(o.max_frequency_hz) + " Hz" +
         (o.spacing_hz > 0 ? " every " + Hz(o.spacing_hz) + " Hz"
                           : " at each maneuver's resolution 1/T");
}

// AnalysisFrequencies with the experiment file and its fit: line in the
// message.
Eigen::VectorXd FrequenciesOf(const Experiment& e,
                              const Segment& segment,
                              const FrequencyEstimatorOptions& options) {
  try {
    return AnalysisFrequencies(segment, options);
  } catch (const InputError& error) {
    throw InputError(e.spec.path, e.spec.fit.source_line, 0, error.what());
  }
}

std::vector<int> FreeModelParameters(const ParameterSet& p, int count) {
  std::vector<int> free;
  for (int i = 0; i < count; ++i) {
    if (p[i].free) free.push_back(i);
  }
  return free;
}

// "Z0, M0"
std::string Names(const ModelDefinition& def,
                  const std::vector<int>& free,
                  const std::vector<int>& positions) {
  std::string s;
  for (int j : positions)
    s += (s.empty() ? "" : ", ") +
         def.parameters[static_cast<size_t>(free[static_cast<size_t>(j)])].name;
  return s;
}

// The warnings of the correlations and identifiability of the free estimates.
void WarnAboutEstimates(const FrequencyEstimatorOptions& o, FitSummary* s) {
  const Eigen::MatrixXd r = s->Correlation();
  for (Eigen::Index a = 0; a < r.rows(); ++a) {
    const auto& est = s->estimates[static_cast<size_t>(
        s->free_indices[static_cast<size_t>(a)])];
    const std::string label = est.Label();
    if (!est.identifiable) {
      s->warnings.push_back(label +
                            " is not identifiable from these data in the band "
                            "(the information matrix is singular in its "
                            "direction): fix it, widen the band or add "
                            "excitation");
    }
    for (Eigen::Index b = a + 1; b < r.cols(); ++b) {
      if (std::abs(r(a, b)) > o.correlation_warning) {
        s->warnings.push_back(
            "|correlation(" + label + ", " +
            s->estimates[static_cast<size_t>(
                             s->free_indices[static_cast<size_t>(b)])]
                .Label() +
            ")| = " + FormatNumber("%.3f", std::abs(r(a, b))) + " > " +
            FormatNumber("%.2f", o.correlation_warning));
      }
    }
  }
}

// Free parameters not estimated by a frequency-domain method: fixed at their
// start values in the summary, with a warning.
void KeepAtStart(const ModelDefinition& def,
                 const std::vector<int>& free,
                 const std::vector<int>& positions,
                 const std::string& why,
                 FitSummary* s) {
  if (positions.empty()) return;
  for (int j : positions) {
    EstimatedParameter& e =
        s->estimates[static_cast<size_t>(free[static_cast<size_t>(j)])];
    e.free = false;
    e.standard_error = 0.0;
    e.corrected_standard_error = kNaN;
  }
  s->warnings.push_back(Names(def, free, positions) + " " + why +
                        ": not estimated in the frequency domain, kept at " +
                        (positions.size() > 1 ? "their" : "its") +
                        " start value" + (positions.size() > 1 ? "s" : ""));
}

// Zero-frequency parameters estimated from the w = 0 rows with the others at
// their estimates, appended to the covariance with their propagated
// (cross-)covariance, with a warning that says how they were estimated.
void EstimateAtZeroFrequency(const ModelDefinition& def,
                             const std::vector<int>& free,
                             const std::vector<int>& positions,
                             const Eigen::VectorXd& theta,
                             const Eigen::MatrixXd& covariance,
                             const Eigen::MatrixXd& cross,
                             FitSummary* s) {
  const Eigen::Index p = s->covariance.rows(), z = theta.size();
  Eigen::MatrixXd c(p + z, p + z);
  c.topLeftCorner(p, p) = s->covariance;
  c.bottomRightCorner(z, z) = covariance;
  c.bottomLeftCorner(z, p) = cross;
  c.topRightCorner(p, z) = cross.transpose();
  s->covariance = c;
  for (Eigen::Index q = 0; q < z; ++q) {
    const int i = free[static_cast<size_t>(positions[static_cast<size_t>(q)])];
    EstimatedParameter& e = s->estimates[static_cast<size_t>(i)];
    e.value = theta[q];
    e.standard_error = std::sqrt(covariance(q, q));
    e.corrected_standard_error = kNaN;
    s->free_indices.push_back(i);
  }
  s->log += Names(def, free, positions) +
            " act at zero frequency only (constant terms, whose transforms "
            "vanish at multiples of 1/T): estimated from the zero-frequency "
            "row of the transforms (each equation integrated over each "
            "maneuver) with the other parameters at their estimates, whose "
            "covariance is propagated into theirs\n";
}

FrequencyFitStart StartFrequencyFit(const Experiment& e,
                                    const ParameterSet& start,
                                    const FrequencyEstimatorOptions& options) {
  FrequencyFitStart s;
  s.started = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why))
    throw InputError(e.spec.path, 0, 0, "fit: " + why);
  FLIGHTID_CHECK(start.num_model() == e.model->num_parameters());
  s.values = start.ModelValues();
  s.free = FreeModelParameters(start, e.model->num_parameters());
  return s;
}

}  // namespace flightid::internal
