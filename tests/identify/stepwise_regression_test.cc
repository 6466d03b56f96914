// Stepwise regression (flightid/identify/stepwise_regression.h) on a simulated
// short period whose model file offers four terms the aircraft does not have
// (biases Z0 and M0, an alpha^2 and a q de term in the pitching moment): the
// six true terms enter, the four others stay out, and the chosen model fits
// as equation error does.
#include "flightid/identify/stepwise_regression.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flightid/identify/equation_error.h"
#include "flightid/identify/synthetic_experiment.h"
#include "flightid/io/model_file.h"

namespace flightid {
namespace {

constexpr char kCandidates[] = R"(
name: short_period_candidates
states: {alpha: rad, q: rad/s}
inputs: {de: rad}
parameters:
  Z0: 0
  Za: -0.5
  Zq: 0
  Zde: -0.1
  M0: 0
  Ma: -4
  Mq: -2
  Mde: -7
  Ma2: 0
  Mqde: 0
equations:
  - alpha_dot = Z0 + Za*alpha + (1 + Zq)*q + Zde*de
  - q_dot = M0 + Ma*alpha + Mq*q + Mde*de + Ma2*alpha^2 + Mqde*q*de
outputs: {alpha: rad, q: rad/s}
)";

TEST(Stepwise, KeepsTheTrueTermsAndDropsTheOthers) {
  SyntheticExperimentOptions o;
  o.model = io::ParseModelFile(kCandidates, "candidates.yaml");
  // The truth: an NT-33A-like short period, none of the four extra terms.
  o.truth = {0.0, -0.483, 0.104, 0.676, 0.0, -4.93, -2.01, -7.21, 0.0, 0.0};
  o.noise_sigma = {0.0005, 0.0005};
  o.input = "multisine";
  o.duration_s = 40;
  o.dt = 0.01;
  o.segments = 2;
  const Experiment e = MakeSyntheticExperiment(o);
  // A partial F of 12 lets a term with no effect in by chance with
  // probability P(F(1, 8000) > 12) = 5e-4: four such terms stay out but for
  // a 0.2 % chance; the true ones have F in the thousands.
  StepwiseOptions options;
  options.f_in = options.f_out = 12.0;
  const StepwiseResult r = SelectTermsStepwise(e, options);
  std::vector<std::string> dropped = r.dropped;
  std::sort(dropped.begin(), dropped.end());
  EXPECT_EQ(dropped, (std::vector<std::string>{"M0", "Ma2", "Mqde", "Z0"}));
  ASSERT_EQ(r.equations.size(), 2u);
  for (const auto& q : r.equations) {
    EXPECT_EQ(q.selected.size(), 3u) << q.equation;
    // What is left is the noise of the 5-point derivative of the measured
    // state, sigma^2 (4 + 1 + 1 + 4) / (10 dt)^2 per sample, plus its small
    // truncation error on the smooth multisine response.
    const double noise = 0.0005 * 0.0005 * 10 / (0.1 * 0.1);
    EXPECT_GT(q.sse / q.samples, 0.8 * noise) << q.equation;
    EXPECT_LT(q.sse / q.samples, 1.5 * noise) << q.equation;
    std::printf("%s: R^2 %.5f, SSE/N %.4g, noise %.4g\n", q.equation.c_str(),
                q.r_squared, q.sse / q.samples, noise);
    // PRESS exceeds the SSE (leave-one-out residuals are larger), by little
    // for a well-determined model of 3 terms in 8000 samples.
    EXPECT_GT(q.press, q.sse);
    EXPECT_LT(q.press, 1.01 * q.sse);
  }
  for (const auto& s : r.steps) {
    if (s.added) {
      EXPECT_GE(s.partial_f, 12.0) << s.parameter;
    }
  }
  // The chosen model by equation error: the dropped terms fixed at zero.
  const FitSummary fit =
      EstimateEquationError(e, WithoutDroppedTerms(e.parameters, r));
  for (const auto& est : fit.estimates) {
    const bool kept =
        std::find(dropped.begin(), dropped.end(), est.name) == dropped.end();
    EXPECT_EQ(est.free, kept) << est.name;
    if (!kept) {
      EXPECT_EQ(est.value, 0.0);
    }
  }
  EXPECT_NE(FormatStepwise(r).find("dropped: M0 Ma2 Mqde"), std::string::npos)
      << FormatStepwise(r);
}

}  // namespace
}  // namespace flightid
