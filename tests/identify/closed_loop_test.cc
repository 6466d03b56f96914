// An unstable aircraft flown in closed loop: the trap of
// datasets/experiments/closed-loop-unstable (README.md there).
//
// The airframe (datasets/aircraft/rss-fighter) has Ma = U0 Mw = +3 1/s^2:
// open-loop short-period roots +0.7321 and -2.7321 1/s. It flies a pilot
// 3-2-1-1 under an alpha and pitch-rate feedback law with an actuator
// (datasets/models/closed_loop_short_period.yaml; closed-loop poles -1.879 +-
// 1.710j and -18.44 1/s), recorded nearly noise-free at 200 Hz
// (datasets/flights/closed-loop-unstable). Fitting the bare airframe to the
// measured elevator from handbook start values of a stable fighter, plain
// output error converges, with a usable solution and no warning, to a stable
// airframe whose Zw, Mw, Mq, Zde, Mde are wrong by 8 % to 2400 %. The start
// model never runs away from the data, so the automatic switch to multiple
// shooting (MultipleShootingMode::kAuto) does not engage.
//
// These tests pin down each estimator of the identify API on the same data:
// plain output error (the trap), equation error, multiple shooting, output
// error from equation-error start values, a start model that runs away, and
// the model with the control law in it. What `flightid fit` does by default
// (the equation-error cross-check and the path it takes) is tested in
// tests/apps/fit_checks_test.cc.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/identify/equation_error.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/models/compiled_model.h"
#include "flightid/models/linearize.h"
#include "test_util.h"

namespace flightid {
namespace {

// The airframe driven by the measured elevator, handbook start values.
const char kTrap[] =
    "datasets/experiments/closed-loop-unstable/experiment.yaml";
// The same, from start values 30 % above the truth: an unstable start model.
const char kDivergingStart[] =
    "datasets/experiments/closed-loop-unstable-diverging-start/"
    "experiment.yaml";
// The control law in the model, the pilot input measured.
const char kWithController[] =
    "datasets/experiments/closed-loop-unstable-with-controller/"
    "experiment.yaml";

// The derivatives every experiment here estimates.
constexpr const char* kDerivatives[] = {"Zw", "Zde", "Mw", "Mq", "Mde"};

// The flight's truth table as `flightid simulate` wrote it (SI, by name).
const std::map<std::string, double>& Truth() {
  static const std::map<std::string, double> truth = [] {
    const io::ParameterTable table = io::ReadParameterTable(testing::SourcePath(
        "datasets/flights/closed-loop-unstable/log.truth.csv"));
    std::map<std::string, double> values;
    for (const io::TableEntry& entry : table.entries())
      values[entry.name] = entry.value;
    return values;
  }();
  return truth;
}

// The model parameters of a summary (estimated or fixed), by name.
std::map<std::string, double> Estimates(const FitSummary& summary) {
  std::map<std::string, double> values;
  for (const EstimatedParameter& p : summary.estimates)
    if (p.kind == ParameterKind::kModel) values[p.name] = p.value;
  return values;
}

double RelativeError(const std::map<std::string, double>& values,
                     const std::string& name) {
  return values.at(name) / Truth().at(name) - 1.0;
}

// The eigenvalues of the bare airframe's short period (open loop, no
// controller, no actuator) for these derivative values: the linearization of
// rss_short_period_airframe.yaml, whose equations every model of the case
// shares (rss_short_period_dynamics.yaml). Sorted by decreasing real part.
std::vector<std::complex<double>> OpenLoopEigenvalues(
    const std::map<std::string, double>& values) {
  const CompiledModel airframe(io::ReadModelFile(
      testing::SourcePath("datasets/models/rss_short_period_airframe.yaml")));
  std::vector<double> parameters;
  for (const ParameterDeclaration& p : airframe.definition().parameters)
    parameters.push_back(values.at(p.name));
  const StateSpaceModel linear = LinearizeModel(airframe, parameters);
  const Eigen::VectorXcd lambda =
      Eigen::EigenSolver<Eigen::MatrixXd>(linear.A).eigenvalues();
  std::vector<std::complex<double>> sorted(lambda.data(),
                                           lambda.data() + lambda.size());
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.real() > b.real(); });
  return sorted;
}

double LargestRealPart(const std::map<std::string, double>& values) {
  return OpenLoopEigenvalues(values).front().real();
}

// The experiment's own options with the automatic switch to multiple shooting
// off: plain output error and no other remedy.
OutputErrorOptions PlainOutputError(const Experiment& experiment) {
  OutputErrorOptions options =
      OutputErrorOptions::From(experiment.spec.fit, experiment);
  options.multiple_shooting = MultipleShootingMode::kNever;
  return options;
}

// The experiment with its start values replaced by `values` (the same
// compiled model).
Experiment StartingFrom(const Experiment& experiment,
                        const std::map<std::string, double>& values) {
  Experiment started = experiment;
  for (int i = 0; i < started.parameters.size(); ++i)
    started.parameters[i].value = values.at(started.parameters[i].name);
  return started;
}

void PrintAgainstTruth(const char* what, const FitSummary& summary) {
  const std::map<std::string, double> values = Estimates(summary);
  std::printf("  %s (%zu warnings)\n", what, summary.warnings.size());
  for (const char* name : kDerivatives) {
    std::printf("    %-4s truth %-9.6g estimate %-11.6g %+9.2f %%\n", name,
                Truth().at(name), values.at(name),
                100.0 * RelativeError(values, name));
  }
  for (const std::complex<double>& lambda : OpenLoopEigenvalues(values))
    std::printf("    open-loop eigenvalue %+.5f %+.5fj 1/s\n", lambda.real(),
                lambda.imag());
}

TEST(ClosedLoopUnstable, TruthIsAnUnstableAirframe) {
  const std::vector<std::complex<double>> lambda = OpenLoopEigenvalues(Truth());
  // A = [Zw U0; Mw Mq] = [-1 150; 0.02 -1]: lambda = -1 +- sqrt(3).
  EXPECT_NEAR(lambda[0].real(), -1.0 + std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(lambda[1].real(), -1.0 - std::sqrt(3.0), 1e-12);
  EXPECT_EQ(lambda[0].imag(), 0.0);
}

// The trap. Tolerances: at the truth, output error on these data is within
// 0.2 % of every derivative (the tests below; the noise alone gives Cramer-Rao
// bounds of 0.003 % to 0.04 %), so an error above 8 % (the lower
// figure) in Zw, Mw or Mq cannot be noise. Here Zw is +112 %, Mw -57 %,
// Mq -8 %, Zde has the wrong sign, and the open-loop roots are -0.24 and
// -2.80 1/s against +0.73 and -2.73.
TEST(ClosedLoopUnstable, PlainOutputErrorConvergesToAStableWrongAirframe) {
  const Experiment experiment = LoadExperiment(testing::SourcePath(kTrap));
  const FitSummary s =
      EstimateOutputError(experiment, PlainOutputError(experiment));
  PrintAgainstTruth("plain output error from handbook start values", s);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_TRUE(s.IsSolutionUsable()) << s.FullReport();
  const std::map<std::string, double> values = Estimates(s);
  for (const std::complex<double>& lambda : OpenLoopEigenvalues(values))
    EXPECT_LT(lambda.real(), 0.0) << "the estimated airframe is stable";
  double largest_error = 0.0;
  for (const char* name : {"Zw", "Mw", "Mq"})
    largest_error =
        std::max(largest_error, std::abs(RelativeError(values, name)));
  EXPECT_GT(largest_error, 0.08);
}

// Equation error regresses the numerical derivatives of the measured w and q
// on the measured w, q and de, so the instability costs it nothing. Its error
// is not the noise (0.001 in each channel's unit: over noise seeds 1 to 5 Zde
// moves between -0.35 and -0.52 %, the others by less than 0.05 %) but the
// bias of the 5-point slope, 0.57 (w dt)^2 of the third derivative, which the
// closed loop amplifies because de is nearly a linear combination of w and q.
// At 200 Hz Zde is -0.37 %, Mw -0.33 %, Mq -0.24 %, the unstable root -0.24 %.
// At 100 Hz Zde is -1.9 % and the root -0.87 %, and at 50 Hz Zde is -7.0 % and
// the root -3.2 %. 1 % holds the 200 Hz values with a margin of 2.
TEST(ClosedLoopUnstable, EquationErrorRecoversTheTruthAndTheUnstableRoot) {
  const Experiment experiment = LoadExperiment(testing::SourcePath(kTrap));
  const FitSummary s = EstimateEquationError(experiment);
  PrintAgainstTruth("equation error", s);
  const std::map<std::string, double> values = Estimates(s);
  for (const char* name : kDerivatives)
    EXPECT_LT(std::abs(RelativeError(values, name)), 0.01) << name;
  const double truth_root = LargestRealPart(Truth());
  EXPECT_NEAR(LargestRealPart(values), truth_root, 0.01 * truth_root);
}

// Multiple shooting (15 pieces of 1 s) from the same handbook start values
// reaches the truth: no piece is long enough for the instability to matter.
TEST(ClosedLoopUnstable, MultipleShootingRecoversTheTruth) {
  const Experiment experiment = LoadExperiment(testing::SourcePath(kTrap));
  OutputErrorOptions options = PlainOutputError(experiment);
  options.multiple_shooting = MultipleShootingMode::kAlways;
  const FitSummary s = EstimateOutputError(experiment, options);
  PrintAgainstTruth("multiple shooting from handbook start values", s);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  const std::map<std::string, double> values = Estimates(s);
  for (const char* name : kDerivatives)
    EXPECT_LT(std::abs(RelativeError(values, name)), 0.01) << name;
  EXPECT_GT(LargestRealPart(values), 0.0);
}

// From the equation-error estimates (within 0.4 % of the truth) the airframe
// is unstable, and flown by the measured elevator for 15 s it leaves the
// data by more than 10 times their range: plain output error refuses to
// start. The automatic switch then goes through multiple shooting and back to
// plain output error, and reaches the truth: `start_values: equation_error`
// rescues the fit only through that switch.
TEST(ClosedLoopUnstable, EquationErrorStartValuesNeedTheSwitch) {
  const Experiment experiment = LoadExperiment(testing::SourcePath(kTrap));
  const Experiment seeded =
      StartingFrom(experiment, Estimates(EstimateEquationError(experiment)));
  const std::string message = testing::MessageOf<NumericalError>(
      [&] { EstimateOutputError(seeded, PlainOutputError(seeded)); });
  EXPECT_NE(message.find("the simulation with the start values diverges"),
            std::string::npos)
      << message;
  const FitSummary s = EstimateOutputError(
      seeded, OutputErrorOptions::From(seeded.spec.fit, seeded));
  PrintAgainstTruth("output error from equation-error start values", s);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  const std::map<std::string, double> values = Estimates(s);
  for (const char* name : kDerivatives)
    EXPECT_LT(std::abs(RelativeError(values, name)), 0.01) << name;
}

// Start values that know the airframe is unstable (30 % above the truth):
// the start model, flown by the measured elevator without the feedback, runs
// away (at t = 10.4 s it is 10 times the data's range off). Plain output
// error throws; the automatic switch to multiple shooting reaches the truth.
TEST(ClosedLoopUnstable, DivergingStartModel) {
  const Experiment experiment =
      LoadExperiment(testing::SourcePath(kDivergingStart));
  EXPECT_GT(LargestRealPart(Estimates(EstimateEquationError(experiment))), 0);
  const std::string message = testing::MessageOf<NumericalError>(
      [&] { EstimateOutputError(experiment, PlainOutputError(experiment)); });
  EXPECT_NE(message.find("the simulation with the start values diverges"),
            std::string::npos)
      << message;
  const FitSummary s = EstimateOutputError(
      experiment, OutputErrorOptions::From(experiment.spec.fit, experiment));
  PrintAgainstTruth("output error, automatic switch, unstable start", s);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  const std::map<std::string, double> values = Estimates(s);
  for (const char* name : kDerivatives)
    EXPECT_LT(std::abs(RelativeError(values, name)), 0.01) << name;
}

// With the control law in the model and the pilot input measured, the
// simulation is the stable closed loop for every parameter set on the way,
// and plain output error goes from the same handbook start values to the
// truth (within 0.2 %: Zde -0.16 %, 1.2 colored-residual sigma).
TEST(ClosedLoopUnstable, ControllerInTheModelAvoidsTheTrap) {
  const Experiment experiment =
      LoadExperiment(testing::SourcePath(kWithController));
  const FitSummary s =
      EstimateOutputError(experiment, PlainOutputError(experiment));
  PrintAgainstTruth("plain output error, control law in the model", s);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  const std::map<std::string, double> values = Estimates(s);
  for (const char* name : kDerivatives)
    EXPECT_LT(std::abs(RelativeError(values, name)), 0.01) << name;
  const double truth_root = LargestRealPart(Truth());
  EXPECT_NEAR(LargestRealPart(values), truth_root, 0.01 * truth_root);
}

}  // namespace
}  // namespace flightid
