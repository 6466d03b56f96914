#include "flightid/identify/frequency_estimators.h"

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/frequency_core.h"
#include "flightid/identify/internal/state_regressors.h"
#include "flightid/identify/parameter_layout.h"
#include "flightid/trim/operating_point.h"

namespace flightid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Complex = std::complex<double>;

double Duration(const Segment& s) {
  return static_cast<double>(s.samples() - 1) * s.dt;
}
// The row scale 1/sqrt(dt T): white noise of variance r per sample has
// E|X|^2 = dt^2 r (N - 3/2) ~ dt T r under the trapezoidal rule.
double RowScale(const Segment& s) {
  return 1.0 / std::sqrt(s.dt * Duration(s));
}

std::string Hz(double f) { return FormatNumber("%.4g", f); }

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

constexpr const char* kZeroFrequency =
    "act at zero frequency only (a constant term: its transform vanishes at "
    "multiples of 1/T)";

// The operating point of output error's linearization: zero for an affine
// model; else the trim nearest the data's mean flight condition (states from
// their channels where mapped, else the segments' initial states).
OperatingPoint LinearizationPoint(const Experiment& e,
                                  const std::vector<double>& values,
                                  std::vector<std::string>* warnings) {
  const CompiledModel& model = *e.model;
  const int n = model.num_states(), m = model.num_inputs();
  if (model.is_affine()) {
    OperatingPoint zero;
    zero.x.assign(static_cast<size_t>(n), 0.0);
    zero.u.assign(static_cast<size_t>(m), 0.0);
    zero.description = "zero (a linear model: the same everywhere)";
    return zero;
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n + m),
                  sum2 = Eigen::VectorXd::Zero(n + m);
  double count = 0;
  for (const Segment& s : e.segments) {
    for (Eigen::Index k = 0; k < s.samples(); ++k) {
      Eigen::VectorXd z(n + m);
      for (int i = 0; i < n; ++i) {
        const double v =
            s.measured_states.rows() > k ? s.measured_states(k, i) : kNaN;
        z[i] = std::isfinite(v) ? v : s.initial_state[i];
      }
      z.tail(m) = s.inputs.row(k).transpose();
      sum += z, sum2 += z.cwiseProduct(z), count += 1;
    }
  }
  const Eigen::VectorXd mean = sum / count;
  const Eigen::VectorXd deviation =
      (sum2 / count - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
  MeanFlightCondition c;
  c.state_mean.assign(mean.data(), mean.data() + n);
  c.state_deviation.assign(deviation.data(), deviation.data() + n);
  c.input_mean.assign(mean.data() + n, mean.data() + n + m);
  c.input_deviation.assign(deviation.data() + n, deviation.data() + n + m);
  try {
    return TrimNearMeanCondition(model, values, c);
  } catch (const NumericalError& error) {
    warnings->push_back(std::string("linearized at the data's mean flight "
                                    "condition, not at a trim: ") +
                        error.what());
    OperatingPoint point;
    point.x = c.state_mean;
    point.u = c.input_mean;
    point.description = "the data's mean flight condition";
    return point;
  }
}

}  // namespace

FrequencyEstimatorOptions FrequencyEstimatorOptions::From(const FitOptions& f,
                                                          const Experiment& e) {
  FrequencyEstimatorOptions o;
  o.min_frequency_hz = f.band_min_hz;
  o.max_frequency_hz = f.band_max_hz;
  o.spacing_hz = f.frequency_spacing_hz;
  o.output_error.solver.max_num_iterations = f.max_iterations;
  o.output_error.relaxation_tolerance = f.convergence;
  o.output_error.max_relaxations = 30;
  o.output_error.estimate_noise = f.estimate_noise;
  if (!f.estimate_noise) {
    o.output_error.noise_spectral_variance.resize(
        static_cast<Eigen::Index>(e.fit_outputs.size()));
    for (size_t j = 0; j < e.fit_outputs.size(); ++j) {
      const std::string& name =
          e.model->definition()
              .outputs[static_cast<size_t>(e.fit_outputs[j])]
              .name;
      const auto it = f.noise_variance.find(name);
      if (it == f.noise_variance.end()) {
        throw InputError(
            e.spec.path, f.source_line, 0,
            "fit: noise: gives no variance for output '" + name + "'");
      }
      o.output_error.noise_spectral_variance[static_cast<Eigen::Index>(j)] =
          it->second;
    }
  }
  return o;
}

bool FrequencyEstimatorOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!(min_frequency_hz >= 0) || !(max_frequency_hz > min_frequency_hz) ||
      !std::isfinite(max_frequency_hz))
    return fail("the band must be [f0, f1] Hz with 0 <= f0 < f1");
  if (!(spacing_hz >= 0) || !std::isfinite(spacing_hz))
    return fail("the frequency spacing must be >= 0 Hz");
  if (!(correlation_warning > 0 && correlation_warning <= 1))
    return fail("correlation_warning must be in (0, 1]");
  return output_error.IsValid(why);
}

Eigen::VectorXd AnalysisFrequencies(const Segment& s,
                                    const FrequencyEstimatorOptions& o) {
  const double nyquist = 0.5 / s.dt;
  if (!(o.max_frequency_hz < nyquist)) {
    throw InputError("fit: band: f1 = " + Hz(o.max_frequency_hz) +
                     " Hz is not below the Nyquist frequency " + Hz(nyquist) +
                     " Hz of segment " + s.name);
  }
  std::vector<double> f;
  if (o.spacing_hz > 0) {
    for (double x = o.min_frequency_hz; x <= o.max_frequency_hz * (1 + 1e-12);
         x += o.spacing_hz) {
      if (x > 0) f.push_back(x);
    }
  } else {
    const double df = 1.0 / Duration(s);
    const long first = std::max(
        1L, static_cast<long>(std::ceil(o.min_frequency_hz / df - 1e-9)));
    for (long k = first; k * df <= o.max_frequency_hz * (1 + 1e-12); ++k)
      f.push_back(static_cast<double>(k) * df);
  }
  if (f.empty()) {
    throw InputError("fit: band: no analysis frequency in " + BandText(o) +
                     " for segment " + s.name + " (" +
                     FormatNumber("%.4g", Duration(s)) +
                     " s long: resolution " + Hz(1.0 / Duration(s)) + " Hz)");
  }
  Eigen::VectorXd w(static_cast<Eigen::Index>(f.size()));
  for (size_t i = 0; i < f.size(); ++i)
    w[static_cast<Eigen::Index>(i)] = 2.0 * M_PI * f[i];
  return w;
}

FitSummary EstimateFrequencyDomainEquationError(
    const Experiment& e,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why))
    throw InputError(e.spec.path, 0, 0, "fit: " + why);
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states();
  FLIGHTID_CHECK(start.num_model() == model.num_parameters());
  const std::vector<double> values = start.ModelValues();
  const std::vector<int> free =
      FreeModelParameters(start, model.num_parameters());
  if (free.empty())
    throw InputError(e.spec.path, 0, 0,
                     "nothing to estimate: every parameter is fixed");
  FitSummary s;
  s.method = FitMethod::kFrequencyEquationError;
  const std::vector<Eigen::MatrixXd> states =
      internal::StatesForEquationError(e, values, free, &s.log);
  const internal::StateRegressors regressors(model, free, values);
  Eigen::VectorXd free_start(static_cast<Eigen::Index>(free.size()));
  for (size_t j = 0; j < free.size(); ++j)
    free_start[static_cast<Eigen::Index>(j)] =
        values[static_cast<size_t>(free[j])];
  const internal::RegressorLayout layout = internal::AnalyzeRegressors(
      regressors, states[0].row(0).transpose(),
      e.segments[0].inputs.row(0).transpose(), free_start);
  const int k = static_cast<int>(layout.estimated.size());
  if (k == 0)
    throw InputError(e.spec.path, 0, 0,
                     "frequency_equation_error: no free parameter enters the "
                     "state equations at nonzero frequency");
  FourierTransformOptions transform;
  transform.rule = options.rule;
  std::vector<internal::EquationRows> rows;
  internal::ZeroFrequencyRows zero_rows(layout);
  Eigen::MatrixXd phi;
  Eigen::VectorXd c;
  int frequencies = 0;
  for (size_t g = 0; g < e.segments.size(); ++g) {
    const Segment& seg = e.segments[g];
    const Eigen::VectorXd w = FrequenciesOf(e, seg, options);
    frequencies += static_cast<int>(w.size());
    const Eigen::MatrixXd& x = states[g];
    Eigen::MatrixXd channels(seg.samples(), layout.channels());
    Eigen::VectorXd row(layout.channels());
    for (Eigen::Index t = 0; t < seg.samples(); ++t) {
      const Eigen::VectorXd xt = x.row(t).transpose();
      const Eigen::VectorXd ut = seg.inputs.row(t).transpose();
      regressors.Evaluate(xt.data(), ut.data(), &phi, &c);
      if (!regressors.IsLinearAt(xt.data(), ut.data(), phi, c)) {
        throw InputError(def.file, 0, 0,
                         "frequency_equation_error needs state equations "
                         "linear in the free parameters; " +
                             def.name + " is not (use method: output_error)");
      }
      if (!layout.Fill(xt.data(), phi, c, row.data())) {
        throw InputError(
            def.file, 0, 0,
            "frequency_equation_error: a regressor of " + def.name +
                " that is zero at the first sample " + "is not zero at t = " +
                FormatNumber("%.4g", seg.time[static_cast<size_t>(t)]) +
                " s of segment " + seg.name);
      }
      channels.row(t) = row.transpose();
    }
    const Eigen::MatrixXcd T =
        FiniteFourierTransform(channels, seg.dt, w, transform);
    std::vector<internal::EquationRows> r = internal::TransformedEquations(
        layout, T, w, x.row(0).transpose(),
        x.row(seg.samples() - 1).transpose(), Duration(seg), RowScale(seg));
    for (auto& item : r) rows.push_back(std::move(item));
    zero_rows.Add(FiniteFourierTransform(channels, seg.dt,
                                         Eigen::VectorXd::Zero(1), transform),
                  x.row(0).transpose(), x.row(seg.samples() - 1).transpose(),
                  Duration(seg), RowScale(seg));
  }
  const internal::FrequencyEquationSolution solution =
      internal::SolveFrequencyEquations(rows, n, k);
  s.termination = FitTermination::kConverged;
  for (int i = 0; i < model.num_parameters(); ++i) {
    EstimatedParameter est = EstimatedParameter::Declared(start[i]);
    est.standard_error = 0.0;
    est.corrected_standard_error = kNaN;
    s.estimates.push_back(est);
  }
  for (int a = 0; a < k; ++a) {
    const int i =
        free[static_cast<size_t>(layout.estimated[static_cast<size_t>(a)])];
    EstimatedParameter& est = s.estimates[static_cast<size_t>(i)];
    est.value = solution.theta[a];
    est.identifiable = !solution.unidentifiable[static_cast<size_t>(a)];
    est.standard_error =
        est.identifiable ? std::sqrt(solution.covariance(a, a)) : kNaN;
    s.free_indices.push_back(i);
  }
  s.covariance = solution.covariance;
  Eigen::VectorXd zero_theta;
  Eigen::MatrixXd zero_covariance, zero_cross;
  if (zero_rows.Solve(solution, &zero_theta, &zero_covariance, &zero_cross)) {
    EstimateAtZeroFrequency(def, free, layout.zero_frequency, zero_theta,
                            zero_covariance, zero_cross, &s);
  } else {
    KeepAtStart(def, free, layout.zero_frequency, kZeroFrequency, &s);
  }
  KeepAtStart(def, free, layout.absent, "enter no state equation", &s);
  for (const auto& st : def.states) {
    s.output_names.push_back(st.name + "_dot");
    s.output_units.push_back(
        st.unit.dimension.SiUnit() == "-" ? "1/s" : st.DisplayUnit() + "/s");
  }
  s.noise_variance = solution.equation_variance;
  std::string r2;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(solution.equation_r_squared[i])) continue;
    r2 += (r2.empty() ? "" : ", ") + def.states[static_cast<size_t>(i)].name +
          "_dot " + FormatNumber("%.4f", solution.equation_r_squared[i]);
  }
  s.message = "complex least squares on " + std::to_string(frequencies) +
              " frequencies (" + BandText(options) + ") of " +
              std::to_string(e.segments.size()) +
              " maneuver(s), each state equation weighted by its residual "
              "variance; R^2 " +
              r2;
  if (!solution.usable) s.warnings.push_back(solution.message);
  WarnAboutEstimates(options, &s);
  s.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return s;
}

namespace {

// The unknowns of frequency output error: theta = [estimated model
// parameters | per segment: its free initial states, then x(T)].
struct OutputErrorUnknowns {
  std::vector<int> estimated;  // positions in the free list
  std::vector<int> zero_frequency, absent;
  std::vector<int> segment_begin;  // first index of each segment's block
  int size = 0;
};

// clang-format off
// Output error's zero-frequency parameters theta_z from the w = 0 row of every
// output and maneuver (frequency_estimators.h),
//   Y(0) = C (-A)^-1 [B U(0) + c T + x(0) - x(T)] + D U(0) + e T,
// which is linear in theta_z through c and e: with the weighted residuals
// v(theta_z) = v0 + J_z (theta_z - start) (weights 1/sqrt(R_i): at w = 0 the
// noise is all in the real part), theta_z = start - G v0, G = (J_z^T J_z)^-1
// J_z^T, and the covariance of the other unknowns theta_a propagated:
//   Cov_zz = G G^T + G J_a Cov_a J_a^T G^T,   Cov_za = -G J_a Cov_a.
// False when A is singular at w = 0 or the rows do not determine theta_z.
// clang-format on
bool OutputErrorAtZeroFrequency(const ParameterizedStateSpace& pss,
                                const internal::AffineInParameters& affine,
                                const std::vector<int>& positions,
                                const Eigen::VectorXd& theta,
                                const Eigen::MatrixXd& covariance,
                                const std::vector<Eigen::VectorXcd>& inputs,
                                const std::vector<Eigen::VectorXcd>& outputs,
                                const Eigen::VectorXd& R,
                                Eigen::VectorXd* theta_z,
                                Eigen::MatrixXd* covariance_z,
                                Eigen::MatrixXd* cross) {
  const int p = pss.num_parameters(), z = static_cast<int>(positions.size());
  const int n = pss.nominal.num_states(), ny = pss.nominal.num_outputs();
  const int m = pss.nominal.num_inputs() - 1 -
                2 * static_cast<int>(inputs.size());  // the model's inputs
  ParameterizedStateSpace with_z = pss;
  Eigen::VectorXd start(z);
  for (int q = 0; q < z; ++q) {
    const int j = positions[static_cast<size_t>(q)];
    const double v =
        affine.values[static_cast<size_t>(affine.free[static_cast<size_t>(j)])];
    start[q] = v;
    with_z.parameter_names.push_back("zero frequency " + std::to_string(q));
    const Eigen::MatrixXd& slope = affine.slopes[static_cast<size_t>(j)];
    for (int r = 0; r < n + ny; ++r) {
      if (slope(r, 0) == 0.0) continue;
      const bool state = r < n;
      (state ? with_z.nominal.B(r, m) : with_z.nominal.D(r - n, m)) -=
          slope(r, 0) * v;
      with_z.entries.push_back(
          {state ? StateSpaceMatrix::kB : StateSpaceMatrix::kD,
           state ? r : r - n, m, p + q, slope(r, 0)});
    }
  }
  auto shared = std::make_shared<const ParameterizedStateSpace>(with_z);
  Eigen::VectorXd all(p + z);
  all << theta, start;
  const Eigen::Index rows = static_cast<Eigen::Index>(ny * inputs.size());
  Eigen::VectorXd v0(rows);
  Eigen::MatrixXd Ja(rows, p), Jz(rows, z);
  std::vector<double> residual(static_cast<size_t>(2 * ny)),
      jacobian(static_cast<size_t>(2 * ny * (p + z)));
  const double* parameters[] = {all.data()};
  double* jacobians[] = {jacobian.data()};
  for (size_t g = 0; g < inputs.size(); ++g) {
    std::unique_ptr<ceres::CostFunction> cost(
        FrequencyResponseResidual::Create(shared, 0.0, inputs[g], outputs[g]));
    if (!cost->Evaluate(parameters, residual.data(), jacobians)) return false;
    const Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>> J(
        jacobian.data(), 2 * ny, p + z);
    for (int i = 0; i < ny; ++i) {
      const Eigen::Index r = static_cast<Eigen::Index>(g) * ny + i;
      const double w = 1.0 / std::sqrt(R[i]);
      v0[r] = w * residual[static_cast<size_t>(2 * i)];
      Ja.row(r) = w * J.row(2 * i).head(p);
      Jz.row(r) = w * J.row(2 * i).tail(z);
    }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jz);
  if (rows < z || qr.rank() < z) return false;
  const Eigen::MatrixXd G = (Jz.transpose() * Jz).inverse() * Jz.transpose();
  *theta_z = start - G * v0;
  const Eigen::MatrixXd GJ = G * Ja;
  *covariance_z = G * G.transpose() + GJ * covariance * GJ.transpose();
  *cross = -GJ * covariance;
  return theta_z->allFinite() && covariance_z->allFinite();
}

}  // namespace

FitSummary EstimateFrequencyDomainOutputError(
    const Experiment& e,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why))
    throw InputError(e.spec.path, 0, 0, "fit: " + why);
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states(), m = model.num_inputs();
  const int ny = static_cast<int>(e.fit_outputs.size());
  const int S = static_cast<int>(e.segments.size());
  FLIGHTID_CHECK(start.num_model() == model.num_parameters());
  if (!options.output_error.estimate_noise &&
      options.output_error.noise_spectral_variance.size() != ny)
    throw InputError(e.spec.path, 0, 0,
                     "fit: noise: one variance per fitted output is needed");
  const std::vector<double> values = start.ModelValues();
  const std::vector<int> free =
      FreeModelParameters(start, model.num_parameters());
  const ParameterLayout layout(e, start);
  FitSummary s;
  s.method = FitMethod::kFrequencyOutputError;
  const OperatingPoint point = LinearizationPoint(e, values, &s.warnings);
  if (!model.is_affine()) s.log += "linearized at " + point.description + "\n";
  const internal::AffineInParameters affine = internal::AffineBlockInParameters(
      model, values, free, point.x, point.u, e.fit_outputs,
      "frequency_output_error");
  // Which free parameters the transfer functions see.
  OutputErrorUnknowns u;
  for (size_t j = 0; j < free.size(); ++j) {
    const Eigen::MatrixXd& slope = affine.slopes[j];
    const double scale = 1e-13 * (1.0 + affine.base.cwiseAbs().maxCoeff());
    const bool dynamic = slope.rightCols(n + m).cwiseAbs().maxCoeff() > 0.0;
    const bool constant = slope.col(0).cwiseAbs().maxCoeff() > scale;
    const int position = static_cast<int>(j);
    if (dynamic) {
      u.estimated.push_back(position);
    } else if (constant) {
      u.zero_frequency.push_back(position);
    } else {
      u.absent.push_back(position);
    }
  }
  const int k = static_cast<int>(u.estimated.size());
  u.size = k;
  for (int g = 0; g < S; ++g) {
    u.segment_begin.push_back(u.size);
    u.size += layout.segment(g).size() -
              static_cast<int>(layout.segment(g).bias_outputs.size()) + n;
  }
  // The transfer-function model with inputs [u | C1 | x0 of each segment |
  // e^{-jwT} of each segment].
  const int inputs = m + 1 + 2 * S;
  ParameterizedStateSpace pss;
  StateSpaceModel& nominal = pss.nominal;
  // The blocks at theta = 0 for the estimated parameters, the others at their
  // start values: base - sum_j slope_j v_j over the estimated ones.
  Eigen::MatrixXd K0 = affine.base;
  for (int a = 0; a < k; ++a) {
    const int j = u.estimated[static_cast<size_t>(a)];
    K0 -= affine.slopes[static_cast<size_t>(j)] *
          values[static_cast<size_t>(free[static_cast<size_t>(j)])];
  }
  nominal.A = K0.block(0, 1, n, n);
  nominal.B = Eigen::MatrixXd::Zero(n, inputs);
  nominal.B.leftCols(m) = K0.block(0, 1 + n, n, m);
  nominal.B.col(m) = K0.block(0, 0, n, 1);
  nominal.C = K0.block(n, 1, ny, n);
  nominal.D = Eigen::MatrixXd::Zero(ny, inputs);
  nominal.D.leftCols(m) = K0.block(n, 1 + n, ny, m);
  nominal.D.col(m) = K0.block(n, 0, ny, 1);
  for (const auto& st : def.states)
    nominal.states.push_back({st.name, st.DisplayUnit()});
  for (const auto& in : def.inputs)
    nominal.inputs.push_back({in.name, in.DisplayUnit()});
  nominal.inputs.push_back({"1", "-"});
  for (int g = 0; g < S; ++g) {
    nominal.inputs.push_back(
        {"x(0)@" + e.segments[static_cast<size_t>(g)].name, "-"});
    nominal.inputs.push_back(
        {"x(T)@" + e.segments[static_cast<size_t>(g)].name, "-"});
  }
  for (int o : e.fit_outputs) {
    const auto& out = def.outputs[static_cast<size_t>(o)];
    nominal.outputs.push_back({out.name, out.DisplayUnit()});
  }
  Eigen::VectorXd theta0(u.size);
  for (int a = 0; a < k; ++a) {
    const int j = u.estimated[static_cast<size_t>(a)];
    pss.parameter_names.push_back(
        def.parameters[static_cast<size_t>(free[static_cast<size_t>(j)])].name);
    theta0[a] = values[static_cast<size_t>(free[static_cast<size_t>(j)])];
    const Eigen::MatrixXd& slope = affine.slopes[static_cast<size_t>(j)];
    for (Eigen::Index r = 0; r < slope.rows(); ++r) {
      for (Eigen::Index c = 0; c < slope.cols(); ++c) {
        if (slope(r, c) == 0.0) continue;
        ParameterEntry entry;
        entry.parameter = a;
        entry.scale = slope(r, c);
        const bool state_row = r < n;
        entry.row = static_cast<int>(state_row ? r : r - n);
        if (c == 0) {
          entry.matrix =
              state_row ? StateSpaceMatrix::kB : StateSpaceMatrix::kD;
          entry.column = m;
        } else if (c <= n) {
          entry.matrix =
              state_row ? StateSpaceMatrix::kA : StateSpaceMatrix::kC;
          entry.column = static_cast<int>(c - 1);
        } else {
          entry.matrix =
              state_row ? StateSpaceMatrix::kB : StateSpaceMatrix::kD;
          entry.column = static_cast<int>(c - 1 - n);
        }
        pss.entries.push_back(entry);
      }
    }
  }
  // Per segment: x(0) (given, or estimated) and x(T) (estimated).
  std::vector<Eigen::VectorXd> frequencies(static_cast<size_t>(S));
  Eigen::Index rows = 0;
  for (int g = 0; g < S; ++g) {
    const Segment& seg = e.segments[static_cast<size_t>(g)];
    const SegmentLayout& local = layout.segment(g);
    int p = u.segment_begin[static_cast<size_t>(g)];
    const int x0_column = m + 1 + 2 * g, xT_column = x0_column + 1;
    nominal.B.col(x0_column) = seg.initial_state;
    for (int i : local.free_states) {
      nominal.B(i, x0_column) = 0.0;
      pss.parameter_names.push_back(def.states[static_cast<size_t>(i)].name +
                                    "0@" + seg.name);
      theta0[p] = seg.initial_state[i];
      pss.entries.push_back({StateSpaceMatrix::kB, i, x0_column, p, 1.0});
      ++p;
    }
    for (int i = 0; i < n; ++i) {
      pss.parameter_names.push_back(def.states[static_cast<size_t>(i)].name +
                                    "(T)@" + seg.name);
      const double last = seg.measured_states.rows() > 0
                              ? seg.measured_states(seg.samples() - 1, i)
                              : kNaN;
      theta0[p] = std::isfinite(last) ? last : point.x[static_cast<size_t>(i)];
      pss.entries.push_back({StateSpaceMatrix::kB, i, xT_column, p, -1.0});
      ++p;
    }
    frequencies[static_cast<size_t>(g)] = FrequenciesOf(e, seg, options);
    rows += frequencies[static_cast<size_t>(g)].size();
  }
  // The transforms, every segment's rows scaled by 1/sqrt(dt T).
  FourierTransformOptions transform;
  transform.rule = options.rule;
  Eigen::VectorXd w(rows);
  Eigen::MatrixXcd U = Eigen::MatrixXcd::Zero(rows, inputs), Z(rows, ny);
  Eigen::Index at = 0;
  std::vector<Eigen::VectorXcd> zero_inputs, zero_outputs;  // at w = 0
  for (int g = 0; g < S; ++g) {
    const Segment& seg = e.segments[static_cast<size_t>(g)];
    const Eigen::VectorXd& wg = frequencies[static_cast<size_t>(g)];
    const Eigen::Index M = wg.size();
    Eigen::MatrixXd signals(seg.samples(), m + 1);
    signals << seg.inputs, Eigen::VectorXd::Ones(seg.samples());
    const double scale = RowScale(seg), T = Duration(seg);
    const Eigen::MatrixXcd Ug =
        FiniteFourierTransform(signals, seg.dt, wg, transform);
    const Eigen::MatrixXcd Zg =
        FiniteFourierTransform(seg.measured, seg.dt, wg, transform);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
    Eigen::VectorXcd U0 = Eigen::VectorXcd::Zero(inputs);
    U0.head(m + 1) =
        scale * FiniteFourierTransform(signals, seg.dt, zero, transform)
                    .row(0)
                    .transpose();
    U0[m + 1 + 2 * g] = U0[m + 2 + 2 * g] = scale;
    zero_inputs.push_back(U0);
    zero_outputs.push_back(
        scale * FiniteFourierTransform(seg.measured, seg.dt, zero, transform)
                    .row(0)
                    .transpose());
    w.segment(at, M) = wg;
    U.block(at, 0, M, m + 1) = scale * Ug;
    Z.middleRows(at, M) = scale * Zg;
    for (Eigen::Index r = 0; r < M; ++r) {
      U(at + r, m + 1 + 2 * g) = scale;
      U(at + r, m + 2 + 2 * g) = scale * std::polar(1.0, -wg[r] * T);
    }
    at += M;
  }
  if (k == 0)
    throw InputError(e.spec.path, 0, 0,
                     "frequency_output_error: no free parameter enters the "
                     "linearized model's A, B, C or D");
  const FrequencyOutputErrorSummary fit =
      EstimateFrequencyOutputError(pss, theta0, w, U, Z, options.output_error);
  // The Fisher information at the estimates, with the final R.
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(u.size, u.size);
  {
    auto shared = std::make_shared<const ParameterizedStateSpace>(pss);
    std::vector<double> residual(static_cast<size_t>(2 * ny)),
        jacobian(static_cast<size_t>(2 * ny * u.size));
    const double* parameters[] = {fit.estimates.data()};
    double* jacobians[] = {jacobian.data()};
    for (Eigen::Index r = 0; r < rows; ++r) {
      std::unique_ptr<ceres::CostFunction> cost(
          FrequencyResponseResidual::Create(shared, w[r], U.row(r).transpose(),
                                            Z.row(r).transpose()));
      if (!cost->Evaluate(parameters, residual.data(), jacobians)) continue;
      const Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>> J(
          jacobian.data(), 2 * ny, u.size);
      for (int i = 0; i < ny; ++i) {
        const double weight = 2.0 / fit.noise_spectral_variance[i];
        F += weight * (J.row(2 * i).transpose() * J.row(2 * i) +
                       J.row(2 * i + 1).transpose() * J.row(2 * i + 1));
      }
    }
  }
  const InformationAnalysis information = AnalyzeInformation(F);
  // The summary: the model parameters and the free initial states (x(T) are
  // nuisance parameters: their block is dropped from the covariance).
  std::vector<double> shared;
  for (size_t j = 0; j < free.size(); ++j)
    shared.push_back(values[static_cast<size_t>(free[j])]);
  for (int a = 0; a < k; ++a)
    shared[static_cast<size_t>(u.estimated[static_cast<size_t>(a)])] =
        fit.estimates[a];
  std::vector<std::vector<double>> local = layout.LocalStart();
  std::vector<int> theta_index(free.size(), -1);
  for (int a = 0; a < k; ++a)
    theta_index[static_cast<size_t>(u.estimated[static_cast<size_t>(a)])] = a;
  std::vector<std::vector<int>> local_index(static_cast<size_t>(S));
  for (int g = 0; g < S; ++g) {
    const SegmentLayout& sl = layout.segment(g);
    int p = u.segment_begin[static_cast<size_t>(g)];
    for (size_t c = 0; c < sl.free_states.size(); ++c, ++p) {
      local[static_cast<size_t>(g)][c] = fit.estimates[p];
      local_index[static_cast<size_t>(g)].push_back(p);
    }
    for (size_t c = 0; c < sl.bias_outputs.size(); ++c)
      local_index[static_cast<size_t>(g)].push_back(-1);
  }
  std::vector<int> layout_free;
  s.estimates = layout.Estimates(shared.data(), local, &layout_free);
  // Map each layout unknown to theta (-1: not estimated here).
  std::vector<int> to_theta = theta_index;
  for (int g = 0; g < S; ++g)
    for (int p : local_index[static_cast<size_t>(g)]) to_theta.push_back(p);
  std::vector<int> kept;
  for (size_t a = 0; a < layout_free.size(); ++a) {
    EstimatedParameter& est = s.estimates[static_cast<size_t>(layout_free[a])];
    if (to_theta[a] < 0) continue;
    kept.push_back(to_theta[a]);
    s.free_indices.push_back(layout_free[a]);
    est.identifiable =
        !information.unidentifiable[static_cast<size_t>(to_theta[a])];
  }
  s.covariance.resize(static_cast<Eigen::Index>(kept.size()),
                      static_cast<Eigen::Index>(kept.size()));
  for (size_t a = 0; a < kept.size(); ++a)
    for (size_t b = 0; b < kept.size(); ++b)
      s.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
          information.covariance(kept[a], kept[b]);
  for (size_t a = 0; a < s.free_indices.size(); ++a) {
    EstimatedParameter& est =
        s.estimates[static_cast<size_t>(s.free_indices[a])];
    est.standard_error =
        est.identifiable ? std::sqrt(s.covariance(static_cast<Eigen::Index>(a),
                                                  static_cast<Eigen::Index>(a)))
                         : kNaN;
    est.corrected_standard_error = kNaN;
  }
  Eigen::VectorXd zero_theta;
  Eigen::MatrixXd zero_covariance, zero_cross;
  if (!u.zero_frequency.empty() &&
      OutputErrorAtZeroFrequency(pss, affine, u.zero_frequency, fit.estimates,
                                 information.covariance, zero_inputs,
                                 zero_outputs, fit.noise_spectral_variance,
                                 &zero_theta, &zero_covariance, &zero_cross)) {
    Eigen::MatrixXd cross(zero_theta.size(),
                          static_cast<Eigen::Index>(kept.size()));
    for (size_t a = 0; a < kept.size(); ++a)
      cross.col(static_cast<Eigen::Index>(a)) = zero_cross.col(kept[a]);
    EstimateAtZeroFrequency(def, free, u.zero_frequency, zero_theta,
                            zero_covariance, cross, &s);
  } else {
    KeepAtStart(def, free, u.zero_frequency, kZeroFrequency, &s);
  }
  KeepAtStart(def, free, u.absent,
              "enter neither A, B, C nor D of the linearized model", &s);
  bool any_bias = false;
  for (auto& est : s.estimates) {
    if (est.kind != ParameterKind::kBias) continue;
    est.free = false;
    est.standard_error = 0.0;
    any_bias = true;
  }
  if (any_bias)
    s.warnings.push_back(
        "the output biases (fit: biases) act at zero frequency only: not "
        "estimated in the frequency domain, kept at 0");
  for (int j : free) {
    const Parameter& p = start[j];
    if (p.lower || p.upper || p.prior_mean)
      s.warnings.push_back(p.name +
                           ": bounds and priors are not applied by "
                           "frequency_output_error");
  }
  switch (fit.termination) {
    case FrequencyOutputErrorTermination::kConverged:
      s.termination = FitTermination::kConverged;
      break;
    case FrequencyOutputErrorTermination::kMaxRelaxations:
      s.termination = FitTermination::kNoConvergence;
      break;
    case FrequencyOutputErrorTermination::kSolverFailure:
      s.termination = FitTermination::kFailure;
      break;
  }
  s.relaxations = fit.relaxations;
  s.solver_iterations = fit.solver_iterations;
  for (int o : e.fit_outputs) {
    s.output_names.push_back(def.outputs[static_cast<size_t>(o)].name);
    s.output_units.push_back(def.outputs[static_cast<size_t>(o)].DisplayUnit());
  }
  s.noise_variance = fit.noise_spectral_variance;
  std::string r;
  for (int i = 0; i < ny; ++i)
    r += (i ? ", " : "") + s.output_names[static_cast<size_t>(i)] + " " +
         FormatNumber("%.4g", fit.noise_spectral_variance[i]);
  s.message =
      std::string(s.converged() ? "" : ToString(fit.termination) + ": ") +
      "transfer functions of the linearized model on " + std::to_string(rows) +
      " frequencies (" + BandText(options) + ") of " + std::to_string(S) +
      " maneuver(s), " + std::to_string(fit.relaxations) +
      " noise relaxations; R per " + "sample from the transforms: " + r +
      (fit.message.empty() ? "" : " (" + fit.message + ")");
  s.log += "frequency output error: " + std::to_string(k) +
           " model parameters and " + std::to_string(u.size - k) +
           " initial and final states of the maneuvers on " +
           std::to_string(rows) + " frequencies\n";
  if (!s.converged())
    s.warnings.push_back("the fit did not converge: " + s.message +
                         "; the values are the best so far");
  WarnAboutEstimates(options, &s);
  s.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return s;
}

}  // namespace flightid
