// Filter error as the last remedy of `flightid fit`'s automatic choice for an
// unstable aircraft (pipeline/fit_pipeline.cc, FilterErrorRemedy; README,
// "The methods"; Jategaonkar 2015, ch. 9: output error, multiple shooting,
// then filter error, sec. 9.4).
//
// The flight (datasets/flights/closed-loop-unstable-process-noise): the
// unstable fighter of datasets/experiments/closed-loop-unstable (open-loop
// roots +0.7321 and -2.7321 1/s) under its control law, with white process
// noise on w and q of intensities F_w = 0.5 m/s^1.5 and F_q = 0.02 rad/s^1.5
// (the filter-error model itself), 20 s at 50 Hz. Flown open loop from the
// measured elevator, every model near the truth leaves the data (the process
// noise's effect grows as e^(0.73 t), 2e6 over the record), so plain output
// error diverges from every start, multiple shooting's 1 s pieces fit but
// take the process noise for measurement noise, and the default fit ends in
// filter error with process noise on both (measured) states.
//
// Tolerances: 3 of each estimate's own Cramer-Rao sigma of the truth, the
// issue's figure for a noisy flight (a 99.7 % interval per estimate for
// Gaussian errors); the truth of the derivatives is the flight's truth table,
// that of F the maneuver's noise sigma times sqrt(dt), as its comment derives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/identify/experiment.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/parameter_table.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/simulate/maneuver_file.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

const char kCase[] =
    "datasets/experiments/closed-loop-unstable-process-noise/experiment.yaml";
constexpr const char* kDerivatives[] = {"Zw", "Zde", "Mw", "Mq", "Mde"};

std::map<std::string, double> Truth() {
  const io::ParameterTable table = io::ReadParameterTable(testing::SourcePath(
      "datasets/flights/closed-loop-unstable-process-noise/log.truth.csv"));
  std::map<std::string, double> values;
  for (const io::TableEntry& entry : table.entries())
    values[entry.name] = entry.value;
  // The process noise: samples of sigma held over each step dt act as white
  // noise of intensity F^2 = sigma^2 dt (the maneuver file's comment).
  const ManeuverSpec m = ReadManeuverFile(testing::SourcePath(
      "datasets/flights/closed-loop-unstable-process-noise/maneuver.yaml"));
  const double dt = 1.0 / m.sample_rate;
  values["F_w"] = m.turbulence.sigma_u * std::sqrt(dt);
  values["F_q"] = m.turbulence.sigma_v * std::sqrt(dt);
  return values;
}

// A model parameter's or a process-noise term's estimate, or null.
const EstimatedParameter* Estimate(const FitSummary& fit,
                                   const std::string& name) {
  for (const EstimatedParameter& p : fit.estimates) {
    if ((p.kind == ParameterKind::kModel || p.kind == ParameterKind::kNoise) &&
        p.name == name)
      return &p;
  }
  return nullptr;
}

bool HasWarning(const FitSummary& fit, const std::string& text) {
  for (const std::string& w : fit.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

// The case's experiment file with `extra` appended to its fit: block (and
// its relative paths made absolute), written to `dir`.
std::string Variant(const std::string& dir,
                    const std::string& fit_lines,
                    const std::string& tail = "") {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string text = testing::ReadFile(testing::SourcePath(kCase));
  const std::string base = testing::SourcePath("datasets/");
  for (size_t at = text.find("../../"); at != std::string::npos;
       at = text.find("../../", at))
    text.replace(at, 6, base);
  const std::string path = dir + "/experiment.yaml";
  std::ofstream(path) << text << fit_lines << tail;
  return path;
}

FitSummary Fit(const std::string& experiment) {
  const Experiment e = LoadExperiment(experiment);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  return FitExperiment(e, options);
}

// The default `flightid fit`: exit 0, filter error in fit.json, the path and
// why in the printed warnings, every derivative and both F within 3 of their
// Cramer-Rao sigma of the truth.
TEST(UnstableFilterError, DefaultFitEndsInFilterErrorAndRecoversTheTruth) {
  const std::string out = ::testing::TempDir() + "unstable_filter_error";
  std::filesystem::remove_all(out);
  std::ostringstream o, e;
  FitCommand command;
  command.experiment = testing::SourcePath(kCase);
  command.out = out;
  ASSERT_EQ(RunFit(command, o, e), kExitOk) << e.str() << o.str();
  const std::string printed = o.str();
  EXPECT_NE(printed.find("warning: path taken: filter error with process "
                         "noise on w, q"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("why filter error was tried: plain output error "
                         "diverges from the multiple-shooting estimates"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("not the multiple-shooting fit"), std::string::npos);

  const FitSummary fit = io::ReadFitFolder(out);
  EXPECT_EQ(fit.method, FitMethod::kFilterError);
  EXPECT_EQ(fit.termination, FitTermination::kConverged);
  const std::map<std::string, double> truth = Truth();
  EXPECT_NEAR(truth.at("F_w"), 0.5, 1e-12);
  for (const char* name : {"Zw", "Zde", "Mw", "Mq", "Mde", "F_w", "F_q"}) {
    const EstimatedParameter* p = Estimate(fit, name);
    ASSERT_NE(p, nullptr) << name;
    ASSERT_GT(p->standard_error, 0) << name;
    EXPECT_LT(std::abs(p->value - truth.at(name)), 3 * p->standard_error)
        << name << " " << p->value << " +- " << p->standard_error;
  }
}

// What it replaced: multiple shooting asked for (`always`, an explicit
// choice the remedy leaves alone) takes the process noise for measurement
// noise and misses the truth by more than 3 of its Cramer-Rao sigma in some
// derivative (the bias of output error in turbulence, issue #17).
TEST(UnstableFilterError, MultipleShootingAskedForIsKeptAndBiased) {
  const FitSummary s = Fit(Variant(::testing::TempDir() + "ufe_always",
                                   "  multiple_shooting: always\n"));
  EXPECT_EQ(s.method, FitMethod::kOutputError);
  EXPECT_FALSE(HasWarning(s, "filter error with process noise"));
  const std::map<std::string, double> truth = Truth();
  double worst = 0;
  for (const char* name : kDerivatives) {
    const EstimatedParameter* p = s.Find(name);
    ASSERT_NE(p, nullptr) << name;
    worst = std::max(worst,
                     std::abs(p->value - truth.at(name)) / p->standard_error);
  }
  EXPECT_GT(worst, 3.0);
}

// Where every automatic method fails (a start model with a root near +4 1/s,
// pieces as long as the record, no equation-error start), the one message
// names what was tried: output error with multiple shooting, then filter
// error, and what to do; `flightid fit` exits 1 and writes nothing.
TEST(UnstableFilterError, EveryMethodFailingIsOneMessage) {
  const std::string dir = ::testing::TempDir() + "ufe_fails";
  const std::string path =
      Variant(dir, "  cross_check: false\n  shooting_interval: 20\n",
              "parameters:\n  Mw: {value: 0.2}\n");
  const std::string message =
      testing::MessageOf<NumericalError>([&] { Fit(path); });
  EXPECT_NE(message.find("no method of the automatic choice for an unstable "
                         "aircraft runs from these start values: output "
                         "error, with multiple shooting"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("then filter error with process noise on every "
                         "state: filter error:"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("start_values: equation_error"), std::string::npos);
  std::ostringstream o, e;
  FitCommand command;
  command.experiment = path;
  command.out = dir + "/out";
  EXPECT_EQ(RunFit(command, o, e), kExitFailure);
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/fit.json"));
}

// A state without a channel: filter error is not tried (the log says why),
// and output error's path ends where it did before, in the multiple-shooting
// fit (a start model with a root near +4 1/s, which runs away, so the path
// needs the remedy; the cross-check is skipped, q having no channel).
TEST(UnstableFilterError, NotTriedWithoutEveryStateMeasured) {
  Experiment e =
      LoadExperiment(Variant(::testing::TempDir() + "ufe_unmeasured", "",
                             "parameters:\n  Mw: {value: 0.2}\n"));
  e.segments[0].measured_states.col(1).setConstant(std::nan(""));
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  const FitSummary s = FitExperiment(e, options);
  EXPECT_EQ(s.method, FitMethod::kOutputError);
  EXPECT_TRUE(HasWarning(s,
                         "plain output error still diverges from its "
                         "estimates"))
      << s.FullReport();
  EXPECT_NE(s.log.find("filter error not tried automatically (plain output "
                       "error diverges from the multiple-shooting estimates"),
            std::string::npos)
      << s.log;
  EXPECT_NE(s.log.find("state 'q' has no channel in segment 3211"),
            std::string::npos)
      << s.log;
}

// The bundled experiments whose output-error path ends usable (every
// output-error case but this one): the remedy does not engage, no filter
// error in the result, its warnings or its log. (That their estimates are
// byte-identical to those before the remedy was checked with the previous
// binary: the branch's report.)
TEST(UnstableFilterError, PathsThatNeedNoFilterErrorAreUntouched) {
  for (const char* path :
       {"datasets/experiments/closed-loop-unstable/experiment.yaml",
        "datasets/experiments/closed-loop-unstable-diverging-start/"
        "experiment.yaml",
        "datasets/experiments/closed-loop-unstable-with-controller/"
        "experiment.yaml",
        "datasets/experiments/nt33a-longitudinal/experiment.yaml",
        "datasets/experiments/nt33a-longitudinal-multisine/experiment.yaml",
        "datasets/experiments/nt33a-multisine-elevator-delay/experiment.yaml",
        "datasets/experiments/nt33a-lateral/experiment.yaml",
        "datasets/experiments/six-dof-turbulence/experiment.yaml",
        "datasets/experiments/attas-short-period/experiment.yaml"}) {
    Experiment e;
    try {
      e = LoadExperiment(testing::SourcePath(path));
    } catch (const InputError& error) {
      // The ATTAS logs are in ../shared (absent from users' clones).
      std::printf("skipped %s: %s\n", path, error.what());
      continue;
    }
    ASSERT_EQ(e.spec.fit.method, FitMethod::kOutputError) << path;
    FitPipelineOptions options;
    options.fit = e.spec.fit;
    const FitSummary s = FitExperiment(e, options);
    EXPECT_EQ(s.method, FitMethod::kOutputError) << path;
    EXPECT_FALSE(HasWarning(s, "filter error with process noise")) << path;
    EXPECT_EQ(s.log.find("filter error"), std::string::npos) << path;
  }
}

}  // namespace
}  // namespace flightid::apps
