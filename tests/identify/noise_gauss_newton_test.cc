// The Gauss-Newton schedule of output error (OutputErrorOptions::schedule,
// lib/flightid/identify/noise_gauss_newton.cc): the same optimum as the
// relaxation schedule, the textbook-hard start of the point-mass model in a
// few iterations through the restarted start phase, bounds and priors, and
// the hand-over to the relaxation where it stops.
#include <gtest/gtest.h>

#include <cmath>

#include "flightid/identify/internal/output_error_core.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "same_fit.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

const char kPointMass[] = "datasets/models/longitudinal_point_mass.yaml";
// The start of issue 20: each coefficient of the point-mass model times
// these factors (CD0 CDV CDa CL0 CLV CLa Cm0 CmV Cma Cmq Cmde), the kind of
// start values output-error textbooks begin from.
const double kHardFactors[] = {0.05, -0.15, 2.9, 1.55,  0.72, 1.67,
                               0.37, -1.36, 0.5, 0.955, 0.69};

// The point-mass flight of tests/identify/nonlinear_model_test.cc: 60 s at
// 10 Hz, elevator and thrust 3-2-1-1, all seven outputs with noise; start
// values factor_i x truth_i (factors null: `scale` x truth).
Experiment PointMass(const double* factors, double scale) {
  testing::SyntheticOptions o;
  o.model_file = kPointMass;
  const ModelDefinition d = io::ReadModelFile(testing::SourcePath(kPointMass));
  for (size_t i = 0; i < d.parameters.size(); ++i) {
    o.truth.push_back(d.parameters[i].value);
    o.start.push_back((factors ? factors[i] : scale) * d.parameters[i].value);
  }
  o.noise_sigma = {0.1, 0.001, 0.001, 0.001, 0.005, 0.05, 0.05};
  o.duration_s = 59.9;
  o.dt = 0.1;
  o.amplitude = 0.02;
  o.input_scale = {1.0, 40000.0};
  o.initial_state = {104.67, 0.05, 0.05, 0.0};
  o.input_offset = {-0.02, 8000.0};
  return testing::MakeSyntheticExperiment(o);
}

// The ATTAS-like short period of output_error_test.cc, two maneuvers, with
// estimated initial states and a bias on alpha per maneuver (Z0 fixed: it
// and the biases are not separable): the per-segment blocks the Gauss-Newton
// step eliminates by their Schur complement.
Experiment ShortPeriodWithLocals() {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  for (double v : o.truth) o.start.push_back(1.2 * v);
  o.noise_sigma = {0.0015, 0.003};
  o.seed = 5;
  o.segments = 2;
  o.estimate_initial_state = true;
  Experiment e = testing::MakeSyntheticExperiment(o);
  e.segments[0].measured.col(0).array() += 0.01;
  for (auto& seg : e.segments) seg.bias_outputs = {0};
  e.parameters[0].free = false;
  e.parameters[0].value = o.truth[0];
  return e;
}

double DetR(const FitSummary& s) { return s.noise_variance.prod(); }

OutputErrorOptions Schedule(NoiseSchedule schedule, double convergence) {
  OutputErrorOptions o;
  o.schedule = schedule;
  o.convergence = convergence;
  return o;
}

// Both schedules stop when det R changes by less than the tolerance
// (relatively). Near the optimum L = (N/2) ln det R is quadratic in the
// unknowns with the information matrix as Hessian, so a change of det R
// below eps leaves L within (N/2) eps of its minimum and each unknown within
// sqrt(N eps) standard errors of the optimum: with eps = 1e-10 and N = 600
// or 1000 samples, 2.5e-4 and 3.2e-4 sigma. The estimates are compared at
// 1e-3 sigma and det R at 1e-9 (twice eps, and rounding). The standard
// errors scale with sqrt(R_j); a move d with d^T M d <= N eps (M the
// information) changes ln c_j by at most 2 |J_j d| / |v_j| <=
// 2 sqrt(d^T M d / N) = 2 sqrt(eps) (Cauchy-Schwarz, A_j / R_j <= M), so the
// information M = sum_j A_j / R_j by a relative 2 sqrt(eps) and each
// standard error by sqrt(eps) = 1e-5 at most, to first order; as much again
// is allowed for the change of the sensitivities A_j along d: 2e-5.
void ExpectSameOptimum(const Experiment& e) {
  const FitSummary gn =
      EstimateOutputError(e, Schedule(NoiseSchedule::kGaussNewton, 1e-10));
  const FitSummary relaxed =
      EstimateOutputError(e, Schedule(NoiseSchedule::kRelaxation, 1e-10));
  ASSERT_TRUE(gn.converged()) << gn.FullReport();
  ASSERT_TRUE(relaxed.converged()) << relaxed.FullReport();
  EXPECT_NE(gn.message.find("Gauss-Newton step"), std::string::npos)
      << gn.message;
  EXPECT_NEAR(DetR(gn) / DetR(relaxed), 1.0, 1e-9);
  ASSERT_EQ(gn.estimates.size(), relaxed.estimates.size());
  for (size_t i = 0; i < gn.estimates.size(); ++i) {
    const auto& a = gn.estimates[i];
    const auto& b = relaxed.estimates[i];
    if (!a.free) continue;
    EXPECT_LT(std::abs(a.value - b.value), 1e-3 * b.standard_error)
        << a.name << " " << a.segment << ": " << a.value << " against "
        << b.value << " +- " << b.standard_error;
    EXPECT_NEAR(a.standard_error / b.standard_error, 1.0, 2e-5) << a.name;
  }
  std::printf(
      "  %d Gauss-Newton iterations against %d solver iterations in "
      "%d relaxations; det R %.10g and %.10g\n",
      gn.solver_iterations, relaxed.solver_iterations, relaxed.relaxations,
      DetR(gn), DetR(relaxed));
}

TEST(GaussNewtonWithNoise, SameOptimumAsTheRelaxation) {
  ExpectSameOptimum(PointMass(nullptr, 1.1));
  ExpectSameOptimum(ShortPeriodWithLocals());
}

// The criterion: the optimum of the relaxation (det R to 6 digits)
// from the hard start in at most 8 iterations, through the restarted phase.
TEST(GaussNewtonWithNoise, HardStartInAFewIterations) {
  const Experiment e = PointMass(kHardFactors, 0.0);
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_EQ(s.method, FitMethod::kOutputError);
  EXPECT_LE(s.solver_iterations, 8) << s.message;
  EXPECT_NE(s.message.find("restarted from the measured states"),
            std::string::npos)
      << s.message;
  const FitSummary relaxed =
      EstimateOutputError(e, Schedule(NoiseSchedule::kRelaxation, 1e-6));
  ASSERT_TRUE(relaxed.converged()) << relaxed.FullReport();
  EXPECT_NEAR(DetR(s) / DetR(relaxed), 1.0, 5e-7);
  std::printf("  hard start: %d iterations (%s); relaxation: %d in %d\n",
              s.solver_iterations, s.message.c_str(), relaxed.solver_iterations,
              relaxed.relaxations);
}

// kAuto: from a start where the whole-record simulation is near-linear along
// the first Gauss-Newton step (10 % off) the schedule declines and the fit is
// the relaxation's, bit for bit (the bundled experiments' published digits
// stay as they are); from the hard start it is the Gauss-Newton schedule's.
TEST(GaussNewtonWithNoise, AutoRelaxesFromNearStarts) {
  const Experiment near = PointMass(nullptr, 1.1);
  const FitSummary automatic = EstimateOutputError(near, OutputErrorOptions());
  OutputErrorOptions relaxation;
  relaxation.schedule = NoiseSchedule::kRelaxation;
  const FitSummary relaxed = EstimateOutputError(near, relaxation);
  ASSERT_TRUE(automatic.converged()) << automatic.FullReport();
  EXPECT_EQ(automatic.message, relaxed.message);
  EXPECT_EQ(automatic.solver_iterations, relaxed.solver_iterations);
  ASSERT_EQ(automatic.estimates.size(), relaxed.estimates.size());
  for (size_t i = 0; i < relaxed.estimates.size(); ++i) {
    EXPECT_EQ(automatic.estimates[i].value, relaxed.estimates[i].value)
        << relaxed.estimates[i].name;
  }
  const FitSummary hard =
      EstimateOutputError(PointMass(kHardFactors, 0.0), OutputErrorOptions());
  EXPECT_NE(hard.message.find("Gauss-Newton step"), std::string::npos)
      << hard.message;
}

// On two threads (the one segment's sensitivities as two half-width
// simulations, the start phase's plain cost beside its restarted trial) the
// hard start takes the same iterations to the same bits.
TEST(GaussNewtonWithNoise, HardStartIsTheSameOnTwoThreads) {
  const Experiment e = PointMass(kHardFactors, 0.0);
  OutputErrorOptions two;
  two.solver.num_threads = 2;
  const FitSummary one = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(one.converged()) << one.FullReport();
  testing::ExpectSameFit(one, EstimateOutputError(e, two));
}

// With multiple shooting off there is no restarted phase (a shooting method);
// plain Gauss-Newton with halved steps still reaches the optimum.
TEST(GaussNewtonWithNoise, NoRestartsWithMultipleShootingOff) {
  const Experiment e = PointMass(kHardFactors, 0.0);
  OutputErrorOptions plain;
  plain.schedule = NoiseSchedule::kGaussNewton;  // kAuto relaxes without them
  plain.multiple_shooting = MultipleShootingMode::kNever;
  const FitSummary s = EstimateOutputError(e, plain);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_EQ(s.message.find("restarted"), std::string::npos) << s.message;
  EXPECT_GE(s.history.front().rejected_steps, 1);  // the full step diverges
  const FitSummary restarted = EstimateOutputError(e, OutputErrorOptions());
  EXPECT_NEAR(DetR(s) / DetR(restarted), 1.0, 5e-7);
}

// An active bound and a tight prior (output_error_test.cc, BoundsAndPriors):
// the held parameter sits on its bound and the prior dominates, as with the
// relaxation.
TEST(GaussNewtonWithNoise, BoundsAndPriors) {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  o.start = o.truth;
  o.noise_sigma = {0.0015, 0.003};
  o.seed = 8;
  o.segments = 2;
  Experiment e = testing::MakeSyntheticExperiment(o);
  e.parameters[6].upper = -2.2;  // Mq: truth -2.006 lies outside
  e.parameters[6].value = -2.5;
  e.parameters[5].prior_mean = o.truth[5];
  e.parameters[5].prior_sigma = 1e-4;
  const FitSummary gn =
      EstimateOutputError(e, Schedule(NoiseSchedule::kGaussNewton, 1e-10));
  const FitSummary relaxed =
      EstimateOutputError(e, Schedule(NoiseSchedule::kRelaxation, 1e-10));
  ASSERT_TRUE(gn.converged()) << gn.FullReport();
  EXPECT_NE(gn.message.find("Gauss-Newton step"), std::string::npos);
  EXPECT_EQ(gn.estimates[6].value, -2.2);
  EXPECT_TRUE(gn.estimates[6].at_bound);
  ASSERT_TRUE(relaxed.converged()) << relaxed.FullReport();
  // Here the relaxation, its Ceres passes stopped by the parameter tolerance
  // against the active bound, ends at a worse likelihood (det R 2.44e-11
  // against 2.34e-11 from seed 8): the Gauss-Newton schedule must do at
  // least as well, to the rounding of det R.
  EXPECT_LE(DetR(gn), DetR(relaxed) * (1 + 1e-9));
  // And its end is an optimum of the relaxation too: restarted there, the
  // relaxation stays within 1e-3 sigma (the tolerance argument of
  // ExpectSameOptimum) and keeps det R.
  ASSERT_EQ(gn.estimates.size(), static_cast<size_t>(e.parameters.size()));
  Experiment again = e;
  for (int i = 0; i < e.parameters.size(); ++i)
    again.parameters[i].value = gn.estimates[static_cast<size_t>(i)].value;
  const FitSummary from_gn =
      EstimateOutputError(again, Schedule(NoiseSchedule::kRelaxation, 1e-10));
  ASSERT_TRUE(from_gn.converged()) << from_gn.FullReport();
  EXPECT_NEAR(DetR(from_gn) / DetR(gn), 1.0, 1e-9);
  for (size_t i = 0; i < gn.estimates.size(); ++i) {
    if (i == 6) continue;  // at the bound: no standard error to compare with
    EXPECT_LT(std::abs(gn.estimates[i].value - from_gn.estimates[i].value),
              1e-3 * from_gn.estimates[i].standard_error)
        << gn.estimates[i].name;
  }
}

// The fit's residuals are the last trial step's (OutputErrorProblem::
// AdoptResiduals), not a simulation after the iteration: they must be those
// of the solution to the bit, and a move of the values must drop them. From
// the hard start, whose last steps are tried with Jets after full steps
// (speculation) and the last one with doubles.
TEST(GaussNewtonWithNoise, ResidualsAreThoseOfTheSolution) {
  const Experiment e = PointMass(kHardFactors, 0.0);
  const OutputErrorOptions options;
  internal::OutputErrorProblem problem(e, e.parameters, options, {});
  const internal::RelaxationResult r =
      internal::GaussNewtonWithNoise(&problem, options);
  ASSERT_EQ(r.termination, FitTermination::kConverged) << r.message;
  auto fresh = [&problem]() {
    std::vector<Eigen::MatrixXd> out;
    for (size_t s = 0; s < problem.costs().size(); ++s) {
      out.push_back(problem.costs()[s]->Residuals(problem.shared().data(),
                                                  problem.local()[s].data()));
    }
    return out;
  };
  const std::vector<Eigen::MatrixXd> adopted = problem.Residuals();
  const std::vector<Eigen::MatrixXd> simulated = fresh();
  ASSERT_EQ(adopted.size(), simulated.size());
  for (size_t s = 0; s < adopted.size(); ++s) {
    ASSERT_EQ(adopted[s].rows(), simulated[s].rows());
    ASSERT_EQ(adopted[s].cols(), simulated[s].cols());
    EXPECT_TRUE((adopted[s].array() == simulated[s].array()).all())
        << "segment " << s << ": largest difference "
        << (adopted[s] - simulated[s]).cwiseAbs().maxCoeff();
  }
  // Moved: the residuals of the new values.
  std::vector<double> moved = problem.shared();
  moved[0] *= 1.5;
  problem.SetValues(moved, problem.local());
  const std::vector<Eigen::MatrixXd> after = problem.Residuals();
  const std::vector<Eigen::MatrixXd> expected = fresh();
  EXPECT_TRUE((after[0].array() == expected[0].array()).all());
  EXPECT_GT((after[0] - adopted[0]).cwiseAbs().maxCoeff(), 0.0);
}

// Stopped by its iteration limit (max_relaxations), the schedule hands over
// to the relaxation from its last iterate, which converges to the optimum.
TEST(GaussNewtonWithNoise, RelaxationContinuesWhereItStops) {
  const Experiment e = PointMass(nullptr, 1.1);
  OutputErrorOptions limited;
  limited.schedule = NoiseSchedule::kGaussNewton;
  limited.max_relaxations = 2;
  const FitSummary s = EstimateOutputError(e, limited);
  EXPECT_NE(s.message.find("relaxation after 2 Gauss-Newton iterations"),
            std::string::npos)
      << s.message;
  ASSERT_EQ(s.history.size(), static_cast<size_t>(s.relaxations));
  const FitSummary full = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(full.converged());
  EXPECT_NEAR(DetR(s) / DetR(full), 1.0, 1e-4) << s.FullReport();
}

}  // namespace
}  // namespace flightid
