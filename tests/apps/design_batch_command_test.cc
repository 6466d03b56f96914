// `flightid design` and `flightid batch` in C++ (apps/commands.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "command.h"
#include "command_runner.h"
#include "commands.h"
#include "flightid/core/format.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/flight_log.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

namespace fs = std::filesystem;
using flightid::testing::SourcePath;
using testing::FreshFolder;
using testing::IsOneLine;
using testing::Ran;
using testing::RunCommand;

// Three multisines on interleaved harmonics of 1/T (Morelli 2003): over one
// period T their sample inner products vanish and so do their means (no
// harmonic 0), exactly in arithmetic; the CSV's 9 significant digits leave
// about 1e-8 of the signals' energy, so the test allows 1e-6. Each peak is
// within the 2 deg limit (to the CSV's rounding).
TEST(DesignCommand, WritesOrthogonalMultisinesWithinTheLimit) {
  const std::string dir = FreshFolder("design_cmd");
  DesignCommand d;
  d.inputs = "de,da,dr";
  d.band = "0.1,2";
  d.period = 20;
  d.sample_rate = 50;
  d.limit = 2;
  d.signals = dir + "/design.csv";
  const Ran r = RunCommand(RunDesign, d);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const io::FlightLog log = io::ReadFlightLog(d.signals);
  ASSERT_EQ(log.columns,
            (std::vector<std::string>{"time_s", "de_deg", "da_deg", "dr_deg"}));
  ASSERT_EQ(log.rows(), 1001u);  // 20 s at 50 Hz, both ends
  const Eigen::Index n = 1000;   // one period: the last sample is the first
  Eigen::MatrixXd u(n, 3);
  for (int j = 0; j < 3; ++j) {
    for (Eigen::Index k = 0; k < n; ++k)
      u(k, j) = log.data[static_cast<size_t>(j + 1)][static_cast<size_t>(k)];
    EXPECT_LE(u.col(j).cwiseAbs().maxCoeff(), 2.0 + 1e-8) << log.columns[j + 1];
    EXPECT_LE(std::abs(u.col(j).mean()), 1e-6 * u.col(j).norm() / std::sqrt(n));
  }
  const Eigen::MatrixXd gram = u.transpose() * u;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      EXPECT_LE(std::abs(gram(i, j)), 1e-6 * std::sqrt(gram(i, i) * gram(j, j)))
          << log.columns[i + 1] << " . " << log.columns[j + 1];
}

TEST(DesignCommand, BadFlagsAreOneMessageAndWriteNothing) {
  const std::string dir = FreshFolder("design_cmd_bad");
  DesignCommand d;
  d.inputs = "de";
  d.band = "2,0.1";
  d.signals = dir + "/design.csv";
  const Ran r = RunCommand(RunDesign, d);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(IsOneLine(r.err)) << r.err;
  EXPECT_EQ(r.err,
            "flightid design: the band 2,0.1 Hz needs 0 < f0 < f1: give the "
            "band as f0,f1\n");
  EXPECT_TRUE(fs::is_empty(dir));
}

// A manifest of a good and a broken row: the good row is fitted (its
// summary lines are its fit.json's estimates), the broken one named, the
// exit code 1; run again, the done row is skipped and the summary still
// holds it.
TEST(BatchCommand, FitsEveryRowReportsTheFailedOneAndResumes) {
  const std::string dir = FreshFolder("batch_cmd");
  const std::string manifest = dir + "/m.csv";
  std::ofstream(manifest)
      << "experiment,out\n"
      << SourcePath("datasets/experiments/nt33a-lateral/experiment.yaml")
      << ",lat\n"
      << dir << "/missing.yaml,bad\n";
  BatchCommand b;
  b.manifest = manifest;
  b.jobs = 2;
  const Ran r = RunCommand(RunBatch, b);
  EXPECT_EQ(r.code, kExitFailure) << r.err;
  EXPECT_NE(r.out.find("2 rows (shard 0/1), 1 failed"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("missing.yaml: cannot open experiment file"),
            std::string::npos)
      << r.out;
  // Rows resolve against the manifest's folder.
  const FitSummary fit = io::ReadFitJson(dir + "/lat");
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  const std::string text = flightid::testing::ReadFile(dir + "/m.summary.csv");
  for (const auto& e : fit.estimates) {
    if (e.kind != ParameterKind::kModel || !e.free) continue;
    const std::string key = ",yes," + e.name + ",parameter,,";
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << e.name;
    const double value = std::stod(text.substr(at + key.size()));
    // The summary's 12 significant digits (io/fit_files.h).
    EXPECT_NEAR(value, e.value, 1e-11 * std::abs(e.value)) << e.name;
  }
  const Ran again = RunCommand(RunBatch, b);
  EXPECT_EQ(again.code, kExitFailure);
  EXPECT_NE(again.out.find("lat: skipped"), std::string::npos) << again.out;
  EXPECT_EQ(flightid::testing::ReadFile(dir + "/m.summary.csv"), text);
}

// The calling thread runs one job and the others run on threads of their
// own: one, two or more jobs than cores, every row is fit once, and the
// summary table is the same.
TEST(BatchCommand, AnyNumberOfJobsFitsEachRowOnce) {
  std::string table;
  for (int jobs : {1, 2, 5}) {
    const std::string dir = FreshFolder("batch_jobs_" + std::to_string(jobs));
    const std::string manifest = dir + "/m.csv";
    std::ofstream out(manifest);
    out << "experiment,out\n";
    for (int i = 0; i < 4; ++i) {
      out << SourcePath("datasets/experiments/nt33a-lateral/experiment.yaml")
          << ",fit" << i << "\n";
    }
    out.close();
    BatchCommand b;
    b.manifest = manifest;
    b.jobs = jobs;
    const Ran r = RunCommand(RunBatch, b);
    EXPECT_EQ(r.code, kExitOk) << r.err;
    EXPECT_NE(r.out.find("4 rows (shard 0/1), 0 failed"), std::string::npos)
        << r.out;
    for (int i = 0; i < 4; ++i)
      EXPECT_TRUE(fs::exists(dir + "/fit" + std::to_string(i) + "/fit.json"));
    // The table without the folders' names, which differ by jobs.
    std::string text = flightid::testing::ReadFile(dir + "/m.summary.csv");
    for (size_t at; (at = text.find(dir)) != std::string::npos;)
      text.erase(at, dir.size());
    if (jobs == 1) table = text;
    EXPECT_EQ(text, table) << jobs << " jobs";
  }
}

// An experiment with shift: estimate (the bundled elevator-delay one): its
// estimated shift is a column of the table, with its standard error, and a
// line of the summary, like the model parameters.
TEST(BatchCommand, EstimatedTimeShiftsAreInTheTableAndTheSummary) {
  const std::string dir = FreshFolder("batch_shift");
  std::ofstream(dir + "/m.csv")
      << "experiment,out\n"
      << SourcePath(
             "datasets/experiments/nt33a-multisine-elevator-delay/"
             "experiment.yaml")
      << ",delay\n";
  BatchCommand b;
  b.manifest = dir + "/m.csv";
  b.jobs = 1;
  const Ran r = RunCommand(RunBatch, b);
  EXPECT_EQ(r.code, kExitOk) << r.err;
  const FitSummary fit = io::ReadFitJson(dir + "/delay");
  const EstimatedParameter* shift = nullptr;
  for (const auto& e : fit.estimates) {
    if (e.kind == ParameterKind::kShift && e.name == "shift_de") shift = &e;
  }
  ASSERT_NE(shift, nullptr);
  EXPECT_NE(r.out.find("shift_de (s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(FormatNumber("%.5g", shift->value) + " (" +
                       FormatNumber("%.2g", shift->standard_error) + ")"),
            std::string::npos)
      << r.out;
  EXPECT_NE(flightid::testing::ReadFile(dir + "/m.summary.csv")
                .find(",yes,shift_de,shift,,"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid::apps
