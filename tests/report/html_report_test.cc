#include "flightid/report/html_report.h"

#include <gtest/gtest.h>

#include <regex>

#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"
#include "flightid/report/fit_report.h"
#include "flightid/validate/validation.h"
#include "test_util.h"

namespace flightid {
namespace {

// Structure of the report of a real fit: every section, one plot per output and
// segment (time history, residual, autocorrelation) plus the inputs, units on
// the axes, and nothing that needs the network.
TEST(HtmlReport, SelfContainedWithEverySection) {
  const std::string dir = ::testing::TempDir() + "report_fit";
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  const OutputErrorSummary s =
      EstimateOutputError(e, OutputErrorOptionsFromExperiment(e));
  WriteFilesAtomically({{dir + "/fit.json", FitJson(e, s)},
                        {dir + "/timehistories.csv", TimeHistoriesCsv(e, s)}});
  const ValidationReport v =
      Validate(ReadFitResult(dir),
               testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  WriteFilesAtomically({{dir + "/validation.json", v.ToJson()}});
  const IdentificationReport r = BuildIdentificationReport(dir);
  const std::string& h = r.html;
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* section :
       {"<h2>Data</h2>", "<h2>Model</h2>", "<h2>Estimates</h2>",
        "<h2>Correlation matrix</h2>", "<h2>Measured and model outputs</h2>",
        "<h2>Modes of the identified model</h2>", "<h2>Convergence</h2>",
        "<h2>Warnings</h2>"}) {
    EXPECT_NE(h.find(section), std::string::npos) << section;
  }
  size_t svgs = 0;
  for (size_t at = h.find("<svg "); at != std::string::npos;
       at = h.find("<svg ", at + 1))
    ++svgs;
  EXPECT_EQ(
      svgs,
      1u +
          5u *
              3u);  // inputs + 5 outputs x (history, residual, autocorrelation)
  EXPECT_NE(h.find("alpha (rad)"), std::string::npos);
  EXPECT_NE(h.find("column <code>alpha_deg</code>"),
            std::string::npos);  // the channel map
  EXPECT_NE(h.find("time (s)"), std::string::npos);
  EXPECT_NE(h.find("class=\"pass\">pass"), std::string::npos);
  // No external resources: the only URL is the SVG namespace.
  const std::regex url("(src|href)=\"(https?:)?//");
  EXPECT_FALSE(std::regex_search(h, url));
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_NE(r.markdown.find("| Mq |"), std::string::npos);
}

TEST(HtmlReport, MissingFitIsAnInputError) {
  EXPECT_THROW(BuildIdentificationReport(::testing::TempDir() + "nothing_here"),
               InputError);
}

}  // namespace
}  // namespace flightid
