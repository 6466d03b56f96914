#include "flightid/frequency/equivalent_system.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

#include "flightid/core/error.h"

namespace flightid {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double ValueOf(double x) { return x; }
template <typename Jet>
double ValueOf(const Jet& x) {
  return x.a;
}

// theta = [K, z_1..z_a, (zeta_1, wn_1)..(zeta_b, wn_b), p_1..p_c]; tau apart.
struct Layout {
  int zeros = 0, second_order = 0, poles = 0, integrators = 0;
  double gain_phase_deg = 0.0;  // 0 or 180, from the sign of K's start value
  int size() const { return 1 + zeros + 2 * second_order + poles; }
};

template <typename T>
void Response(const Layout& L,
              const T* theta,
              const T& tau,
              double w,
              T* magnitude_db,
              T* phase_deg) {
  using std::abs;
  using std::atan2;
  using std::log10;
  T mag = 20.0 * log10(abs(theta[0]));
  T phase = T(L.gain_phase_deg);
  int i = 1;
  for (int a = 0; a < L.zeros; ++a, ++i) {
    mag += 10.0 * log10(w * w + theta[i] * theta[i]);
    phase += kDegPerRad * atan2(T(w), theta[i]);
  }
  for (int b = 0; b < L.second_order; ++b, i += 2) {
    const T& zeta = theta[i];
    const T& wn = theta[i + 1];
    const T re = wn * wn - w * w, im = 2.0 * zeta * wn * w;
    mag -= 10.0 * log10(re * re + im * im);
    phase -= kDegPerRad * atan2(im, re);
  }
  for (int c = 0; c < L.poles; ++c, ++i) {
    mag -= 10.0 * log10(w * w + theta[i] * theta[i]);
    phase -= kDegPerRad * atan2(T(w), theta[i]);
  }
  mag -= 20.0 * L.integrators * std::log10(w);
  phase -= 90.0 * L.integrators + kDegPerRad * w * tau;
  *magnitude_db = mag;
  *phase_deg = phase;
}

// The two weighted residuals of one frequency (see the header).
class MismatchResidual {
 public:
  MismatchResidual(const Layout& layout,
                   double w,
                   double magnitude_db,
                   double phase_deg,
                   double gain_scale,
                   double phase_scale)
      : layout_(layout),
        w_(w),
        magnitude_db_(magnitude_db),
        phase_deg_(phase_deg),
        gain_scale_(gain_scale),
        phase_scale_(phase_scale) {}

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    T mag, phase;
    Response(layout_, parameters[0], parameters[1][0], w_, &mag, &phase);
    T d = T(phase_deg_) - phase;
    d -= 360.0 * std::round(ValueOf(d) / 360.0);  // wrapped to (-180, 180]
    residuals[0] = gain_scale_ * (T(magnitude_db_) - mag);
    residuals[1] = phase_scale_ * d;
    return true;
  }

  static ceres::CostFunction* Create(const Layout& layout,
                                     double w,
                                     double magnitude_db,
                                     double phase_deg,
                                     double gain_scale,
                                     double phase_scale) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<MismatchResidual, 8>(
        new MismatchResidual(layout, w, magnitude_db, phase_deg, gain_scale,
                             phase_scale));
    cost->AddParameterBlock(layout.size());
    cost->AddParameterBlock(1);
    cost->SetNumResiduals(2);
    return cost;
  }

 private:
  const Layout layout_;
  const double w_, magnitude_db_, phase_deg_, gain_scale_, phase_scale_;
};

Layout LayoutOf(const EquivalentSystemParameters& p) {
  Layout L;
  L.zeros = static_cast<int>(p.zeros_rad_per_s.size());
  L.second_order = p.num_second_order();
  L.poles = static_cast<int>(p.poles_rad_per_s.size());
  L.integrators = p.integrators;
  L.gain_phase_deg = p.gain < 0 ? 180.0 : 0.0;
  return L;
}

std::vector<double> Pack(const EquivalentSystemParameters& p) {
  std::vector<double> theta = {p.gain};
  for (double z : p.zeros_rad_per_s) theta.push_back(z);
  for (int j = 0; j < p.num_second_order(); ++j) {
    theta.push_back(p.damping_ratios[static_cast<size_t>(j)]);
    theta.push_back(p.natural_frequencies_rad_per_s[static_cast<size_t>(j)]);
  }
  for (double q : p.poles_rad_per_s) theta.push_back(q);
  return theta;
}

EquivalentSystemParameters Unpack(const EquivalentSystemParameters& shape,
                                  const double* theta,
                                  double tau) {
  EquivalentSystemParameters p = shape;
  size_t i = 0;
  p.gain = theta[i++];
  for (double& z : p.zeros_rad_per_s) z = theta[i++];
  for (int j = 0; j < p.num_second_order(); ++j) {
    p.damping_ratios[static_cast<size_t>(j)] = theta[i++];
    p.natural_frequencies_rad_per_s[static_cast<size_t>(j)] = theta[i++];
  }
  for (double& q : p.poles_rad_per_s) q = theta[i++];
  p.delay_s = tau;
  return p;
}

}  // namespace

bool EquivalentSystemParameters::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "equivalent system: " + m;
    return false;
  };
  if (natural_frequencies_rad_per_s.size() != damping_ratios.size())
    return fail("as many damping ratios as natural frequencies are needed");
  if (integrators < 0) return fail("integrators must be >= 0");
  if (!std::isfinite(gain) || gain == 0)
    return fail("the gain must be finite and nonzero");
  for (const std::vector<double>* v :
       {&zeros_rad_per_s, &natural_frequencies_rad_per_s, &damping_ratios,
        &poles_rad_per_s})
    for (double x : *v)
      if (!std::isfinite(x)) return fail("the parameters must be finite");
  for (double wn : natural_frequencies_rad_per_s)
    if (!(wn > 0)) return fail("natural frequencies must be > 0");
  if (!std::isfinite(delay_s)) return fail("the delay must be finite");
  return true;
}

EquivalentSystemOptions::EquivalentSystemOptions() {
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 200;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.logging_type = ceres::SILENT;
}

bool EquivalentSystemOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "equivalent-system options: " + m;
    return false;
  };
  if (!(min_frequency_rad_per_s >= 0) ||
      !(max_frequency_rad_per_s > min_frequency_rad_per_s))
    return fail("the band needs 0 <= min < max");
  if (!(gain_weight >= 0) || !(phase_weight >= 0) ||
      gain_weight + phase_weight == 0)
    return fail("the weights must be >= 0 and not both 0");
  std::string inner;
  if (!solver.IsValid(&inner)) return fail(inner);
  return true;
}

bool EquivalentSystemSummary::IsSolutionUsable() const {
  return converged && covariance.allFinite();
}

std::string EquivalentSystemSummary::BriefReport() const {
  std::ostringstream s;
  s << "equivalent system: J = " << FormatNumber("%.4g", cost) << " over "
    << frequencies_used << " frequencies ("
    << (IsGoodMatch() ? "good match, J <= 100" : "poor match, J > 100") << "), "
    << iterations << " iterations" << (converged ? "" : ", not converged");
  if (!message.empty()) s << ": " << message;
  return s.str();
}

std::string EquivalentSystemSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  auto line = [&](const std::string& name, double v, double e) {
    s << "  " << name << " = " << FormatNumber("%.6g", v) << " +- "
      << FormatNumber("%.3g", e) << "\n";
  };
  line("K", estimates.gain, standard_errors.gain);
  for (size_t i = 0; i < estimates.zeros_rad_per_s.size(); ++i)
    line("z_" + std::to_string(i) + " (rad/s)", estimates.zeros_rad_per_s[i],
         standard_errors.zeros_rad_per_s[i]);
  for (int j = 0; j < estimates.num_second_order(); ++j) {
    const size_t k = static_cast<size_t>(j);
    line("wn_" + std::to_string(j) + " (rad/s)",
         estimates.natural_frequencies_rad_per_s[k],
         standard_errors.natural_frequencies_rad_per_s[k]);
    line("zeta_" + std::to_string(j), estimates.damping_ratios[k],
         standard_errors.damping_ratios[k]);
  }
  for (size_t i = 0; i < estimates.poles_rad_per_s.size(); ++i)
    line("p_" + std::to_string(i) + " (rad/s)", estimates.poles_rad_per_s[i],
         standard_errors.poles_rad_per_s[i]);
  line("tau (s)", estimates.delay_s, standard_errors.delay_s);
  return s.str();
}

void EquivalentSystemResponse(const EquivalentSystemParameters& p,
                              double w,
                              double* magnitude_db,
                              double* phase_deg) {
  const Layout L = LayoutOf(p);
  const std::vector<double> theta = Pack(p);
  Response<double>(L, theta.data(), p.delay_s, w, magnitude_db, phase_deg);
}

EquivalentSystemSummary FitEquivalentSystem(
    const Eigen::VectorXd& w,
    const Eigen::VectorXcd& H,
    const Eigen::VectorXd& coherence,
    const EquivalentSystemParameters& start,
    const EquivalentSystemOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!start.IsValid(&why)) throw InputError(why);
  if (H.size() != w.size() ||
      (options.coherence_weighting && coherence.size() != w.size()))
    throw InputError("equivalent system: " + std::to_string(w.size()) +
                     " frequencies, " + std::to_string(H.size()) +
                     " response values, " + std::to_string(coherence.size()) +
                     " coherence values");
  const Layout L = LayoutOf(start);
  std::vector<Eigen::Index> used;
  for (Eigen::Index m = 0; m < w.size(); ++m)
    if (w[m] >= options.min_frequency_rad_per_s &&
        w[m] <= options.max_frequency_rad_per_s && w[m] > 0 &&
        std::abs(H[m]) > 0 && std::isfinite(std::abs(H[m])))
      used.push_back(m);
  const int n = static_cast<int>(used.size());
  const int p = L.size() + (options.estimate_delay ? 1 : 0);
  if (2 * n <= p)
    throw InputError("equivalent system: " + std::to_string(n) +
                     " frequencies in the band for " + std::to_string(p) +
                     " parameters");
  std::vector<double> theta = Pack(start);
  double tau = start.delay_s;
  ceres::Problem problem;
  // Unwrapped measured phase, so that each residual starts near the model.
  double previous = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Index m = used[static_cast<size_t>(k)];
    const double mag = 20.0 * std::log10(std::abs(H[m]));
    double phase = std::arg(H[m]) * kDegPerRad;
    if (k > 0) phase -= 360.0 * std::round((phase - previous) / 360.0);
    previous = phase;
    const double g2 = options.coherence_weighting ? coherence[m] : 1.0;
    const double wg = options.coherence_weighting
                          ? std::pow(1.58 * (1.0 - std::exp(-g2)), 2)
                          : 1.0;
    const double base = 20.0 / n * wg;
    problem.AddResidualBlock(
        MismatchResidual::Create(L, w[m], mag, phase,
                                 std::sqrt(base * options.gain_weight),
                                 std::sqrt(base * options.phase_weight)),
        nullptr, theta.data(), &tau);
  }
  for (int j = 0; j < L.second_order; ++j)
    problem.SetParameterLowerBound(theta.data(), 1 + L.zeros + 2 * j + 1, 1e-9);
  if (!options.estimate_delay) problem.SetParameterBlockConstant(&tau);
  ceres::Solver::Summary solver;
  ceres::Solve(options.solver, &problem, &solver);

  EquivalentSystemSummary out;
  out.converged = solver.termination_type == ceres::CONVERGENCE;
  out.message = out.converged ? "" : solver.message;
  out.iterations = static_cast<int>(solver.iterations.size());
  out.frequencies_used = n;
  out.estimates = Unpack(start, theta.data(), tau);
  out.parameter_names.push_back("K");
  for (int a = 0; a < L.zeros; ++a)
    out.parameter_names.push_back("z_" + std::to_string(a));
  for (int b = 0; b < L.second_order; ++b) {
    out.parameter_names.push_back("zeta_" + std::to_string(b));
    out.parameter_names.push_back("wn_" + std::to_string(b));
  }
  for (int c = 0; c < L.poles; ++c)
    out.parameter_names.push_back("p_" + std::to_string(c));
  if (options.estimate_delay) out.parameter_names.push_back("tau");

  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = {theta.data()};
  if (options.estimate_delay) evaluate.parameter_blocks.push_back(&tau);
  double half_cost = 0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  problem.Evaluate(evaluate, &half_cost, &residuals, nullptr, &jacobian);
  out.cost = 2.0 * half_cost;
  Eigen::MatrixXd R =
      Eigen::MatrixXd::Zero(jacobian.num_rows, jacobian.num_cols);
  for (int r = 0; r < jacobian.num_rows; ++r)
    for (int k = jacobian.rows[static_cast<size_t>(r)];
         k < jacobian.rows[static_cast<size_t>(r) + 1]; ++k)
      R(r, jacobian.cols[static_cast<size_t>(k)]) =
          jacobian.values[static_cast<size_t>(k)];
  const double s2 = out.cost / static_cast<double>(2 * n - p);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(R.transpose() * R);
  if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all()) {
    out.covariance = s2 * ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  } else {
    out.covariance = Eigen::MatrixXd::Constant(p, p, NAN);
    out.message += (out.message.empty() ? "" : "; ") +
                   std::string("the Hessian is singular");
  }
  const Eigen::VectorXd sd = out.covariance.diagonal().cwiseSqrt();
  out.standard_errors =
      Unpack(start, sd.data(), options.estimate_delay ? sd[p - 1] : 0.0);
  out.standard_errors.gain = sd[0];
  out.standard_errors.integrators = 0;
  out.frequencies_used_rad_per_s.resize(n);
  out.fitted_magnitude_db.resize(n);
  out.fitted_phase_deg.resize(n);
  for (int k = 0; k < n; ++k) {
    const double wk = w[used[static_cast<size_t>(k)]];
    out.frequencies_used_rad_per_s[k] = wk;
    Response<double>(L, theta.data(), tau, wk, &out.fitted_magnitude_db[k],
                     &out.fitted_phase_deg[k]);
  }
  return out;
}

}  // namespace flightid
