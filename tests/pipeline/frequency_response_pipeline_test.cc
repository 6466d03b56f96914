// The data's frequency responses against a model's transfer functions
// (flightid/pipeline/frequency_response_pipeline.h) on the bundled simulated
// NT-33A flights (datasets/experiments/nt33a-longitudinal, nt33a-lateral):
// about the simulation's true model and about the output-error fit, the
// estimates lie within their 95 % confidence circles as often as a binomial
// count allows; about the model file's start values (about 30 % from the
// truth) they do not.
//
// Where the numbers come from:
// - The frequencies are evenly spaced by 3/T_w of the shortest window
//   (resolution_spaced): the Hann-windowed Fourier coefficients of white
//   noise three bins apart are uncorrelated (the transform of w^2 vanishes
//   there; the header has the derivation), so, given the inputs, the band
//   checks are independent trials. Different outputs carry independent
//   measurement noise (the simulation's log.truth.csv lists each channel's
//   sigma), so the trials of one input pooled over the outputs are
//   independent too.
// - The frequencies checked are those where the model's expected coherence is
//   at least 0.6 (Tischler & Remple's guideline, the pipeline's default): a
//   choice that does not depend on the noise at that frequency.
// - A correct model lies within Goodman's 95 % circle with probability 0.95
//   at each such frequency (the level of the circle is checked on 600
//   independent trials in tests/frequency/spectral_estimates_test.cc), so the
//   number inside among n is Bin(n, 0.95) or larger (the coherence counts
//   leakage and the other input as noise, which widens the circle). The test
//   requires at least k_min(n), the largest k with P(Bin(n, 0.95) < k) <=
//   1e-3: a correct model fails a check with probability at most 1e-3. For
//   n <= 2 no count fails that (P(0 of 2) = 2.5e-3); those pairs are
//   counted in the pooled check.
// The data are fixed, so each check is deterministic.
#include "flightid/pipeline/frequency_response_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "flightid/identify/output_error.h"
#include "flightid/io/parameter_table.h"
#include "flightid/pipeline/predict_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

constexpr double kLevel = 0.95;  // Goodman's circle
constexpr double kAlpha = 1e-3;  // the false-alarm probability of a check

// The largest k with P(Bin(n, p) < k) <= alpha.
int BinomialLowerBound(int n, double p, double alpha) {
  double below = 0;  // P(X < k)
  for (int k = 0; k <= n; ++k) {
    const double pk = std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) -
                               std::lgamma(n - k + 1.0) + k * std::log(p) +
                               (n - k) * std::log1p(-p));
    if (below + pk > alpha) return k;
    below += pk;
  }
  return n;
}

TEST(BinomialLowerBound, MatchesTheDistribution) {
  // Bin(12, 0.95): P(X <= 7) = 3.4e-4, P(X <= 8) = 2.5e-3.
  EXPECT_EQ(BinomialLowerBound(12, 0.95, 1e-3), 8);
  EXPECT_EQ(BinomialLowerBound(2, 0.95, 1e-3), 0);     // P(0) = 2.5e-3
  EXPECT_EQ(BinomialLowerBound(3, 0.95, 1e-3), 1);     // P(0) = 1.25e-4
  EXPECT_EQ(BinomialLowerBound(100, 0.95, 1e-3), 87);  // P(X <= 86) = 4.6e-4
}

struct Flight {
  const char* experiment;
  const char* truth;
};
const Flight kLongitudinal{
    "datasets/experiments/nt33a-longitudinal/experiment.yaml",
    "datasets/flights/nt33a-longitudinal-3211/log.truth.csv"};
const Flight kLateral{"datasets/experiments/nt33a-lateral/experiment.yaml",
                      "datasets/flights/nt33a-lateral-doublets/log.truth.csv"};

enum class Values { kTruth, kFit, kModelFile };

// The responses about the model at `values`: with the default windows (T/2,
// T/4, T/8 combined) or one window of T/4.
FrequencyResponseSummary Responses(const Experiment& e,
                                   const Flight& flight,
                                   Values values,
                                   bool one_window) {
  ParameterSet parameters = e.parameters;
  std::string source = "at its file values";
  if (values == Values::kTruth) {
    const io::ParameterTable truth =
        io::ReadParameterTable(testing::SourcePath(flight.truth));
    for (const auto& t : truth.entries())
      EXPECT_TRUE(parameters.SetValue(t.name, t.value)) << t.name;
    source = "at the truth";
  } else if (values == Values::kFit) {
    const FitSummary fit =
        EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
    EXPECT_TRUE(fit.converged()) << fit.FullReport();
    parameters = PredictionParameters(FittedModelOf(fit, e.model, "fit"));
    source = "at the output-error estimates";
  }
  ResponseData data = ResponseData::Of(e);
  const ComparedModel model = ExperimentModelAt(e, parameters, source, &data);
  FrequencyResponseOptions options;
  options.resolution_spaced = true;
  if (one_window) {
    const double T =
        static_cast<double>(e.segments[0].samples() - 1) * e.segments[0].dt;
    options.window_lengths_s = {T / 4};
  }
  return EstimateFrequencyResponses(data, options, &model);
}

// Per input, over the outputs: the trials and the estimates inside.
struct Count {
  int n = 0, within = 0;
};

std::map<std::string, Count> CountsPerInput(const FrequencyResponseSummary& s) {
  std::map<std::string, Count> per_input;
  for (const PairFrequencyResponse& p : s.pairs) {
    per_input[p.input].n += p.coherent_frequencies;
    per_input[p.input].within += p.within_frequencies;
  }
  return per_input;
}

void ExpectWithinTheBands(const Flight& flight, Values values) {
  const Experiment e = LoadExperiment(testing::SourcePath(flight.experiment));
  for (bool one_window : {false, true}) {
    const FrequencyResponseSummary s = Responses(e, flight, values, one_window);
    SCOPED_TRACE(s.model_description + (one_window ? ", one window" : ""));
    std::printf("%s%s\n  %-10s %4s %6s %6s\n", s.model_description.c_str(),
                one_window ? ", one window of T/4" : "", "pair", "n", "inside",
                "k_min");
    for (const PairFrequencyResponse& p : s.pairs) {
      ASSERT_EQ(p.model_estimate.size(), p.response.size()) << p.output;
      const int n = p.coherent_frequencies;
      const int k = BinomialLowerBound(n, kLevel, kAlpha);
      std::printf("  %-10s %4d %6d %6d\n", (p.output + "/" + p.input).c_str(),
                  n, p.within_frequencies, k);
      EXPECT_GE(p.within_frequencies, k) << p.output << "/" << p.input;
    }
    for (const auto& [input, c] : CountsPerInput(s)) {
      const int k = BinomialLowerBound(c.n, kLevel, kAlpha);
      std::printf("  %-10s %4d %6d %6d\n", ("all/" + input).c_str(), c.n,
                  c.within, k);
      // Enough trials that a model outside its bands would show.
      EXPECT_GE(c.n, 10) << input;
      EXPECT_GE(c.within, k) << input;
    }
  }
}

TEST(FrequencyResponsesAgainstAModel, LongitudinalTrueModelWithinTheBands) {
  ExpectWithinTheBands(kLongitudinal, Values::kTruth);
}

TEST(FrequencyResponsesAgainstAModel, LongitudinalFittedModelWithinTheBands) {
  ExpectWithinTheBands(kLongitudinal, Values::kFit);
}

TEST(FrequencyResponsesAgainstAModel, LateralTrueModelWithinTheBands) {
  ExpectWithinTheBands(kLateral, Values::kTruth);
}

TEST(FrequencyResponsesAgainstAModel, LateralFittedModelWithinTheBands) {
  ExpectWithinTheBands(kLateral, Values::kFit);
}

// The check can fail: the model file's start values (handbook-like guesses
// about 30 % from the truth, the file's header says) lie outside the bands
// at most informative frequencies of the 3-2-1-1, fewer inside than a
// correct model would give with probability 1e-3.
TEST(FrequencyResponsesAgainstAModel, LongitudinalStartValuesOutsideTheBands) {
  const Experiment e =
      LoadExperiment(testing::SourcePath(kLongitudinal.experiment));
  for (bool one_window : {false, true}) {
    const FrequencyResponseSummary s =
        Responses(e, kLongitudinal, Values::kModelFile, one_window);
    const Count c = CountsPerInput(s).at("de");
    const int k = BinomialLowerBound(c.n, kLevel, kAlpha);
    std::printf("%s%s: %d of %d inside, k_min %d\n",
                s.model_description.c_str(), one_window ? ", one window" : "",
                c.within, c.n, k);
    EXPECT_LT(c.within, k);
  }
}

}  // namespace
}  // namespace flightid
