// `flightid validate`, `flightid report` and `flightid predict` on a fit's
// folder, in C++ (apps/commands.h): what they write, and that they work on a
// folder moved away from where the fit wrote it, from any working directory
// (fit.json names its files relative to its folder and records the folder it
// was written in: io/fit_files.h).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "command.h"
#include "command_runner.h"
#include "commands.h"
#include "flightid/io/fit_files.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

namespace fs = std::filesystem;
using testing::FreshFolder;
using testing::IsOneLine;
using testing::Ran;
using testing::RunCommand;

const char* kLateral = "datasets/experiments/nt33a-lateral/experiment.yaml";
const char* kReference = "datasets/aircraft/nt33a/derivatives.csv";

// The bundled lateral doublets fitted into `folder` (20 ms).
void FitLateral(const std::string& folder) {
  FitCommand fit;
  fit.experiment = flightid::testing::SourcePath(kLateral);
  fit.out = folder;
  fit.quiet = true;
  const Ran r = RunCommand(RunFit, fit);
  ASSERT_EQ(r.code, kExitOk) << r.err;
}

TEST(ValidateCommand, PassesTheLateralFitAgainstTheNt33aTable) {
  const std::string dir = FreshFolder("validate_ok") + "/lat";
  FitLateral(dir);
  const Ran r = RunCommand(
      RunValidate,
      ValidateCommand{dir, flightid::testing::SourcePath(kReference), 3.0});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  // The eight free derivatives of the model file, each against its table
  // line (NASA CR-2144 flight condition 1), and the request recorded.
  for (const char* name : {"Lb_prime", "Lp_prime", "Nr_prime", "Lda_prime"})
    EXPECT_NE(r.out.find(std::string("  ") + name), std::string::npos) << name;
  EXPECT_EQ(r.out.find(" fail "), std::string::npos) << r.out;
  const auto request = io::ReadValidationRequest(dir);
  ASSERT_TRUE(request.has_value());
  EXPECT_TRUE(fs::equivalent(request->reference,
                             flightid::testing::SourcePath(kReference)));
  EXPECT_EQ(request->sigma_limit, 3.0);
}

TEST(ValidateCommand, BadInputIsOneMessageAndWritesNothing) {
  const std::string dir = FreshFolder("validate_bad") + "/lat";
  Ran r = RunCommand(
      RunValidate,
      ValidateCommand{dir, flightid::testing::SourcePath(kReference), 3.0});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(IsOneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find(dir + "/fit.json"), std::string::npos) << r.err;
  FitLateral(dir);
  r = RunCommand(RunValidate, ValidateCommand{dir, dir + "/no-table.csv", 3.0});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(IsOneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("no-table.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/validation.json"));
}

// A fit written at one depth, moved three levels deeper (so its relative
// paths to the model, the experiment and the log no longer lead anywhere),
// then validated, predicted and reported from the filesystem root.
TEST(ValidateReportPredict, WorkOnAMovedFolderFromAnotherWorkingDirectory) {
  const std::string root = FreshFolder("moved_fit");
  FitLateral(root + "/here/lat");
  fs::create_directories(root + "/a/b/c");
  const std::string moved = root + "/a/b/c/lat";
  fs::rename(root + "/here/lat", moved);
  const std::string reference = flightid::testing::SourcePath(kReference);
  const std::string experiment = flightid::testing::SourcePath(kLateral);

  testing::ScopedWorkingDirectory cwd("/");
  const Ran v = RunCommand(RunValidate, ValidateCommand{moved, reference, 3.0});
  EXPECT_EQ(v.code, kExitOk) << v.err;
  const Ran p = RunCommand(RunPredict, PredictCommand{experiment, moved});
  EXPECT_EQ(p.code, kExitOk) << p.err;
  const Ran h = RunCommand(RunReport, ReportCommand{moved, "", ""});
  EXPECT_EQ(h.code, kExitOk) << h.err;
  EXPECT_TRUE(fs::exists(moved + "/report.html"));
  // The report did the recorded validation and prediction again.
  const std::string html = flightid::testing::ReadFile(moved + "/report.html");
  EXPECT_NE(html.find("Reference: <code>" + reference), std::string::npos);
  const std::string md = flightid::testing::ReadFile(moved + "/report.md");
  EXPECT_NE(md.find("## Prediction (" + experiment + ")"), std::string::npos)
      << md;

  // Flying the fit's own maneuver with its estimates reproduces the fit's
  // residuals: the same simulation at the same values, so the RMS agree to
  // the rounding of the sums (1e-12 relative).
  const FitSummary fit = io::ReadFitJson(moved);
  const YAML::Node prediction = YAML::LoadFile(moved + "/prediction.json");
  ASSERT_EQ(prediction["fits"].size(), fit.fits.size());
  for (size_t i = 0; i < fit.fits.size(); ++i) {
    const double rms = prediction["fits"][i]["rms"].as<double>();
    EXPECT_NEAR(rms, fit.fits[i].rms, 1e-12 * fit.fits[i].rms)
        << fit.fits[i].output;
  }
}

// The folder moved, and the model file it names gone too: one message that
// says which file and what to do.
TEST(ReportCommand, AMissingModelFileIsOneMessage) {
  const std::string root = FreshFolder("report_no_model");
  const std::string model = root + "/model.yaml";
  fs::copy_file(flightid::testing::SourcePath(
                    "datasets/models/nt33a_lateral_body_primed.yaml"),
                model);
  // The bundled experiment with its model path replaced by the copy and its
  // log path (relative to the experiment) pointed at the source tree.
  std::string text =
      flightid::testing::ReadFile(flightid::testing::SourcePath(kLateral));
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("../../models/nt33a_lateral_body_primed.yaml", model);
  replace("../../flights/",
          flightid::testing::SourcePath("datasets/flights") + "/");
  std::ofstream(root + "/experiment.yaml") << text;
  FitCommand fit;
  fit.experiment = root + "/experiment.yaml";
  fit.out = root + "/fit";
  fit.quiet = true;
  const Ran f = RunCommand(RunFit, fit);
  ASSERT_EQ(f.code, kExitOk) << f.err;
  fs::remove(model);
  const Ran r = RunCommand(RunReport, ReportCommand{root + "/fit", "", ""});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(IsOneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("fit.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("put it back, or fit again"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(root + "/fit/report.html"));
}

}  // namespace
}  // namespace flightid::apps
