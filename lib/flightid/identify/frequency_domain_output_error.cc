// Frequency-domain output error (flightid/identify/frequency_estimators.h):
// the transfer functions of the model linearized at an operating point
// against the transformed outputs, R estimated per output (Klein & Morelli
// 2006, ch. 7; SIDPAC's fdoe).
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/frequency_estimators.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/frequency_core.h"
#include "flightid/identify/internal/frequency_fit_common.h"
#include "flightid/identify/parameter_layout.h"
#include "flightid/trim/operating_point.h"

namespace flightid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The operating point of output error's linearization: zero for an affine
// model; else the trim nearest the data's mean flight condition (states from
// their channels where mapped, else the segments' initial states).
OperatingPoint LinearizationPoint(const Experiment& e,
                                  const std::vector<double>& values,
                                  std::vector<std::string>* warnings) {
  const CompiledModel& model = *e.model;
  const int n = model.num_states(), m = model.num_inputs();
  if (model.is_affine()) return ZeroOperatingPoint(model);
  MeanFlightConditionSums sums(n, m);
  for (const Segment& s : e.segments) {
    for (Eigen::Index k = 0; k < s.samples(); ++k) {
      Eigen::VectorXd z(n + m);
      for (int i = 0; i < n; ++i) {
        const double v =
            s.measured_states.rows() > k ? s.measured_states(k, i) : kNaN;
        z[i] = std::isfinite(v) ? v : s.initial_state[i];
      }
      z.tail(m) = s.inputs.row(k).transpose();
      sums.Add(z);
    }
  }
  const MeanFlightCondition c = sums.Condition();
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
  const internal::FrequencyFitStart fit_start =
      internal::StartFrequencyFit(e, start, options);
  const int ny = static_cast<int>(e.fit_outputs.size());
  const int S = static_cast<int>(e.segments.size());
  const std::vector<double>& values = fit_start.values;
  const std::vector<int>& free = fit_start.free;
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states(), m = model.num_inputs();
  if (!options.output_error.estimate_noise &&
      options.output_error.noise_spectral_variance.size() != ny)
    throw InputError(e.spec.path, 0, 0,
                     "fit: noise: one variance per fitted output is needed");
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
    frequencies[static_cast<size_t>(g)] =
        internal::FrequenciesOf(e, seg, options);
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
    const double scale = internal::RowScale(seg), T = internal::Duration(seg);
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
    internal::EstimateAtZeroFrequency(def, free, u.zero_frequency, zero_theta,
                                      zero_covariance, cross, &s);
  } else {
    internal::KeepAtStart(def, free, u.zero_frequency, internal::kZeroFrequency,
                          &s);
  }
  internal::KeepAtStart(def, free, u.absent,
                        "enter neither A, B, C nor D of the linearized model",
                        &s);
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
      " frequencies (" + internal::BandText(options) + ") of " +
      std::to_string(S) + " maneuver(s), " + std::to_string(fit.relaxations) +
      " noise relaxations; R per " + "sample from the transforms: " + r +
      (fit.message.empty() ? "" : " (" + fit.message + ")");
  s.log += "frequency output error: " + std::to_string(k) +
           " model parameters and " + std::to_string(u.size - k) +
           " initial and final states of the maneuvers on " +
           std::to_string(rows) + " frequencies\n";
  if (!s.converged())
    s.warnings.push_back("the fit did not converge: " + s.message +
                         "; the values are the best so far");
  internal::WarnAboutEstimates(options, &s);
  s.wall_time_s = std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - fit_start.started)
                      .count();
  return s;
}

}  // namespace flightid
