#include "flightid/identify/internal/frequency_core.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <complex>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/frequency/frequency_regression.h"
#include "flightid/identify/information.h"
#include "flightid/models/linearize.h"

namespace flightid::internal {

Eigen::MatrixXd AffineBlock(const CompiledModel& model,
                            const std::vector<double>& values,
                            const std::vector<double>& x0,
                            const std::vector<double>& u0,
                            const std::vector<int>& outputs) {
  const int n = model.num_states(), m = model.num_inputs();
  const int ny = static_cast<int>(outputs.size());
  const StateSpaceModel lin = LinearizeModel(model, values, x0, u0);
  std::vector<double> w(static_cast<size_t>(model.workspace_size())),
      y(static_cast<size_t>(model.num_outputs())), xdot(static_cast<size_t>(n));
  model.InitializeWorkspace(w.data());
  model.Outputs(x0.data(), u0.data(), values.data(), w.data(), y.data());
  model.ReadDerivatives(w.data(), xdot.data());
  const Eigen::Map<const Eigen::VectorXd> x(x0.data(), n), u(u0.data(), m);
  Eigen::MatrixXd K(n + ny, 1 + n + m);
  for (int r = 0; r < n; ++r) {
    K(r, 0) = xdot[static_cast<size_t>(r)] - lin.A.row(r).dot(x) -
              lin.B.row(r).dot(u);
    K.row(r).segment(1, n) = lin.A.row(r);
    K.row(r).tail(m) = lin.B.row(r);
  }
  for (int o = 0; o < ny; ++o) {
    const int j = outputs[static_cast<size_t>(o)];
    K(n + o, 0) =
        y[static_cast<size_t>(j)] - lin.C.row(j).dot(x) - lin.D.row(j).dot(u);
    K.row(n + o).segment(1, n) = lin.C.row(j);
    K.row(n + o).tail(m) = lin.D.row(j);
  }
  if (!K.allFinite()) {
    throw NumericalError("the linearization of " + model.definition().name +
                         " is not finite at the operating point");
  }
  return K;
}

AffineInParameters AffineBlockInParameters(const CompiledModel& model,
                                           const std::vector<double>& values,
                                           const std::vector<int>& free,
                                           const std::vector<double>& x0,
                                           const std::vector<double>& u0,
                                           const std::vector<int>& outputs,
                                           const std::string& method) {
  AffineInParameters a;
  a.free = free;
  a.values = values;
  a.base = AffineBlock(model, values, x0, u0, outputs);
  std::vector<double> moved = values, probe = values;
  Eigen::MatrixXd predicted = a.base;
  for (size_t j = 0; j < free.size(); ++j) {
    const size_t i = static_cast<size_t>(free[j]);
    const double h = std::max(std::abs(values[i]), 1e-3);
    moved[i] = values[i] + h;
    a.slopes.push_back((AffineBlock(model, moved, x0, u0, outputs) - a.base) /
                       h);
    moved[i] = values[i];
    const double d = (0.37 + 0.1 * static_cast<double>(j)) * h;
    probe[i] = values[i] + d;
    predicted += a.slopes.back() * d;
  }
  const Eigen::MatrixXd actual = AffineBlock(model, probe, x0, u0, outputs);
  if ((actual - predicted).norm() > 1e-8 * (1.0 + actual.norm())) {
    throw InputError(model.definition().file, 0, 0,
                     method +
                         " needs a linearized model (A, B, C, D and the "
                         "constant terms) affine in the free parameters; " +
                         model.definition().name +
                         " is not (use method: output_error)");
  }
  return a;
}

bool RegressorLayout::Fill(const double* x,
                           const Eigen::MatrixXd& phi,
                           const Eigen::VectorXd& constant,
                           double* channels) const {
  const int n = num_states;
  for (int i = 0; i < n; ++i) {
    channels[i] = x[i];
    double c = constant[i];
    for (int j : zero_frequency) c += phi(i, j) * free_start[j];
    for (int j : absent) c += phi(i, j) * free_start[j];
    channels[n + i] = c;
  }
  for (size_t e = 0; e < entries.size(); ++e)
    channels[2 * n + static_cast<int>(e)] =
        phi(entries[e].first, entry_free[e]);
  // Off the structure: the structural zeros must stay zero.
  for (int j : estimated) {
    for (int i = 0; i < n; ++i) {
      if (phi(i, j) == 0.0) continue;
      bool listed = false;
      for (size_t e = 0; e < entries.size() && !listed; ++e)
        listed = entries[e].first == i && entry_free[e] == j;
      if (!listed) return false;
    }
  }
  return true;
}

RegressorLayout AnalyzeRegressors(const StateRegressors& regressors,
                                  const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& u,
                                  const Eigen::VectorXd& free_start) {
  RegressorLayout layout;
  const int n = regressors.num_states(), k = regressors.num_free();
  layout.num_states = n;
  layout.num_free = k;
  layout.free_start = free_start;
  // The sample and two points moved from it by (0.37 + 0.11 i)(1 + |x_i|) in
  // opposite directions (scaled to each signal's size, as deterministic as
  // the test of linearity).
  std::vector<Eigen::MatrixXd> phis(3);
  for (int p = 0; p < 3; ++p) {
    Eigen::VectorXd xp = x, up = u;
    const double sign = p == 0 ? 0.0 : (p == 1 ? 1.0 : -0.6);
    for (Eigen::Index i = 0; i < xp.size(); ++i)
      xp[i] += sign * (0.37 + 0.11 * static_cast<double>(i)) *
               (1.0 + std::abs(x[i]));
    for (Eigen::Index i = 0; i < up.size(); ++i)
      up[i] += sign * (0.29 + 0.13 * static_cast<double>(i)) *
               (1.0 + std::abs(u[i]));
    Eigen::VectorXd c;
    regressors.Evaluate(xp.data(), up.data(), &phis[static_cast<size_t>(p)],
                        &c);
  }
  layout.zero_frequency_regressors.resize(n, 0);
  for (int j = 0; j < k; ++j) {
    bool nonzero = false, constant = true;
    for (int i = 0; i < n; ++i) {
      const double a = phis[0](i, j);
      for (const auto& phi : phis) {
        nonzero = nonzero || phi(i, j) != 0.0;
        constant = constant &&
                   std::abs(phi(i, j) - a) <= 1e-12 * (std::abs(a) + 1e-300);
      }
    }
    if (!nonzero) {
      layout.absent.push_back(j);
    } else if (constant) {
      layout.zero_frequency.push_back(j);
      Eigen::MatrixXd& z = layout.zero_frequency_regressors;
      z.conservativeResize(n, z.cols() + 1);
      z.col(z.cols() - 1) = phis[0].col(j);
    } else {
      const int column = static_cast<int>(layout.estimated.size());
      layout.estimated.push_back(j);
      for (int i = 0; i < n; ++i) {
        bool entry = false;
        for (const auto& phi : phis) entry = entry || phi(i, j) != 0.0;
        if (entry) {
          layout.entries.push_back({i, column});
          layout.entry_free.push_back(j);
        }
      }
    }
  }
  return layout;
}

std::vector<EquationRows> TransformedEquations(const RegressorLayout& layout,
                                               const Eigen::MatrixXcd& T,
                                               const Eigen::VectorXd& w,
                                               const Eigen::VectorXd& x_first,
                                               const Eigen::VectorXd& x_last,
                                               double duration_s,
                                               double scale) {
  const int n = layout.num_states;
  const int k = static_cast<int>(layout.estimated.size());
  const Eigen::Index M = w.size();
  const std::complex<double> j(0.0, 1.0);
  std::vector<EquationRows> out;
  for (int i = 0; i < n; ++i) {
    EquationRows rows;
    rows.equation = i;
    rows.X = Eigen::MatrixXcd::Zero(M, k);
    bool any = false;
    for (size_t e = 0; e < layout.entries.size(); ++e) {
      if (layout.entries[e].first != i) continue;
      rows.X.col(layout.entries[e].second) +=
          scale * T.col(2 * n + static_cast<Eigen::Index>(e));
      any = true;
    }
    if (!any) continue;
    rows.Z.resize(M);
    for (Eigen::Index m = 0; m < M; ++m) {
      const std::complex<double> end = std::polar(1.0, -w[m] * duration_s);
      rows.Z[m] = scale * (j * w[m] * T(m, i) + x_last[i] * end - x_first[i] -
                           T(m, n + i));
    }
    out.push_back(std::move(rows));
  }
  return out;
}

namespace {

// The rows stacked with one weight per state equation.
void Stack(const std::vector<EquationRows>& rows,
           const Eigen::VectorXd& weight,
           int k,
           Eigen::MatrixXcd* X,
           Eigen::VectorXcd* Z) {
  Eigen::Index total = 0;
  for (const auto& r : rows) total += r.Z.size();
  X->resize(total, k);
  Z->resize(total);
  Eigen::Index at = 0;
  for (const auto& r : rows) {
    const Eigen::Index M = r.Z.size();
    X->middleRows(at, M) = weight[r.equation] * r.X;
    Z->segment(at, M) = weight[r.equation] * r.Z;
    at += M;
  }
}

}  // namespace

FrequencyEquationSolution SolveFrequencyEquations(
    const std::vector<EquationRows>& rows, int num_states, int k) {
  FrequencyEquationSolution out;
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(num_states);
  Eigen::MatrixXcd X;
  Eigen::VectorXcd Z;
  FrequencyRegressionSummary regression;
  Eigen::VectorXd theta;
  out.equation_variance = Eigen::VectorXd::Constant(num_states, std::nan(""));
  out.equation_r_squared = out.equation_variance;
  for (int pass = 0; pass < 2; ++pass) {
    Stack(rows, weight, k, &X, &Z);
    regression = SolveFrequencyRegression(X, Z);
    if (regression.usable) {
      theta = regression.estimates;
    } else {
      // Collinear regressors: the minimum-norm least-squares solution of the
      // real-stacked problem; AnalyzeInformation names the parameters below.
      Eigen::MatrixXd A(2 * X.rows(), k);
      Eigen::VectorXd b(2 * X.rows());
      A << X.real(), X.imag();
      b << Z.real(), Z.imag();
      theta = A.completeOrthogonalDecomposition().solve(b);
    }
    // Each equation's residual variance per real component.
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(num_states),
                    count = Eigen::VectorXd::Zero(num_states),
                    total = Eigen::VectorXd::Zero(num_states);
    for (const auto& r : rows) {
      sum[r.equation] += (r.Z - r.X * theta).squaredNorm();
      total[r.equation] += r.Z.squaredNorm();
      count[r.equation] += 2.0 * static_cast<double>(r.Z.size());
    }
    for (int i = 0; i < num_states; ++i) {
      if (count[i] == 0) continue;
      out.equation_variance[i] = std::max(sum[i] / count[i], 1e-300);
      out.equation_r_squared[i] = total[i] > 0 ? 1.0 - sum[i] / total[i] : 0;
      weight[i] = 1.0 / std::sqrt(out.equation_variance[i]);
    }
  }
  // The weights of the second pass are those of the first pass's residuals;
  // the solution and covariance are those of the second pass.
  out.theta = theta;
  out.frequencies = static_cast<int>(Z.size());
  out.condition_number = regression.condition_number;
  const double s2 = std::max(
      (Z - X * theta).squaredNorm() / static_cast<double>(2 * Z.size() - k),
      1e-300);
  const Eigen::MatrixXd F = (X.adjoint() * X).real() / s2;
  const InformationAnalysis information = AnalyzeInformation(F);
  out.unidentifiable = information.unidentifiable;
  out.covariance =
      regression.usable ? regression.covariance : information.covariance;
  out.usable = regression.usable;
  out.message = regression.usable ? "" : regression.message;
  return out;
}

void ZeroFrequencyRows::Add(const Eigen::MatrixXcd& T0,
                            const Eigen::VectorXd& x_first,
                            const Eigen::VectorXd& x_last,
                            double duration_s,
                            double scale) {
  const int n = layout_.num_states;
  const int k = static_cast<int>(layout_.estimated.size());
  const int z = static_cast<int>(layout_.zero_frequency.size());
  if (z == 0) return;
  for (int i = 0; i < n; ++i) {
    Row row;
    row.equation = i;
    row.x = scale * duration_s *
            layout_.zero_frequency_regressors.row(i).transpose();
    if (row.x.cwiseAbs().maxCoeff() == 0.0) continue;
    row.used = Eigen::VectorXd::Zero(k);
    for (size_t e = 0; e < layout_.entries.size(); ++e) {
      if (layout_.entries[e].first == i)
        row.used[layout_.entries[e].second] +=
            scale * T0(0, 2 * n + static_cast<Eigen::Index>(e)).real();
    }
    // The c channel holds the zero-frequency terms at their start values:
    // added back, so that z is the integral of the equation without them.
    double start_terms = 0;
    for (int q = 0; q < z; ++q)
      start_terms +=
          layout_.zero_frequency_regressors(i, q) *
          layout_.free_start[layout_.zero_frequency[static_cast<size_t>(q)]];
    row.z = scale * (x_last[i] - x_first[i] - T0(0, n + i).real() +
                     start_terms * duration_s);
    rows_.push_back(std::move(row));
  }
}

bool ZeroFrequencyRows::Solve(const FrequencyEquationSolution& solution,
                              Eigen::VectorXd* theta,
                              Eigen::MatrixXd* covariance,
                              Eigen::MatrixXd* cross_covariance) const {
  const int z = static_cast<int>(layout_.zero_frequency.size());
  const Eigen::Index r = static_cast<Eigen::Index>(rows_.size());
  const Eigen::Index k = solution.theta.size();
  if (z == 0 || r < z) return false;
  Eigen::MatrixXd A(r, z), U(r, k);
  Eigen::VectorXd b(r);
  for (Eigen::Index i = 0; i < r; ++i) {
    const Row& row = rows_[static_cast<size_t>(i)];
    const double variance = 2.0 * solution.equation_variance[row.equation];
    if (!(variance > 0)) return false;
    const double w = 1.0 / std::sqrt(variance);
    A.row(i) = w * row.x.transpose();
    U.row(i) = w * row.used.transpose();
    b[i] = w * row.z;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < z) return false;
  const Eigen::MatrixXd G = (A.transpose() * A).inverse() * A.transpose();
  *theta = G * (b - U * solution.theta);
  const Eigen::MatrixXd GU = G * U;
  *covariance = G * G.transpose() + GU * solution.covariance * GU.transpose();
  *cross_covariance = -GU * solution.covariance;
  return theta->allFinite() && covariance->allFinite();
}

// (frequency_core.h) The states of each segment, samples x states: measured, or
// reconstructed from fitted outputs whose equations are affine in the states,
// do not depend on the free parameters and determine the unmeasured states
// (least squares).
std::vector<Eigen::MatrixXd> StatesForEquationError(
    const Experiment& e,
    const std::vector<double>& values,
    const std::vector<int>& free,
    std::string* log) {
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states();
  std::vector<int> missing, measured;
  for (int i = 0; i < n; ++i) {
    bool all = true;
    for (const Segment& s : e.segments)
      all = all && s.measured_states.rows() > 0 &&
            s.measured_states.col(i).allFinite();
    (all ? measured : missing).push_back(i);
  }
  std::vector<Eigen::MatrixXd> states;
  for (const Segment& s : e.segments) states.push_back(s.measured_states);
  if (missing.empty()) return states;
  const std::string first_missing =
      def.states[static_cast<size_t>(missing[0])].name;
  auto refuse = [&](const std::string& why) {
    throw InputError(
        e.spec.path, 0, 0,
        "frequency_equation_error needs every state measured: state '" +
            first_missing + "' has no channel, and " + why +
            " (map it under channels:, or use method: frequency_output_error)");
  };
  if (!model.is_affine())
    refuse("the model's outputs are not affine in the states");
  // Output rows that do not change with the free parameters.
  const std::vector<double> zero_x(static_cast<size_t>(n), 0.0),
      zero_u(static_cast<size_t>(model.num_inputs()), 0.0);
  const Eigen::MatrixXd K =
      AffineBlock(model, values, zero_x, zero_u, e.fit_outputs);
  std::vector<double> moved = values;
  for (size_t j = 0; j < free.size(); ++j) {
    const size_t i = static_cast<size_t>(free[j]);
    moved[i] += (0.37 + 0.1 * static_cast<double>(j)) *
                std::max(std::abs(values[i]), 1e-3);
  }
  const Eigen::MatrixXd K2 =
      AffineBlock(model, moved, zero_x, zero_u, e.fit_outputs);
  std::vector<int> rows;
  for (Eigen::Index o = 0; o < static_cast<Eigen::Index>(e.fit_outputs.size());
       ++o) {
    const Eigen::VectorXd row = K.row(n + o).transpose();
    if ((K2.row(n + o).transpose() - row).norm() > 1e-12 * (1 + row.norm()))
      continue;
    bool useful = false;
    for (int i : missing) useful = useful || row[1 + i] != 0.0;
    if (useful) rows.push_back(static_cast<int>(o));
  }
  const int m = model.num_inputs();
  Eigen::MatrixXd Cm(rows.size(), missing.size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < missing.size(); ++c)
      Cm(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          K(n + rows[r], 1 + missing[c]);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Cm);
  if (rows.empty() || qr.rank() < static_cast<Eigen::Index>(missing.size()))
    refuse(
        "the fitted outputs whose equations do not depend on the free "
        "parameters do not determine it");
  for (size_t g = 0; g < e.segments.size(); ++g) {
    const Segment& s = e.segments[g];
    Eigen::MatrixXd& x = states[g];
    for (Eigen::Index k = 0; k < s.samples(); ++k) {
      Eigen::VectorXd rhs(rows.size());
      for (size_t r = 0; r < rows.size(); ++r) {
        const Eigen::Index o = n + rows[r];
        double v = s.measured(k, rows[r]) - K(o, 0);
        for (int i : measured) v -= K(o, 1 + i) * x(k, i);
        for (int j = 0; j < m; ++j) v -= K(o, 1 + n + j) * s.inputs(k, j);
        rhs[static_cast<Eigen::Index>(r)] = v;
      }
      const Eigen::VectorXd solved = qr.solve(rhs);
      for (size_t c = 0; c < missing.size(); ++c)
        x(k, missing[c]) = solved[static_cast<Eigen::Index>(c)];
    }
  }
  std::string from;
  for (int r : rows)
    from +=
        (from.empty() ? "" : ", ") +
        def.outputs[static_cast<size_t>(e.fit_outputs[static_cast<size_t>(r)])]
            .name;
  std::string which;
  for (int i : missing)
    which +=
        (which.empty() ? "" : ", ") + def.states[static_cast<size_t>(i)].name;
  *log += "states " + which + " reconstructed from the fitted outputs " + from +
          " (their output equations, affine and free of the estimated "
          "parameters, solved by least squares at every sample)\n";
  return states;
}

}  // namespace flightid::internal
