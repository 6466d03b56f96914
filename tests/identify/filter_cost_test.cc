// The filter of the filter-error method (flightid/identify/cost_functions/
// filter_cost.h): the Riccati solution, the Jacobians through the filter and
// the gain, the output-error limit F = 0, and the square-root information
// form.
#include "flightid/identify/cost_functions/filter_cost.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "flightid/identify/experiment.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/internal/riccati.h"
#include "flightid/io/model_file.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

using internal::DynamicMatrix;

// The residual of the filter Riccati equation (riccati.h) at P.
Eigen::MatrixXd RiccatiResidual(const Eigen::MatrixXd& Phi,
                                const Eigen::MatrixXd& C,
                                const Eigen::MatrixXd& R,
                                const Eigen::MatrixXd& Q,
                                const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd B = C * P * C.transpose() + R;
  return Phi * P * Phi.transpose() -
         Phi * P * C.transpose() * B.inverse() * C * P * Phi.transpose() + Q -
         P;
}

// A random system: Phi with spectral radius `radius` (an unstable one above
// 1), two outputs, process noise on two of four states.
struct RandomSystem {
  explicit RandomSystem(double radius, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n;
    Eigen::MatrixXd M(4, 4);
    for (int i = 0; i < 16; ++i) M(i) = n(rng);
    const double rho = M.eigenvalues().cwiseAbs().maxCoeff();
    Phi = radius / rho * M;
    C = Eigen::MatrixXd(2, 4);
    for (int i = 0; i < 8; ++i) C(i) = n(rng);
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(4, 2);
    F(1, 0) = 0.3, F(3, 1) = 0.7;
    Q = F * F.transpose();
    R = Eigen::Vector2d(0.04, 0.09).asDiagonal();
  }
  Eigen::MatrixXd Phi, C, Q, R;
};

// The doubling algorithm solves the equation to rounding, and its solution is
// the stabilizing one (the filter's closed loop Phi (I - K C) inside the unit
// circle), for stable and unstable Phi. The residual bound: SDA converges
// quadratically to the fixed point, so what is left is the rounding of the
// matrix products, a few eps times |Phi|^2 |P| (|Phi| < 3 here): 1e-12 |P|.
TEST(FilterRiccati, DoublingSolvesTheEquation) {
  for (const double radius : {0.97, 1.05, 1.3}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const RandomSystem s(radius, seed * 7 + testing::Seed());
      DynamicMatrix<double> P;
      const internal::RiccatiStatus status =
          internal::SolveFilterRiccati<double>(s.Phi, s.C, s.R.inverse(), s.Q,
                                               &P);
      ASSERT_TRUE(status.converged) << "radius " << radius;
      EXPECT_LT(RiccatiResidual(s.Phi, s.C, s.R, s.Q, P).norm(),
                1e-12 * P.norm())
          << "radius " << radius << " seed " << seed;
      const Eigen::MatrixXd K =
          P * s.C.transpose() * (s.C * P * s.C.transpose() + s.R).inverse();
      const Eigen::MatrixXd closed =
          s.Phi * (Eigen::MatrixXd::Identity(4, 4) - K * s.C);
      EXPECT_LT(closed.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
      EXPECT_LE(status.iterations, 40);
    }
  }
}

// Units make the equation badly scaled without changing its solution: the
// same systems in states x' = T^-1 x of sizes 1e3 to 1e-3 (a gust in m/s
// beside an angle in rad) and outputs z' = D z, D = diag(1e3, 1e-2) (a rate
// gyro's R of 1e-7 beside an airspeed's), whose exact solution is
// T^-1 P T^-T: every entry within 1e-10 of the scale sqrt(P'_ii P'_jj) (the
// conditioning of the Stein equations of the refinement, 1 / (1 - rho^2)
// < 1e2 here, times the rounding of the unscaled problem). An invariance
// test: on these 4-state systems the doubling alone meets it too; the loss
// the refinement repairs shows on the Dryden flight
// (FilterSegmentCost.DrydenLikelihoodIsSmoothAtTheEstimates).
TEST(FilterRiccati, BadlyScaledUnitsGiveTheSameSolution) {
  const Eigen::Vector4d t(1e3, 1.0, 1e-2, 1e-3);
  const Eigen::Vector2d d(1e3, 1e-2);
  for (const double radius : {0.97, 1.05, 1.3}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const RandomSystem s(radius, seed * 7 + testing::Seed());
      DynamicMatrix<double> P, P_scaled;
      ASSERT_TRUE(internal::SolveFilterRiccati<double>(s.Phi, s.C,
                                                       s.R.inverse(), s.Q, &P)
                      .converged);
      const Eigen::MatrixXd Ti = t.cwiseInverse().asDiagonal();
      const Eigen::MatrixXd Phi = Ti * s.Phi * t.asDiagonal();
      const Eigen::MatrixXd C = d.asDiagonal() * s.C * t.asDiagonal();
      const Eigen::MatrixXd R = d.asDiagonal() * s.R * d.asDiagonal();
      const Eigen::MatrixXd Q = Ti * s.Q * Ti;
      ASSERT_TRUE(internal::SolveFilterRiccati<double>(Phi, C, R.inverse(), Q,
                                                       &P_scaled)
                      .converged)
          << "radius " << radius << " seed " << seed;
      const Eigen::MatrixXd expected = Ti * P * Ti;
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          EXPECT_LE(std::abs(P_scaled(i, j) - expected(i, j)),
                    1e-10 * std::sqrt(expected(i, i) * expected(j, j)))
              << "radius " << radius << " seed " << seed << " P(" << i << ","
              << j << ")";
        }
      }
    }
  }
}

// The concentrated likelihood of the bundled Dryden flight
// (datasets/experiments/nt33a-longitudinal-turbulence: 7 states, gusts with
// P ~ 2e3 m^2/s^2 beside rate-gyro and vane variances of 1e-7 to 1e-6), at
// its filter-error estimates (theta, F and R), is a smooth function of the
// derivatives: each one's central differences of c = sum |r|^2 at h = 1e-6
// and 1e-4 of its value agree within 1e-3 of the slope that one standard
// error sigma_i away from the optimum has, 2 c / (N ny sigma_i) (the
// likelihood is (N ny / 2) ln c, and rises by 1/2 over one sigma). With the
// doubling's solution alone (riccati.h) they differed by 10 to 300 times that
// slope: at such a point a step of 3e-12 in Xu moved the cost by 5e-4, and
// the optimizer stopped wherever its steps fell into the noise.
TEST(FilterSegmentCost, DrydenLikelihoodIsSmoothAtTheEstimates) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml"));
  const FitSummary fit =
      EstimateFilterError(e, FilterErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(fit.converged()) << fit.message;
  FilterShared shared;
  shared.model = e.model.get();
  shared.outputs = e.fit_outputs;
  shared.parameter_values = e.parameters.ModelValues();
  SegmentLayout layout;
  std::vector<double> local;
  for (const auto& est : fit.estimates) {
    if (est.kind == ParameterKind::kInitialState) {
      layout.free_states.push_back(est.index);
      local.push_back(est.value);
    }
  }
  for (int i = 0; i < e.parameters.size(); ++i) {
    if (!e.parameters[i].free) continue;
    shared.free_parameters.push_back(i);
    for (const auto& est : fit.estimates) {
      if (est.kind == ParameterKind::kModel && est.name == e.parameters[i].name)
        shared.parameter_values[static_cast<size_t>(i)] = est.value;
    }
  }
  shared.noise_states = {e.model->FindState("ug"), e.model->FindState("wg1")};
  shared.noise_inputs = {-1, -1};
  for (const char* name : {"F_ug", "F_wg1"}) {
    for (const auto& est : fit.estimates) {
      if (est.name == name)
        shared.noise_intensities.push_back(est.value * est.value);
    }
  }
  ASSERT_EQ(shared.noise_intensities.size(), 2u);
  shared.free_noise = {0, 1};
  shared.measurement_variance = fit.noise_variance;
  shared.concentrated = true;
  FilterSegmentCost cost(&shared, &e.segments[0], layout);
  std::vector<double> theta;
  for (int i : shared.free_parameters)
    theta.push_back(shared.parameter_values[static_cast<size_t>(i)]);
  theta.insert(theta.end(), shared.noise_intensities.begin(),
               shared.noise_intensities.end());
  std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
  auto c = [&](const std::vector<double>& t) {
    EXPECT_TRUE(cost.WhitenedResiduals(t.data(), local.data(), r.data()));
    double sum = 0;
    for (double v : r) sum += v * v;
    return sum;
  };
  for (size_t i = 0; i < shared.free_parameters.size(); ++i) {
    auto slope = [&](double relative) {
      std::vector<double> t = theta;
      const double h = relative * std::max(std::abs(theta[i]), 1e-3);
      t[i] = theta[i] + h;
      const double up = c(t);
      t[i] = theta[i] - h;
      return (up - c(t)) / (2 * h);
    };
    const std::string& name = e.parameters[shared.free_parameters[i]].name;
    double sigma = 0;
    for (const auto& est : fit.estimates) {
      if (est.kind == ParameterKind::kModel && est.name == name)
        sigma = est.standard_error;
    }
    ASSERT_GT(sigma, 0) << name;
    const double samples = static_cast<double>(r.size());  // N ny
    const double one_sigma_slope = 2 * c(theta) / (samples * sigma);
    const double fine = slope(1e-6), coarse = slope(1e-4);
    EXPECT_LE(std::abs(fine - coarse), 1e-3 * one_sigma_slope)
        << "parameter " << name << ": slope " << fine << " at h = 1e-6, "
        << coarse << " at 1e-4";
  }
}

// Run with Jets, the iteration gives the derivative of the solution: against
// central differences of the double solution in each element of Phi, C, Q.
// Step 1e-6 of O(1) entries: truncation O(h^2 |P'''|) ~ 1e-12 and rounding
// eps |P| / h ~ 1e-10, so 1e-7 relative to the largest derivative.
TEST(FilterRiccati, JetDerivativesMatchDifferences) {
  using J = ceres::Jet<double, 3>;
  const RandomSystem s(1.1, 3 + testing::Seed());
  auto jets = [](const Eigen::MatrixXd& M) {
    DynamicMatrix<J> out(M.rows(), M.cols());
    for (Eigen::Index i = 0; i < M.size(); ++i) out(i) = J(M(i));
    return out;
  };
  DynamicMatrix<J> Phi = jets(s.Phi), C = jets(s.C), Q = jets(s.Q),
                   Ri = jets(s.R.inverse());
  Phi(0, 1).v[0] = 1.0;  // direction 0: Phi(0, 1)
  C(1, 2).v[1] = 1.0;    // direction 1: C(1, 2)
  Q(1, 1).v[2] = 1.0;    // direction 2: Q(1, 1)
  DynamicMatrix<J> P;
  ASSERT_TRUE(internal::SolveFilterRiccati<J>(Phi, C, Ri, Q, &P).converged);
  const double h = 1e-6;
  for (int d = 0; d < 3; ++d) {
    Eigen::MatrixXd Phi_p = s.Phi, Phi_m = s.Phi, C_p = s.C, C_m = s.C,
                    Q_p = s.Q, Q_m = s.Q;
    if (d == 0) Phi_p(0, 1) += h, Phi_m(0, 1) -= h;
    if (d == 1) C_p(1, 2) += h, C_m(1, 2) -= h;
    if (d == 2) Q_p(1, 1) += h, Q_m(1, 1) -= h;
    DynamicMatrix<double> Pp, Pm;
    ASSERT_TRUE(internal::SolveFilterRiccati<double>(Phi_p, C_p, s.R.inverse(),
                                                     Q_p, &Pp)
                    .converged);
    ASSERT_TRUE(internal::SolveFilterRiccati<double>(Phi_m, C_m, s.R.inverse(),
                                                     Q_m, &Pm)
                    .converged);
    const Eigen::MatrixXd numeric = (Pp - Pm) / (2 * h);
    Eigen::MatrixXd exact(4, 4);
    for (Eigen::Index i = 0; i < 16; ++i) exact(i) = P(i).v[d];
    EXPECT_LT((exact - numeric).cwiseAbs().maxCoeff(),
              1e-7 * exact.cwiseAbs().maxCoeff())
        << "direction " << d;
  }
}

// A filter-error problem on a synthetic flight: model parameters, process
// noise terms, the segment's layout.
struct FilterFixture {
  FilterFixture(const std::string& model_file,
                std::vector<double> truth,
                std::vector<double> noise_sigma,
                std::vector<int> noise_states,
                std::vector<int> noise_inputs,
                std::vector<double> noise,
                double dt,
                double duration,
                std::vector<double> initial_state = {},
                std::vector<double> input_offset = {},
                std::vector<double> input_scale = {}) {
    options.model_file = model_file;
    options.truth = truth;
    options.noise_sigma = noise_sigma;
    options.dt = dt;
    options.duration_s = duration;
    options.initial_state = initial_state;
    options.input_offset = input_offset;
    options.input_scale = input_scale;
    experiment = testing::MakeSyntheticExperiment(options);
    shared.model = experiment.model.get();
    shared.outputs = experiment.fit_outputs;
    shared.parameter_values = truth;
    for (size_t i = 0; i < truth.size(); ++i) {
      if (experiment.parameters[static_cast<int>(i)].free)
        shared.free_parameters.push_back(static_cast<int>(i));
    }
    shared.noise_states = noise_states;
    shared.noise_inputs = noise_inputs;
    for (double f : noise) shared.noise_intensities.push_back(f * f);
    for (size_t t = 0; t < noise.size(); ++t)
      shared.free_noise.push_back(static_cast<int>(t));
    shared.measurement_variance = Eigen::VectorXd(noise_sigma.size());
    for (size_t j = 0; j < noise_sigma.size(); ++j)
      shared.measurement_variance[static_cast<Eigen::Index>(j)] =
          std::pow(2 * noise_sigma[j], 2);
  }
  // The shared unknowns: the free model parameters, then the q = F^2.
  std::vector<double> Shared() const {
    std::vector<double> v;
    for (int i : shared.free_parameters)
      v.push_back(shared.parameter_values[static_cast<size_t>(i)]);
    for (double q : shared.noise_intensities) v.push_back(q);
    return v;
  }
  // The same with F = sqrt(q) in place of the q (InNoiseDeviations).
  std::vector<double> SharedWithDeviations() const {
    std::vector<double> v = Shared();
    for (size_t t = shared.free_parameters.size(); t < v.size(); ++t)
      v[t] = std::sqrt(v[t]);
    return v;
  }
  testing::SyntheticOptions options;
  Experiment experiment;
  FilterShared shared;
};

// The NT-33A linear longitudinal model (4 states, 5 outputs), 10 free
// derivatives, process noise F on w and q.
FilterFixture Linear(std::vector<double> noise = {0.3, 0.02}) {
  return FilterFixture(
      "datasets/models/nt33a_longitudinal_body.yaml",
      {-0.0391, 0.0815, -0.248, -0.936, 0.00104331, -0.0271325, -0.694,
       0.157277, -4.08432, -4.19, -0.00498688, 0.0, 0.0},
      {0.1, 0.001, 0.001, 0.001, 0.05}, {1, 2}, {-1, -1}, std::move(noise),
      0.04, 10.0);
}

// The cost with its process noise as F instead of q = F^2 (after the free
// model parameters of `shared`): dr/dF = 2 F dr/dq. GradientChecker's Ridders
// extrapolation steps by at least 1e-3 (its relative initial step size is
// also the floor of its step) times 2^5 at first, which takes q = 0.02^2
// below 0, where the Riccati equation has no solution; in F the same probe
// stays where the filter is defined (F and -F give the same filter).
class InNoiseDeviations : public ceres::CostFunction {
 public:
  InNoiseDeviations(const ceres::CostFunction* cost, const FilterShared& shared)
      : cost_(cost),
        first_(static_cast<int>(shared.free_parameters.size())),
        count_(static_cast<int>(shared.noise_intensities.size())) {
    set_num_residuals(cost->num_residuals());
    *mutable_parameter_block_sizes() = cost->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int k = parameter_block_sizes()[0];
    std::vector<double> q(parameters[0], parameters[0] + k);
    for (int t = first_; t < first_ + count_; ++t) q[t] *= q[t];
    std::vector<const double*> blocks(
        parameters, parameters + parameter_block_sizes().size());
    blocks[0] = q.data();
    if (!cost_->Evaluate(blocks.data(), residuals, jacobians)) return false;
    if (jacobians && jacobians[0]) {
      for (int i = 0; i < num_residuals(); ++i) {
        for (int t = first_; t < first_ + count_; ++t)
          jacobians[0][i * k + t] *= 2 * parameters[0][t];
      }
    }
    return true;
  }

 private:
  const ceres::CostFunction* cost_;
  int first_, count_;
};

// A lower-triangular whitening with cross terms.
Eigen::MatrixXd Whitening(int ny) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(ny, ny);
  for (int j = 0; j < ny; ++j) {
    L(j, j) = 1.0 + 0.1 * j;
    for (int l = 0; l < j; ++l) L(j, l) = 0.05 * (j - l);
  }
  return L;
}

// The numerical side of ceres::GradientChecker: Ridders' extrapolation from
// an initial step of ridders_relative_initial_step_size |x|. From its default
// 1e-2 |x| the extrapolation returned a column for F_q (0.02) that no central
// difference reproduces (central differences with steps 1e-8 to 1e-4 agree
// with each other and with the Jets to 1e-6). From 1e-4 |x| the rounding of
// the differences, eps |r| / h ~ 1e-13 absolute, fails the 1e-6 relative
// check on entries of 1e-9; the extrapolation starts at 1e-3 |x| here.
ceres::NumericDiffOptions CheckerOptions() {
  ceres::NumericDiffOptions o;
  o.ridders_relative_initial_step_size = 1e-3;
  return o;
}

// Where GradientChecker's per-entry relative test cannot be met (the point-mass
// model's airspeed of 105 m/s leaves a rounding of ~1e-13 in every residual,
// 1e-5 of an entry of 1e-8), and where its Ridders extrapolation returned a
// column (F of the elevator noise, 0.002) wrong by a factor 10 that central
// differences from 1e-1 |x| down to 1e-4 |x| converge away from as h^2: each
// column against the central difference at h = 1e-3 |x| (1e-6 at x = 0; an
// intensity q = F^2 of 4e-6 varies on its own scale, not on 1e-3). Its
// truncation error, h^2/6 |f^(3)|, is ~1e-6 of the column's largest entry for
// a function that varies on the scale of |x|, its rounding eps |r| / h below
// 1e-9; the check asks 1e-5 of the column's largest entry (10 x the
// truncation) plus 1e-9.
void ExpectColumnsMatchCentralDifferences(const ceres::CostFunction& cost,
                                          std::vector<double*> blocks) {
  const int m = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<std::vector<double>> jacobian(sizes.size());
  std::vector<double*> jacobians;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jacobian[b].resize(static_cast<size_t>(m * sizes[b]));
    jacobians.push_back(jacobian[b].data());
  }
  std::vector<double> r(static_cast<size_t>(m)), rp(r), rm(r);
  ASSERT_TRUE(cost.Evaluate(blocks.data(), r.data(), jacobians.data()));
  for (size_t b = 0; b < sizes.size(); ++b) {
    for (int c = 0; c < sizes[b]; ++c) {
      double& x = blocks[b][c];
      const double x0 = x, h = x0 != 0 ? 1e-3 * std::abs(x0) : 1e-6;
      x = x0 + h;
      ASSERT_TRUE(cost.Evaluate(blocks.data(), rp.data(), nullptr));
      x = x0 - h;
      ASSERT_TRUE(cost.Evaluate(blocks.data(), rm.data(), nullptr));
      x = x0;
      double scale = 0, worst = 0;
      for (int i = 0; i < m; ++i) {
        const double exact = jacobian[b][static_cast<size_t>(i * sizes[b] + c)];
        const double numeric =
            (rp[static_cast<size_t>(i)] - rm[static_cast<size_t>(i)]) / (2 * h);
        scale = std::max(scale, std::abs(exact));
        worst = std::max(worst, std::abs(exact - numeric));
      }
      EXPECT_LE(worst, 1e-5 * scale + 1e-9)
          << "block " << b << " column " << c << " (x = " << x0
          << "): largest entry " << scale;
    }
  }
}

// ceres::GradientChecker: the Jet Jacobian of the whitened innovations, gain
// and Riccati solution included, against central differences, on the shared
// block (derivatives and q = F^2) and the segment's block (initial states and
// a bias). Its default relative precision 1e-6 is that of Ceres' own checks;
// the filter is smooth in every unknown (the Riccati solution is analytic
// where it is stabilizing).
TEST(FilterSegmentCost, LinearJacobianAgreesWithFiniteDifferences) {
  const FilterFixture f = Linear();
  SegmentLayout layout;
  layout.free_states = {0, 2};
  layout.bias_outputs = {1};
  FilterSegmentCost cost(&f.shared, &f.experiment.segments[0], layout);
  cost.SetWhitening(Whitening(5));
  const InNoiseDeviations in_f(&cost, f.shared);
  std::vector<double> shared = f.SharedWithDeviations(),
                      local = {0.1, 0.001, 0.0005};
  std::vector<double*> blocks = {shared.data(), local.data()};
  ceres::GradientChecker::ProbeResults results;
  const ceres::GradientChecker checker(
      &in_f, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      CheckerOptions());
  EXPECT_TRUE(checker.Probe(blocks.data(), 1e-6, &results))
      << results.error_log;
}

// The nonlinear point-mass model: the gain of its linearization at the
// initial state and mean input, differentiated through nested Jets (dA/dtheta
// of the linearization A = df/dx), with one term on a state (q) and one on an
// input (the elevator: the column df/dde), against central differences
// (ExpectColumnsMatchCentralDifferences: why not GradientChecker here).
TEST(FilterSegmentCost, NonlinearJacobianAgreesWithFiniteDifferences) {
  const std::string file = "datasets/models/longitudinal_point_mass.yaml";
  const ModelDefinition d = io::ReadModelFile(testing::SourcePath(file));
  std::vector<double> truth;
  for (const auto& p : d.parameters) truth.push_back(p.value);
  const FilterFixture f(
      file, truth, {0.1, 0.001, 0.001, 0.001, 0.005, 0.05, 0.05}, {3, -1},
      {-1, 0}, {0.01, 0.002}, 0.1, 8.0, {104.67, 0.05, 0.05, 0.0},
      {-0.02, 8000.0}, {1.0, 40000.0});
  ASSERT_FALSE(f.experiment.model->is_affine());
  SegmentLayout layout;
  layout.free_states = {1, 3};
  FilterSegmentCost cost(&f.shared, &f.experiment.segments[0], layout);
  cost.SetWhitening(Whitening(7));
  std::vector<double> shared = f.Shared(), local = {0.05, 0.0};
  ExpectColumnsMatchCentralDifferences(cost, {shared.data(), local.data()});
}

// Over 32 unknowns the Jacobian comes in chunks, each its own filter run:
// every column against central differences (34 unknowns; GradientChecker's
// per-entry test failed one entry of 2000 at 1.8e-6 where 1e-6 is asked).
TEST(FilterSegmentCost, ChunkedJacobianAgrees) {
  const FilterFixture f = Linear();
  SegmentLayout layout;
  layout.free_states = {0, 1, 2, 3};
  for (int i = 0; i < 18; ++i) layout.bias_outputs.push_back(i % 5);
  FilterSegmentCost cost(&f.shared, &f.experiment.segments[0], layout);
  ASSERT_GT(cost.num_unknowns(), 32);
  std::vector<double> shared = f.Shared(), local(22, 0.001);
  ExpectColumnsMatchCentralDifferences(cost, {shared.data(), local.data()});
}

// The concentrated likelihood's weighting (filter_cost.h): with R of outputs
// 2..5 as unknowns ln R_j and the weighting (det B)^(1/(2 ny)) chol(B)^-1 of
// each evaluation's own filter, the Jets through B, its Cholesky factor and
// determinant against GradientChecker (its precision as in
// LinearJacobianAgreesWithFiniteDifferences).
TEST(FilterSegmentCost, ConcentratedJacobianAgreesWithFiniteDifferences) {
  FilterFixture f = Linear();
  f.shared.concentrated = true;
  f.shared.free_measurement_noise = {1, 2, 3, 4};
  SegmentLayout layout;
  layout.free_states = {0, 2};
  layout.bias_outputs = {1};
  FilterSegmentCost cost(&f.shared, &f.experiment.segments[0], layout);
  const InNoiseDeviations in_f(&cost, f.shared);
  std::vector<double> shared = f.SharedWithDeviations();
  for (int j : f.shared.free_measurement_noise)
    shared.push_back(std::log(f.shared.measurement_variance[j]));
  std::vector<double> local = {0.1, 0.001, 0.0005};
  std::vector<double*> blocks = {shared.data(), local.data()};
  ceres::GradientChecker::ProbeResults results;
  const ceres::GradientChecker checker(
      &in_f, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      CheckerOptions());
  checker.Probe(blocks.data(), 1e-6, &results);
  // Every entry within 1e-6 of itself, as GradientChecker asks, or within
  // 1e-12 of its column's largest entry: an entry 1e-9 of its column's size
  // (one of 20000, 6.6e-11 in a column of 1e-2) is a difference of terms of
  // the column's size, whose rounding in the Jets is of that order.
  ASSERT_EQ(results.jacobians.size(), 2u);
  for (size_t b = 0; b < results.jacobians.size(); ++b) {
    const Eigen::MatrixXd& exact = results.jacobians[b];
    const Eigen::MatrixXd& numeric = results.numeric_jacobians[b];
    for (Eigen::Index c = 0; c < exact.cols(); ++c) {
      const double column = exact.col(c).cwiseAbs().maxCoeff();
      for (Eigen::Index i = 0; i < exact.rows(); ++i) {
        const double e = exact(i, c), n = numeric(i, c);
        EXPECT_LE(std::abs(e - n),
                  1e-6 * std::max(std::abs(e), std::abs(n)) + 1e-12 * column)
            << "block " << b << " row " << i << " column " << c;
      }
    }
  }
  // The weighting is that of the filter: sum |r|^2 = (det B)^(1/ny)
  // sum nu^T B^-1 nu with B from the filter's diagnostics (to rounding), at
  // the same point in the cost's own unknowns (q = F^2).
  const size_t k = f.shared.free_parameters.size();
  for (size_t t = 0; t < f.shared.noise_intensities.size(); ++t)
    shared[k + t] = f.shared.noise_intensities[t];
  std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
  ASSERT_TRUE(cost.WhitenedResiduals(shared.data(), local.data(), r.data()));
  Eigen::MatrixXd nu;
  FilterDiagnostics diagnostics;
  ASSERT_TRUE(cost.Innovations(shared.data(), local.data(), &nu, &diagnostics));
  const Eigen::MatrixXd& B = diagnostics.innovation_covariance;
  const double expected = std::pow(B.determinant(), 1.0 / 5) *
                          B.ldlt().solve(nu.transpose() * nu).trace();
  double sum = 0;
  for (double v : r) sum += v * v;
  EXPECT_NEAR(sum, expected, 1e-10 * expected);
}

// With F = 0 the gain is 0 and the predictor is the simulation: the
// innovations are output error's residuals (the same RK4 transition
// matrices; only the order of the sums differs, so 1e-12 of the outputs'
// scale), for the affine and the nonlinear model.
TEST(FilterSegmentCost, NoProcessNoiseIsOutputError) {
  FilterFixture f = Linear();
  f.shared.noise_intensities = {0.0, 0.0};
  const FilterSegmentCost cost(&f.shared, &f.experiment.segments[0],
                               SegmentLayout());
  const std::vector<double> shared = f.Shared();
  Eigen::MatrixXd innovations;
  FilterDiagnostics diagnostics;
  ASSERT_TRUE(
      cost.Innovations(shared.data(), nullptr, &innovations, &diagnostics));
  EXPECT_EQ(diagnostics.gain.cwiseAbs().maxCoeff(), 0.0);
  SharedProblem oe;
  oe.model = f.shared.model;
  oe.outputs = f.shared.outputs;
  oe.free_parameters = f.shared.free_parameters;
  oe.parameter_values = f.shared.parameter_values;
  const SegmentCost simulation(&oe, &f.experiment.segments[0], SegmentLayout());
  const Eigen::MatrixXd residuals =
      simulation.Residuals(shared.data(), nullptr);
  const double scale = f.experiment.segments[0].measured.cwiseAbs().maxCoeff();
  EXPECT_LT((innovations - residuals).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

// The residuals (rows) and the Jacobian [k | nl] of a cost on the blocks
// [shared, local].
bool EvaluateBlocks(const ceres::CostFunction& cost,
                    const std::vector<double*>& blocks,
                    int rows,
                    int k,
                    int nl,
                    Eigen::VectorXd* r,
                    Eigen::MatrixXd* J) {
  using RowMajor =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor Jk(rows, k), Jl(rows, nl);
  double* jacobians[] = {Jk.data(), Jl.data()};
  r->resize(rows);
  if (!cost.Evaluate(blocks.data(), r->data(), jacobians)) return false;
  J->resize(rows, k + nl);
  *J << Jk, Jl;
  return true;
}

// The square-root information form: |c|^2 = |r|^2, R^T R = J^T J and
// R^T c = J^T r against the full whitened rows (whose Jacobian the checks
// above verify). Rounding of sums over 1250 rows: 1e-9 relative.
TEST(CompressedFilterCost, SameGaussNewtonModel) {
  const FilterFixture f = Linear();
  SegmentLayout layout;
  layout.free_states = {0};
  layout.bias_outputs = {2};
  FilterSegmentCost full(&f.shared, &f.experiment.segments[0], layout);
  full.SetWhitening(Whitening(5));
  const CompressedFilterCost compressed(&full);
  std::vector<double> shared = f.Shared(), local = {0.05, 0.0002};
  std::vector<double*> blocks = {shared.data(), local.data()};
  const int m = full.num_residuals(), k = full.num_shared(), nl = layout.size(),
            p = k + nl;
  Eigen::VectorXd r, c;
  Eigen::MatrixXd J, R;
  ASSERT_TRUE(EvaluateBlocks(full, blocks, m, k, nl, &r, &J));
  ASSERT_TRUE(EvaluateBlocks(compressed, blocks, p + 1, k, nl, &c, &R));
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  EXPECT_NEAR(c.squaredNorm(), r.squaredNorm(), 1e-9 * r.squaredNorm());
  EXPECT_LT((R.transpose() * R - JtJ).norm(), 1e-9 * JtJ.norm());
  EXPECT_LT((R.transpose() * c - J.transpose() * r).norm(),
            1e-9 * (J.transpose() * r).norm());
}

// With the concentrated weighting the compressed term's normal matrix is
// J^T J plus the weighting's expected curvature that J^T J lacks
// (filter_cost.cc, AddWeightingCurvature): for each pair of unknowns
//   |r|^2 / (4 ny) [sum_j X_u,jj X_v,jj - tr X_u tr X_v / ny],
// X_u = L^-1 (dB/du) L^-T, B = L L^T; here with dB/du by central
// differences of the filter's B (step 1e-5 of the unknown's scale:
// truncation ~1e-10, rounding of the Riccati solution ~1e-11 relative to B,
// so 1e-6 of the largest entry). The cost and the gradient stay those of the
// full rows (1e-9 as above): the same optimum.
TEST(CompressedFilterCost, ConcentratedModelAddsTheWeightingCurvature) {
  FilterFixture f = Linear();
  f.shared.concentrated = true;
  f.shared.free_measurement_noise = {1, 2, 3, 4};
  SegmentLayout layout;
  layout.free_states = {0};
  layout.bias_outputs = {2};
  FilterSegmentCost full(&f.shared, &f.experiment.segments[0], layout);
  const CompressedFilterCost compressed(&full);
  std::vector<double> shared = f.Shared(), local = {0.05, 0.0002};
  for (int j : f.shared.free_measurement_noise)
    shared.push_back(std::log(f.shared.measurement_variance[j]));
  std::vector<double*> blocks = {shared.data(), local.data()};
  const int m = full.num_residuals(), k = full.num_shared(), nl = layout.size(),
            p = k + nl, ny = 5;
  Eigen::VectorXd r, c;
  Eigen::MatrixXd J, R;
  ASSERT_TRUE(EvaluateBlocks(full, blocks, m, k, nl, &r, &J));
  ASSERT_TRUE(EvaluateBlocks(compressed, blocks, p + 1, k, nl, &c, &R));
  EXPECT_NEAR(c.squaredNorm(), r.squaredNorm(), 1e-9 * r.squaredNorm());
  EXPECT_LT((R.transpose() * c - J.transpose() * r).norm(),
            1e-9 * (J.transpose() * r).norm());
  // The expected curvature from differences of B.
  auto covariance = [&](int u, double h) {
    std::vector<double> s = shared, l = local;
    (u < k ? s[static_cast<size_t>(u)] : l[static_cast<size_t>(u - k)]) += h;
    Eigen::MatrixXd nu;
    FilterDiagnostics d;
    EXPECT_TRUE(full.Innovations(s.data(), l.data(), &nu, &d));
    return d.innovation_covariance;
  };
  const Eigen::MatrixXd B = covariance(0, 0.0);
  const Eigen::MatrixXd L = B.llt().matrixL();
  Eigen::MatrixXd diagonal(ny, p);
  for (int u = 0; u < p; ++u) {
    const double value = u < k ? shared[static_cast<size_t>(u)]
                               : local[static_cast<size_t>(u - k)];
    const double h = 1e-5 * std::max(std::abs(value), 1e-3);
    const Eigen::MatrixXd dB = (covariance(u, h) - covariance(u, -h)) / (2 * h);
    const Eigen::MatrixXd Y = L.triangularView<Eigen::Lower>().solve(dB);
    diagonal.col(u) =
        L.triangularView<Eigen::Lower>().solve(Y.transpose()).diagonal();
  }
  const Eigen::VectorXd trace = diagonal.colwise().sum().transpose();
  const Eigen::MatrixXd expected =
      r.squaredNorm() / (4.0 * ny) *
      (diagonal.transpose() * diagonal - trace * trace.transpose() / ny);
  const Eigen::MatrixXd added = R.transpose() * R - J.transpose() * J;
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 1e-3 * (J.transpose() * J).norm())
      << "the weighting's curvature is not negligible here";
  EXPECT_LT((added - expected).cwiseAbs().maxCoeff(),
            1e-6 * expected.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace flightid
