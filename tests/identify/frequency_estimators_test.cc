// Frequency-domain equation and output error (flightid/identify/
// frequency_estimators.h) on the bundled simulated NT-33A flights
// (datasets/flights/nt33a-*) against the simulation's truth (log.truth.csv)
// and time-domain output error on the same data, and on the shared ATTAS
// short-period flights against the published output-error estimates; the
// frequency responses of the data against the identified model's transfer
// functions and the report's Bode plots through the pipeline.
//
// Tolerance: 3 sigma, sigma the estimator's own Cramer-Rao standard error
// (Klein & Morelli 2006, eq. 7.30 for equation error, 7.54 for output error),
// the criterion. For a Gaussian estimate |error| > 3 sigma has
// probability 0.27 % per parameter; the data are fixed, so each check is
// deterministic.
#include "flightid/identify/frequency_estimators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/frequency_response_pipeline.h"
#include "flightid/pipeline/report_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

struct Case {
  const char* experiment;
  const char* truth;
  double f0, f1;  // Hz
};

// The doublets of the lateral flight are short: 0.05 Hz is the lowest
// frequency with a full cycle in the 40 s record that carries them; the
// NT-33A's modes are below 1.5 Hz (Dutch roll 0.4 Hz, short period 0.5 Hz).
const Case kLateral{"datasets/experiments/nt33a-lateral/experiment.yaml",
                    "datasets/flights/nt33a-lateral-doublets/log.truth.csv",
                    0.05, 1.5};
const Case kLongitudinal{
    "datasets/experiments/nt33a-longitudinal/experiment.yaml",
    "datasets/flights/nt33a-longitudinal-3211/log.truth.csv", 0.0, 1.5};
const Case kMultisine{
    "datasets/experiments/nt33a-longitudinal-multisine/experiment.yaml",
    "datasets/flights/nt33a-longitudinal-multisine/log.truth.csv", 0.0, 1.5};

Experiment Load(const char* experiment,
                FitMethod method,
                double f0,
                double f1) {
  ExperimentSpec spec = io::ReadExperimentFile(testing::SourcePath(experiment));
  spec.fit.method = method;
  spec.fit.band_min_hz = f0;
  spec.fit.band_max_hz = f1;
  return LoadExperiment(spec);
}

FitSummary Estimate(const Experiment& e, FitMethod method) {
  const FrequencyEstimatorOptions o =
      FrequencyEstimatorOptions::From(e.spec.fit, e);
  return method == FitMethod::kFrequencyEquationError
             ? EstimateFrequencyDomainEquationError(e, e.parameters, o)
             : EstimateFrequencyDomainOutputError(e, e.parameters, o);
}

// Every free model parameter within 3 sigma (its own) of the truth and of the
// time-domain output-error estimate on the same data.
void ExpectWithinThreeSigma(const Case& c, FitMethod method) {
  SCOPED_TRACE(std::string(c.experiment) + " " + ToString(method));
  const Experiment e = Load(c.experiment, method, c.f0, c.f1);
  const FitSummary s = Estimate(e, method);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  const FitSummary td =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(td.converged()) << td.FullReport();
  const io::ParameterTable truth =
      io::ReadParameterTable(testing::SourcePath(c.truth));
  std::printf("%s: %s\n  %-10s %12s %10s %12s %7s %12s %7s\n", c.experiment,
              ToString(method).c_str(), "parameter", "frequency", "sigma",
              "truth", "/sigma", "time domain", "/sigma");
  int checked = 0;
  for (const auto& est : s.estimates) {
    if (!est.free || est.kind != ParameterKind::kModel) continue;
    const double t = truth.ValueOr(est.name, NAN);
    const EstimatedParameter* time = td.Find(est.name);
    ASSERT_NE(time, nullptr) << est.name;
    ASSERT_TRUE(std::isfinite(t)) << est.name << " has no truth";
    ASSERT_GT(est.standard_error, 0) << est.name;
    std::printf("  %-10s %12.5g %10.3g %12.5g %+7.2f %12.5g %+7.2f\n",
                est.name.c_str(), est.value, est.standard_error, t,
                (est.value - t) / est.standard_error, time->value,
                (est.value - time->value) / est.standard_error);
    EXPECT_LT(std::abs(est.value - t), 3 * est.standard_error) << est.name;
    EXPECT_LT(std::abs(est.value - time->value), 3 * est.standard_error)
        << est.name;
    ++checked;
  }
  EXPECT_GE(checked, 10);  // every NT-33A model has 10 to 12 free derivatives
}

TEST(FrequencyEstimators, LateralDoubletsWithinThreeSigma) {
  ExpectWithinThreeSigma(kLateral, FitMethod::kFrequencyEquationError);
  ExpectWithinThreeSigma(kLateral, FitMethod::kFrequencyOutputError);
}

TEST(FrequencyEstimators, Longitudinal3211WithinThreeSigma) {
  ExpectWithinThreeSigma(kLongitudinal, FitMethod::kFrequencyEquationError);
  ExpectWithinThreeSigma(kLongitudinal, FitMethod::kFrequencyOutputError);
}

TEST(FrequencyEstimators, LongitudinalMultisineWithinThreeSigma) {
  ExpectWithinThreeSigma(kMultisine, FitMethod::kFrequencyEquationError);
  ExpectWithinThreeSigma(kMultisine, FitMethod::kFrequencyOutputError);
}

// The ATTAS elevator 3-2-1-1 maneuvers (real flight data, two maneuvers
// stacked): the frequency-domain estimates within 3 sigma (their own
// Cramer-Rao sigma) of the published output-error estimates (README of the
// data set; the table of tests/identify/attas_test.cc), printed side by side.
TEST(FrequencyEstimators, AttasWithinThreeSigmaOfThePublishedEstimates) {
  if (!std::filesystem::exists(testing::SharedPath(
          "flight-data/attas-short-period/attas_elv1.csv"))) {
    GTEST_SKIP() << "../shared/flight-data/attas-short-period is absent (it is "
                    "not part of a user's clone); the ATTAS test runs on "
                    "developer and CI machines";
  }
  struct Published {
    const char* name;
    double value, sigma;
  };
  const Published kPublished[] = {
      {"Z0", -8.98779e-3, 6.52e-4}, {"Za", -0.483362, 6.59e-3},
      {"Zq", 0.104198, 5.50e-3},    {"Zde", 0.676322, 1.19e-2},
      {"M0", 0.475234, 1.41e-3},    {"Ma", -4.92651, 1.61e-2},
      {"Mq", -2.00573, 1.15e-2},    {"Mde", -7.20806, 2.53e-2}};
  for (FitMethod method :
       {FitMethod::kFrequencyEquationError, FitMethod::kFrequencyOutputError}) {
    SCOPED_TRACE(ToString(method));
    const Experiment e =
        Load("datasets/experiments/attas-short-period/experiment.yaml", method,
             0.0, 1.5);
    const FitSummary s = Estimate(e, method);
    ASSERT_TRUE(s.converged()) << s.FullReport();
    std::printf("ATTAS, %s, 0-1.5 Hz\n  %-4s %12s %10s %12s %10s %7s\n",
                ToString(method).c_str(), "", "frequency", "sigma", "published",
                "sigma", "/sigma");
    for (const Published& p : kPublished) {
      const EstimatedParameter* est = s.Find(p.name);
      ASSERT_NE(est, nullptr) << p.name;
      std::printf("  %-4s %12.6g %10.3g %12.6g %10.3g %+7.2f\n", p.name,
                  est->value, est->standard_error, p.value, p.sigma,
                  (est->value - p.value) / est->standard_error);
      EXPECT_LT(std::abs(est->value - p.value), 3 * est->standard_error)
          << p.name;
    }
  }
}

// Through the pipeline (fit: method: frequency_output_error), on the
// multisine flight: the estimates flown through the data give the time
// histories and R, the identified model's transfer functions sit beside the
// data's frequency responses, and the report has the Bode plots.
//
// The data's responses against the model (printed): the fit's simulated
// outputs go through the same windows as the measured ones, so the 95 %
// confidence circles are centred on the model's estimate, which carries the
// estimator's bias (up to 2-6 dB on this 40 s record, also
// printed). Measured: 96-100 % of the informative frequencies of the five
// pairs inside. Not asserted here: the 100 log-spaced frequencies are
// correlated over the windows' resolution; the count is asserted against a
// binomial bound on nearly independent frequencies in
// tests/pipeline/frequency_response_pipeline_test.cc (the level of the
// circle on 600 independent trials in
// tests/frequency/spectral_estimates_test.cc). Asserted: the model's
// estimate is there for every pair, and its bias is finite.
TEST(FrequencyEstimators, PipelineFitAndReportWithBodePlots) {
  const Experiment e =
      Load(kMultisine.experiment, FitMethod::kFrequencyOutputError,
           kMultisine.f0, kMultisine.f1);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  const FitSummary fit = FitExperiment(e, options);
  ASSERT_TRUE(fit.converged()) << fit.FullReport();
  EXPECT_EQ(fit.method, FitMethod::kFrequencyOutputError);
  ASSERT_EQ(fit.segments.size(), e.segments.size());
  EXPECT_EQ(fit.segments[0].samples(), e.segments[0].inputs.rows());
  ASSERT_GT(fit.noise_variance.size(), 0);
  for (Eigen::Index i = 0; i < fit.noise_variance.size(); ++i)
    EXPECT_GT(fit.noise_variance[i], 0);
  const FittedModel fitted = FittedModelOf(fit, e.model, "in memory");
  FrequencyResponseOptions fr;
  fr.min_frequency_hz = 0.05;
  fr.max_frequency_hz = kMultisine.f1;
  const FrequencyResponseSummary r =
      EstimateFrequencyResponses(ResponseData::Of(fit), fr, fitted);
  std::printf("%s", r.FormatText().c_str());
  ASSERT_NE(r.Find("q", "de"), nullptr);
  for (const PairFrequencyResponse& p : r.pairs) {
    EXPECT_EQ(p.model_response.size(), p.response.size());
    EXPECT_EQ(p.model_estimate.size(), p.response.size());
    EXPECT_TRUE(std::isfinite(p.estimator_bias_db)) << p.output;
  }
  // The report of the fit (its experiment has a band) has the Bode plots.
  ReportOptions ro;
  ro.use_folder_requests = false;
  const IdentificationReport report = ReportFit(fitted, ro);
  EXPECT_NE(report.html.find("<h2>Frequency responses</h2>"),
            std::string::npos);
  EXPECT_NE(report.markdown.find("## Frequency responses"), std::string::npos);
  // A frequency-domain fit: the equivalent system of the most coherent pair
  // (q/de here, mean coherence 0.98) in the short-period form, its
  // parameters with sigma and unit, and J.
  EXPECT_NE(report.html.find("<h3>Low-order equivalent system q / de</h3>"),
            std::string::npos);
  for (const char* text :
       {"zero 1 (1/T_theta2 for pitch rate)", "wn 1", "zeta 1", "tau",
        "mismatch cost J", "(rad/s)/(rad) * s^-1", "<th>&sigma;</th>",
        "MIL-STD-1797A"})
    EXPECT_NE(report.html.find(text), std::string::npos) << text;
  EXPECT_NE(report.markdown.find("### Low-order equivalent system q / de"),
            std::string::npos);
  // Asked for: another pair and form.
  ro.equivalent = ParseEquivalentSystem("equivalent", "alpha/de:0/2");
  const IdentificationReport asked = ReportFit(fitted, ro);
  EXPECT_NE(asked.html.find("<h3>Low-order equivalent system alpha / de</h3>"),
            std::string::npos);
  EXPECT_NE(asked.html.find("Asked for (--equivalent)."), std::string::npos);
  EXPECT_EQ(asked.html.find("1/T_theta2"), std::string::npos);
}

}  // namespace
}  // namespace flightid
