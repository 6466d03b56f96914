#include "flightid/report/html_report.h"

#include <gtest/gtest.h>

#include <regex>

#include "flightid/core/error.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/pipeline/report_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

// Structure of the report of a real fit: every section, one plot per output and
// segment (time history, residual, autocorrelation) plus the inputs, units on
// the axes, and nothing that needs the network.
TEST(HtmlReport, SelfContainedWithEverySection) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  const FittedModel fitted =
      FittedModelOf(FitExperiment(e, options), e.model, "in memory");
  ReportOptions report;
  report.reference =
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv");
  const IdentificationReport r = ReportFit(fitted, report);
  const std::string& h = r.html;
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* section :
       {"<h2>Data</h2>", "<h2>Model</h2>", "<h2>Estimates</h2>",
        "<h2>Correlation matrix</h2>", "<h2>Measured and model outputs</h2>",
        "<h2>Modes of the identified model</h2>", "<h2>Convergence</h2>",
        "<h2>Warnings</h2>", "<h2>Provenance</h2>"}) {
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
  EXPECT_THROW(LoadFittedModel(::testing::TempDir() + "nothing_here"),
               InputError);
}

// Text from the user's files goes into the Markdown summary escaped: a model
// name with markup or a table cell break does not become markup there.
TEST(HtmlReport, MarkdownEscapesWhatTheUserWrote) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-lateral/experiment.yaml"));
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  FitSummary fit = FitExperiment(e, options);
  fit.model_name = "</svg><img src=x onerror=alert(1)>|";
  ReportInputs in;
  in.fit = &fit;
  const IdentificationReport r = BuildIdentificationReport(in);
  EXPECT_EQ(r.markdown.find("<img"), std::string::npos);
  EXPECT_EQ(r.html.find("<img"), std::string::npos);
  EXPECT_NE(r.markdown.find("&lt;img src=x onerror=alert(1)&gt;\\|"),
            std::string::npos)
      << r.markdown.substr(0, 200);
}

}  // namespace
}  // namespace flightid
