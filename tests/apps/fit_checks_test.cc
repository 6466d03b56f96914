// `flightid fit` never gives a silent wrong model: the checks of
// flightid/identify/cross_check.h on the closed-loop trap of
// datasets/experiments/closed-loop-unstable (README.md there; the paths of
// the identify API alone are pinned down in
// tests/identify/closed_loop_test.cc).
//
// The airframe is unstable (open-loop roots +0.7321 and -2.7321 1/s, truth
// in datasets/flights/closed-loop-unstable/log.truth.csv), flown under
// feedback, recorded nearly noise-free at 200 Hz. Plain output error from
// handbook start values converges to a stable airframe that is wrong by 8 %
// to 2400 %. The default fit runs the equation-error cross-check, sees that
// the two disagree on stability, runs output error from the equation-error
// estimates too and keeps that path for its lower cost.
//
// Tolerances: 1 % of every derivative and of the unstable root is the
// issue's figure. At the truth the noise alone gives Cramer-Rao bounds of
// 0.003 % to 0.04 %, and the path taken ends 0.18 % from the truth in Zde
// (the equation-error start's 5-point slope bias, which output error does
// not fully remove at this noise level: README there), so 1 % is a margin of
// 5 over what the data allow.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/identify/cross_check.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/stabilized_output_error.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/parameter_table.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

const char kTrap[] =
    "datasets/experiments/closed-loop-unstable/experiment.yaml";
constexpr const char* kDerivatives[] = {"Zw", "Zde", "Mw", "Mq", "Mde"};

std::map<std::string, double> Truth() {
  const io::ParameterTable table = io::ReadParameterTable(testing::SourcePath(
      "datasets/flights/closed-loop-unstable/log.truth.csv"));
  std::map<std::string, double> values;
  for (const io::TableEntry& entry : table.entries())
    values[entry.name] = entry.value;
  return values;
}

// The largest real part of the fitted airframe's eigenvalues, 1/s.
double UnstableRoot(const Experiment& e, const FitSummary& fit) {
  return ModelEigenvalues(e, fit.FittedParameters()).front().real();
}

double TruthRoot(const Experiment& e) {
  ParameterSet truth = e.parameters;
  for (const auto& [name, value] : Truth()) truth.SetValue(name, value);
  return ModelEigenvalues(e, truth).front().real();
}

bool HasWarning(const FitSummary& fit, const std::string& text) {
  for (const std::string& w : fit.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

FitSummary Fit(const Experiment& e,
               MultipleShootingMode shooting,
               bool cross_check) {
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.fit.multiple_shooting = shooting;
  options.fit.cross_check = cross_check;
  return FitExperiment(e, options);
}

// The default `flightid fit`: exit 0, the truth in the printed output and in
// fit.json, the path taken and the disagreement that led to it stated.
TEST(FitChecks, DefaultFitRecoversTheUnstableAirframe) {
  const std::string out = ::testing::TempDir() + "fit_checks_default";
  std::filesystem::remove_all(out);
  std::ostringstream o, e;
  FitCommand command;
  command.experiment = testing::SourcePath(kTrap);
  command.out = out;
  ASSERT_EQ(RunFit(command, o, e), kExitOk) << e.str() << o.str();
  const std::string printed = o.str();
  EXPECT_NE(printed.find("warning: path taken: output error from the "
                         "equation-error estimates"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("disagree on stability"), std::string::npos);
  EXPECT_NE(printed.find("closed loop? in segment 3211"), std::string::npos);

  const FitSummary fit = io::ReadFitFolder(out);
  EXPECT_EQ(fit.termination, FitTermination::kConverged);
  const std::map<std::string, double> truth = Truth();
  for (const char* name : kDerivatives) {
    const EstimatedParameter* p = fit.Find(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_LT(std::abs(p->value / truth.at(name) - 1.0), 0.01) << name;
    // The value printed (6 significant digits) is the one in fit.json.
    char value[32];
    std::snprintf(value, sizeof(value), " %.6g ", p->value);
    EXPECT_NE(printed.find(value), std::string::npos) << name << value;
  }
  const Experiment experiment = LoadExperiment(command.experiment);
  const double root = UnstableRoot(experiment, fit);
  const double truth_root = TruthRoot(experiment);
  EXPECT_NEAR(truth_root, -1.0 + std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(root, truth_root, 0.01 * truth_root);
}

// Plain output error asked for explicitly (multiple shooting never, no
// cross-check): the trap, reproduced, with no warning of the checks.
TEST(FitChecks, PlainOutputErrorAskedForReproducesTheTrap) {
  const Experiment e = LoadExperiment(testing::SourcePath(kTrap));
  const FitSummary s = Fit(e, MultipleShootingMode::kNever, false);
  ASSERT_EQ(s.termination, FitTermination::kConverged) << s.FullReport();
  EXPECT_LT(UnstableRoot(e, s), 0.0) << "a stable airframe";
  EXPECT_GT(std::abs(s.Find("Mw")->value / Truth().at("Mw") - 1.0), 0.08);
  EXPECT_FALSE(HasWarning(s, "disagree"));
  EXPECT_FALSE(HasWarning(s, "path taken"));
}

// Multiple shooting never, the cross-check on: the same wrong model, but
// said: the termination names the failed check, `flightid fit` exits 1 and
// still writes the estimates.
TEST(FitChecks, CheckedPlainOutputErrorIsUnusableAndSaysWhy) {
  const std::string dir = ::testing::TempDir() + "fit_checks_never/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string text = testing::ReadFile(testing::SourcePath(kTrap));
  const std::string base =
      testing::SourcePath("datasets/experiments/closed-loop-unstable/");
  for (const char* relative : {"../../models/", "../../flights/"}) {
    for (size_t at = text.find(relative); at != std::string::npos;
         at = text.find(relative, at + base.size() + 1))
      text.insert(at, base);
  }
  text += "  multiple_shooting: never\n";
  std::ofstream(dir + "experiment.yaml") << text;

  std::ostringstream o, e;
  FitCommand command;
  command.experiment = dir + "experiment.yaml";
  command.out = dir + "out";
  EXPECT_EQ(RunFit(command, o, e), kExitFailure) << e.str() << o.str();
  EXPECT_NE(o.str().find("converged, but NOT TO BE TRUSTED"), std::string::npos)
      << o.str();
  const FitSummary fit = io::ReadFitFolder(dir + "out");
  EXPECT_EQ(fit.termination, FitTermination::kFailedCheck);
  EXPECT_NE(fit.message.find("cross-check contradicts the model's stability"),
            std::string::npos);
  EXPECT_TRUE(HasWarning(fit, "disagree on stability"));
  EXPECT_TRUE(HasWarning(fit, "colored-residual standard error"));
  EXPECT_FALSE(fit.estimates.empty());
}

// Stabilized output error (fit: method: stabilized_output_error) from the
// same handbook start values: the measured w and q fed back with a gain
// twice the equation-error model's unstable root, removed in three stages,
// then plain output error. It reaches the truth (the same optimum as the
// default's path, N/2 ln det R to 6 digits).
TEST(FitChecks, StabilizedOutputErrorRecoversTheUnstableAirframe) {
  Experiment e = LoadExperiment(testing::SourcePath(kTrap));
  e.spec.fit.method = FitMethod::kStabilizedOutputError;
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  const FitSummary s = FitExperiment(e, options);
  ASSERT_EQ(s.termination, FitTermination::kConverged) << s.FullReport();
  EXPECT_EQ(s.method, FitMethod::kStabilizedOutputError);
  EXPECT_TRUE(HasWarning(s,
                         "stabilized output error: the measured states "
                         "fed back with gains 1.46 1/s"))
      << s.FullReport();
  const std::map<std::string, double> truth = Truth();
  for (const char* name : kDerivatives) {
    EXPECT_LT(std::abs(s.Find(name)->value / truth.at(name) - 1.0), 0.01)
        << name;
    EXPECT_EQ(s.Find(name)->start, e.parameters[e.parameters.Find(name)].value)
        << name;
  }
  const double truth_root = TruthRoot(e);
  EXPECT_NEAR(UnstableRoot(e, s), truth_root, 0.01 * truth_root);
  // A state without a channel cannot be fed back: one message naming it.
  Experiment unmeasured = e;
  unmeasured.segments[0].measured_states.col(1).setConstant(std::nan(""));
  const std::string message = testing::MessageOf<InputError>(
      [&] { StabilizedExperiment(unmeasured, 1.0); });
  EXPECT_NE(message.find("state 'q' of segment 3211 has no channel"),
            std::string::npos)
      << message;
}

// Where estimators agree, the checks change nothing: the same estimates to
// the last bit with and without the cross-check, no warning of it. The
// ATTAS short period (real flight data, every state measured, so the
// cross-check runs) and the NT-33A lateral doublets (simulated).
TEST(FitChecks, AgreeingEstimatorsChangeNothing) {
  for (const char* path :
       {"datasets/experiments/nt33a-lateral/experiment.yaml",
        "datasets/experiments/attas-short-period/experiment.yaml"}) {
    Experiment e;
    try {
      e = LoadExperiment(testing::SourcePath(path));
    } catch (const InputError& error) {
      // The ATTAS logs are in ../shared (absent from users' clones).
      GTEST_SKIP() << path << ": " << error.what();
    }
    const FitSummary checked = Fit(e, MultipleShootingMode::kAuto, true);
    const FitSummary plain = Fit(e, MultipleShootingMode::kAuto, false);
    ASSERT_EQ(checked.estimates.size(), plain.estimates.size());
    for (size_t i = 0; i < plain.estimates.size(); ++i) {
      EXPECT_EQ(checked.estimates[i].value, plain.estimates[i].value)
          << path << " " << plain.estimates[i].name;
    }
    EXPECT_EQ(checked.warnings, plain.warnings) << path;
    EXPECT_EQ(checked.termination, FitTermination::kConverged);
  }
}

}  // namespace
}  // namespace flightid::apps
