#include "flightid/identify/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "flightid/identify/output_error.h"
#include "flightid/io/parameter_table.h"
#include "test_util.h"

namespace flightid {
namespace {

// Predicting the fitted maneuver with the fitted values reproduces the fit's
// own metrics.
TEST(Prediction, OfTheFittedManeuverEqualsTheFit) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-lateral/experiment.yaml"));
  const FitSummary s =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  const PredictionSummary p = Predict(e, s.FittedParameters());
  ASSERT_EQ(p.fits.size(), s.fits.size());
  for (size_t i = 0; i < p.fits.size(); ++i) {
    EXPECT_NEAR(p.fits[i].rms, s.fits[i].rms, 1e-12 * s.fits[i].rms)
        << p.fits[i].output;
    EXPECT_NEAR(p.fits[i].r_squared, s.fits[i].r_squared, 1e-12);
  }
  EXPECT_TRUE(p.parameters_not_given.empty());
}

// With the truth (the CR-2144 table the flight was simulated from), the
// prediction residuals are the sensor noise: rms = sigma within 4 standard
// errors of an rms from 1001 samples (1/sqrt(2 * 1001) = 2.2 % each).
TEST(Prediction, WithTheTruthTheResidualIsTheSensorNoise) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal-multisine/experiment.yaml"));
  const io::ParameterTable truth = io::ReadParameterTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  ParameterSet values;
  for (const auto& entry : truth.entries()) {
    Parameter p;
    p.name = entry.name;
    p.value = entry.value;
    values.Add(p);
  }
  const PredictionSummary p = Predict(e, values);
  const double deg = 3.14159265358979323846 / 180;
  const std::map<std::string, double> sigma = {{"u", 0.1},
                                               {"alpha", 0.05 * deg},
                                               {"q", 0.05 * deg},
                                               {"theta", 0.05 * deg},
                                               {"az", 0.05}};
  for (const auto& f : p.fits) {
    EXPECT_NEAR(f.rms / sigma.at(f.output), 1.0, 4 * 0.022) << f.output;
    EXPECT_LT(f.whiteness_outside, 0.15)
        << f.output;  // white: about 5 % of the lags outside
  }
}

}  // namespace
}  // namespace flightid
