#include "flightid/identify/equation_error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

const std::vector<double> kTruth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
                                    0.475234,    -4.92651,  -2.00573, -7.20806};

testing::SyntheticOptions ShortPeriod(double noise) {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = kTruth;
  for (double v : kTruth) o.start.push_back(0.5 * v);
  o.noise_sigma = {noise, noise};
  o.segments = 2;
  o.dt = 0.01;
  return o;
}

// Without noise and with a smooth input the regression is exact up to the
// numerical derivative: the 5-point slope of sin(w t) is w (1 - 0.57 (w dt)^2),
// 0.05 % at w = 3 rad/s and dt = 0.01 s, so 0.5 % is checked. (With 3-2-1-1
// steps the slope is wrong at the kinks of the state derivative, exactly where
// Zde and Mde are determined: a few %, the known bias of equation error.) The
// start values (50 % off) do not matter for a linear regression.
TEST(EquationError, RecoversNoiseFreeParameters) {
  testing::SyntheticOptions o = ShortPeriod(0.0);
  o.input = "multisine";
  o.duration_s = 40;
  const FitSummary s =
      EstimateEquationError(testing::MakeSyntheticExperiment(o));
  ASSERT_EQ(s.method, FitMethod::kEquationError);
  for (size_t i = 0; i < kTruth.size(); ++i) {
    // Zq enters as the coefficient (1 + Zq) of q: the derivative error is
    // relative to that.
    const double scale =
        s.estimates[i].name == "Zq" ? 1.0 + kTruth[i] : kTruth[i];
    EXPECT_NEAR(s.estimates[i].value, kTruth[i], 0.005 * std::abs(scale) + 2e-4)
        << s.estimates[i].name;
  }
}

// As start values: output error from equation-error estimates reaches the same
// optimum as from the model file's start values.
TEST(EquationError, StartValuesLeadOutputErrorToTheSameOptimum) {
  testing::SyntheticOptions o = ShortPeriod(0.002);
  o.start.clear();
  for (double v : kTruth) o.start.push_back(1.3 * v);
  const Experiment e = testing::MakeSyntheticExperiment(o);
  const FitSummary direct = EstimateOutputError(e, OutputErrorOptions());
  const FitSummary ee = EstimateEquationError(e);
  // The equation-error estimates as start values: the same compiled model at
  // other values.
  ParameterSet start = e.parameters;
  for (int i = 0; i < start.size(); ++i)
    start[i].value = ee.estimates[static_cast<size_t>(i)].value;
  const FitSummary via_ee = EstimateOutputError(e, start, OutputErrorOptions());
  ASSERT_TRUE(direct.converged() && via_ee.converged());
  for (size_t i = 0; i < kTruth.size(); ++i) {
    EXPECT_NEAR(via_ee.estimates[i].value, direct.estimates[i].value,
                1e-3 * direct.estimates[i].standard_error)
        << direct.estimates[i].name;
  }
}

TEST(EquationError,
     RefusesModelsNonlinearInTheirParametersAndUnmeasuredStates) {
  ModelDefinition def = io::ParseModelFile(
      "states: {q: rad/s}\ninputs: {de: rad}\nparameters: {Mq: {value: -1}, "
      "Mde: {value: -2}}\n"
      "equations: [q_dot = Mq*q + Mde^2*de]\noutputs: {q: rad/s}\n",
      "nonlinear.yaml");
  SyntheticExperimentOptions o;
  o.model = def;
  o.truth = {-1.0, 2.0};
  o.noise_sigma = {0.0};
  o.duration_s = 2;
  try {
    EstimateEquationError(MakeSyntheticExperiment(o));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("linear in the free parameters"),
              std::string::npos)
        << e.what();
  }
  Experiment unmeasured = MakeSyntheticExperiment(o);
  unmeasured.segments[0].measured_states.setConstant(std::nan(""));
  EXPECT_THROW(EstimateEquationError(unmeasured), InputError);
}

}  // namespace
}  // namespace flightid
