// What `flightid fit` and `batch` make of an experiment (FitOrReconstruct,
// flightid/pipeline/reconstruct_pipeline.h): for fit: method:
// flight_path_reconstruction the corrected log and the note beside the fit's
// files, the same as `flightid reconstruct` writes; for any other method, the
// fit's files alone.
#include <gtest/gtest.h>

#include "flightid/identify/experiment.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/reconstruct_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

// One solver iteration per noise pass, and few passes: the files must agree
// whatever the fit reached, and this keeps the test to a fraction of a second.
FitPipelineOptions Short(const Experiment& e) {
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.fit.max_iterations = 1;
  options.fit.convergence = 0.5;
  options.threads = 1;
  return options;
}

TEST(FitOrReconstruct, AReconstructionExperimentWritesTheCorrectedLog) {
  const Experiment e = LoadExperiment(
      testing::SourcePath("datasets/experiments/fpr-six-dof/experiment.yaml"));
  ASSERT_EQ(e.spec.fit.method, FitMethod::kFlightPathReconstruction);
  const FittedModel fitted = FitOrReconstruct(e, Short(e), "test", "");
  const ReconstructionSummary r = ReconstructFlightPath(e, Short(e));
  const auto expected = ReconstructionFiles(r);
  ASSERT_EQ(fitted.method_files.size(), 2u);
  ASSERT_EQ(expected.size(), 2u);
  EXPECT_EQ(fitted.method_files[0].first, "log.csv");
  EXPECT_EQ(fitted.method_files[0].second, expected[0].second);
  EXPECT_EQ(fitted.method_files[1].first, "reconstruction.txt");
  // The note's first line holds the fit's wall time; the rest (estimates and
  // corrections) is the same.
  auto after_first_line = [](const std::string& text) {
    return text.substr(text.find('\n'));
  };
  EXPECT_EQ(after_first_line(fitted.method_files[1].second),
            after_first_line(expected[1].second));
  EXPECT_EQ(fitted.fit.command_line, "test");
  EXPECT_EQ(FitFolderFiles(fitted, false),
            "estimates.csv, fit.json, timehistories.csv, log.csv, "
            "reconstruction.txt");
}

TEST(FitOrReconstruct, OtherExperimentsWriteTheFitAlone) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-lateral/experiment.yaml"));
  const FittedModel fitted = FitOrReconstruct(e, Short(e), "test", "");
  EXPECT_TRUE(fitted.method_files.empty());
  EXPECT_EQ(FitFolderFiles(fitted, true),
            "estimates.csv, fit.json, timehistories.csv, report.html, "
            "report.md");
}

}  // namespace
}  // namespace flightid
