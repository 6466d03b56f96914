// flightid init's experiment files (flightid/pipeline/init_pipeline.h): on the
// shared ATTAS logs and on logs with unusual column names, the written
// experiment loads and fits without edits, or names the line to edit; and the
// experiment `flightid simulate` writes fits its log as the bundled one does.
#include "flightid/pipeline/init_pipeline.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/identify/experiment.h"
#include "flightid/io/fit_files.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/simulate/maneuver_file.h"
#include "flightid/simulate/synthetic_log.h"
#include "test_util.h"

namespace flightid {
namespace {

std::string Folder(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "init_" + name + "/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The bundled NT-33A 3-2-1-1 log with another header row, and rows
// [drop_begin, drop_end) of the data left out.
std::string WriteNt33aLog(const std::string& path,
                          const std::string& header,
                          int drop_begin = 0,
                          int drop_end = 0) {
  std::ifstream in(
      testing::SourcePath("datasets/flights/nt33a-longitudinal-3211/log.csv"));
  std::string line;
  std::getline(in, line);
  std::ofstream out(path);
  out << header << "\n";
  for (int row = 0; std::getline(in, line); ++row) {
    if (row < drop_begin || row >= drop_end) out << line << "\n";
  }
  return path;
}

FitSummary Fit(const std::string& experiment) {
  const Experiment e = LoadExperiment(experiment);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.threads = 1;
  return FitExperiment(e, options);
}

InitSummary InitAndWrite(InitOptions options) {
  const InitSummary s = InitExperiment(options);
  std::ofstream(options.experiment) << s.yaml;
  return s;
}

const ChannelGuess* Guess(const InitSummary& s, const std::string& name) {
  for (const auto& g : s.channels) {
    if (g.model_name == name) return &g;
  }
  return nullptr;
}

// The line `number` (1-based) of `text`.
std::string LineOf(const std::string& text, int number) {
  std::istringstream in(text);
  std::string line;
  for (int i = 0; i < number && std::getline(in, line); ++i) {
  }
  return line;
}

// The two estimates of each free model parameter of `a` agree within `k`
// standard errors of `b`.
void ExpectWithinSigma(const FitSummary& a, const FitSummary& b, double k) {
  int compared = 0;
  for (const auto& e : b.estimates) {
    if (e.kind != ParameterKind::kModel || !e.free) continue;
    const EstimatedParameter* other = a.Find(e.name);
    ASSERT_NE(other, nullptr) << e.name;
    EXPECT_LE(std::abs(other->value - e.value), k * e.standard_error)
        << e.name << ": " << other->value << " against " << e.value << " +- "
        << e.standard_error;
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

TEST(InitPipeline, AttasLogsFitWithoutEdits) {
  const std::string elv1 =
      testing::SharedPath("flight-data/attas-short-period/attas_elv1.csv");
  if (!std::filesystem::exists(elv1)) {
    GTEST_SKIP() << "../shared/flight-data/attas-short-period is absent (it "
                    "is not part of a user's clone); the test runs on "
                    "developer and CI machines";
  }
  const std::string dir = Folder("attas");
  InitOptions options;
  options.logs = {elv1, testing::SharedPath(
                            "flight-data/attas-short-period/attas_elv2.csv")};
  options.model = testing::SourcePath("datasets/models/short_period_bias.yaml");
  options.experiment = dir + "attas.experiment.yaml";
  const InitSummary s = InitAndWrite(options);
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.next.empty()) << s.next.front();
  EXPECT_EQ(s.time_column, "time_s");
  EXPECT_EQ(s.segments, 2);
  ASSERT_NE(Guess(s, "de"), nullptr);
  EXPECT_EQ(Guess(s, "de")->column, "elevator_rad");
  EXPECT_EQ(Guess(s, "alpha")->column, "alpha_rad");
  EXPECT_EQ(Guess(s, "q")->column, "q_radps");
  EXPECT_NE(s.yaml.find("initial_state: first_sample"), std::string::npos);
  const FitSummary fit = Fit(options.experiment);
  EXPECT_TRUE(fit.converged()) << fit.message;
  // The bundled ATTAS experiment fits the same samples; it starts the second
  // maneuver from the first maneuver's first sample (as the book does, see
  // its README), init from its own. The estimates move by a fraction of a
  // standard error for that (0.1 to 0.6 sigma when this test was written).
  const FitSummary reference = Fit(testing::SourcePath(
      "datasets/experiments/attas-short-period/experiment.yaml"));
  ExpectWithinSigma(fit, reference, 1.0);
}

// Spaces, brackets, parentheses, a comma in a quoted name, units in the
// header; the pitch rate named as a word of its column.
TEST(InitPipeline, UnusualColumnNamesFitWithoutEdits) {
  const std::string dir = Folder("names");
  InitOptions options;
  options.logs = {
      WriteNt33aLog(dir + "flight log.csv",
                    "Time [s],Elevator [deg],u (m/s),AoA (deg),\"Pitch rate, q "
                    "[deg/s]\",Pitch Angle [deg],a_z [m/s^2]")};
  options.model =
      testing::SourcePath("datasets/models/nt33a_longitudinal_body.yaml");
  options.experiment = dir + "flight log.experiment.yaml";
  const InitSummary s = InitAndWrite(options);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.time_column, "Time [s]");
  const std::pair<const char*, const char*> expected[] = {
      {"de", "Elevator [deg]"},       {"u", "u (m/s)"},
      {"alpha", "AoA (deg)"},         {"q", "Pitch rate, q [deg/s]"},
      {"theta", "Pitch Angle [deg]"}, {"az", "a_z [m/s^2]"}};
  for (const auto& [name, column] : expected) {
    ASSERT_NE(Guess(s, name), nullptr) << name;
    EXPECT_EQ(Guess(s, name)->column, column);
  }
  EXPECT_EQ(Guess(s, "de")->unit, "deg");
  EXPECT_EQ(Guess(s, "u")->unit, "");  // m/s is SI
  // w is not recorded: the one thing left, with its line.
  ASSERT_EQ(s.next.size(), 1u);
  const int line = std::stoi(s.next[0].substr(5));
  EXPECT_NE(s.next[0].find("state w has no column"), std::string::npos);
  EXPECT_EQ(LineOf(s.yaml, line).rfind("  # w: <column>", 0), 0u);
  EXPECT_NE(s.yaml.find("initial_state: estimate"), std::string::npos);
  const FitSummary fit = Fit(options.experiment);
  EXPECT_TRUE(fit.converged()) << fit.message;
  // The bundled experiment fits the same samples from the given zero initial
  // state; init estimates the initial state (w is not measured). The
  // estimates agree within a standard error (Xde moved most, 0.36 sigma, when
  // this test was written).
  const FitSummary reference = Fit(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  ExpectWithinSigma(fit, reference, 1.0);
}

TEST(InitPipeline, GapsInTimeMakeSegments) {
  const std::string dir = Folder("gaps");
  InitOptions options;
  // Rows 600..609 (0.4 s) left out of the log's 1501.
  options.logs = {WriteNt33aLog(
      dir + "gap.csv",
      "time_s,elevator_deg,u_mps,alpha_deg,q_dps,theta_deg,az_mps2", 600, 610)};
  options.model =
      testing::SourcePath("datasets/models/nt33a_longitudinal_body.yaml");
  options.experiment = dir + "gap.experiment.yaml";
  const InitSummary s = InitAndWrite(options);
  EXPECT_EQ(s.segments, 2);
  EXPECT_NE(s.yaml.find("{name: gap_1, file: gap.csv, window: [0, 23.96]}"),
            std::string::npos)
      << s.yaml;
  EXPECT_NE(s.yaml.find("{name: gap_2, file: gap.csv, window: [24.4, 60]}"),
            std::string::npos)
      << s.yaml;
  const Experiment e = LoadExperiment(options.experiment);
  ASSERT_EQ(e.segments.size(), 2u);
  EXPECT_EQ(e.segments[0].samples(), 600);
  EXPECT_EQ(e.segments[1].samples(), 1501 - 610);
}

TEST(InitPipeline, AnInputWithoutAColumnNamesTheLineToEdit) {
  const std::string dir = Folder("no_input");
  InitOptions options;
  options.logs = {WriteNt33aLog(
      dir + "log.csv", "time_s,stick,u_mps,alpha_deg,q_dps,theta_deg,az_mps2")};
  options.model =
      testing::SourcePath("datasets/models/nt33a_longitudinal_body.yaml");
  options.experiment = dir + "log.experiment.yaml";
  const InitSummary s = InitExperiment(options);
  EXPECT_FALSE(s.complete);
  ASSERT_FALSE(s.next.empty());
  EXPECT_NE(s.next[0].find("input de (rad) has no column"), std::string::npos)
      << s.next[0];
  const int line = std::stoi(s.next[0].substr(5));
  EXPECT_EQ(LineOf(s.yaml, line).rfind("  # de: <column>", 0), 0u);
  // An unknown name with the suffix _deg is not an elevator: nothing guessed.
  EXPECT_EQ(Guess(s, "de"), nullptr);
}

TEST(InitPipeline, UnitsOfAnotherDimensionAreNotTakenAndBareDegreesAreNamed) {
  const std::string dir = Folder("units");
  InitOptions options;
  options.logs = {WriteNt33aLog(
      dir + "log.csv",
      "time,de_deg,u_mps,alpha [m/s],q_dps,theta,az_mps2")};  // theta in deg
  options.model =
      testing::SourcePath("datasets/models/nt33a_longitudinal_body.yaml");
  options.experiment = dir + "log.experiment.yaml";
  const InitSummary s = InitExperiment(options);
  EXPECT_EQ(Guess(s, "alpha"), nullptr);
  EXPECT_NE(s.yaml.find("# not taken: 'alpha [m/s]' (m/s) for alpha (rad)"),
            std::string::npos);
  ASSERT_NE(Guess(s, "theta"), nullptr);
  // The 3-2-1-1's pitch attitude reaches 7.6 deg: more than 2 pi, so not rad.
  EXPECT_NE(Guess(s, "theta")->why.find("degrees? then add unit: deg"),
            std::string::npos)
      << Guess(s, "theta")->why;
}

// `flightid simulate` writes the experiment of its log: the bundled 3-2-1-1
// flown again with its seed fits to the bundled experiment's estimates, bit
// for bit (same samples, same channel map).
TEST(InitPipeline, TheExperimentOfASimulatedLogFitsLikeTheBundledOne) {
  const std::string dir = Folder("simulate");
  const ManeuverSpec maneuver = ReadManeuverFile(testing::SourcePath(
      "datasets/flights/nt33a-longitudinal-3211/maneuver.yaml"));
  const std::string log = dir + "log.csv";
  std::ofstream(log) << SyntheticLogCsv(GenerateSyntheticLog(maneuver, 2026));
  const std::string experiment = ExperimentPathForLog(log);
  EXPECT_EQ(experiment, dir + "log.experiment.yaml");
  std::ofstream(experiment) << ExperimentForManeuver(maneuver, log, experiment);
  const FitSummary fit = Fit(experiment);
  const FitSummary reference = Fit(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  ASSERT_EQ(fit.estimates.size(), reference.estimates.size());
  for (size_t i = 0; i < fit.estimates.size(); ++i) {
    EXPECT_EQ(fit.estimates[i].value, reference.estimates[i].value)
        << fit.estimates[i].name;
    EXPECT_EQ(fit.estimates[i].standard_error,
              reference.estimates[i].standard_error);
  }
}

TEST(InitPipeline, BadInputIsAnInputError) {
  InitOptions options;
  EXPECT_THROW(InitExperiment(options), InputError);
  options.logs = {"/nonexistent/log.csv"};
  options.model = testing::SourcePath("datasets/models/short_period_bias.yaml");
  EXPECT_THROW(InitExperiment(options), InputError);
}

}  // namespace
}  // namespace flightid
