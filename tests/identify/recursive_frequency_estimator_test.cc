// The real-time frequency-domain estimator of a model file
// (flightid/identify/recursive_frequency_estimator.h): replayed sample by
// sample, it ends on the batch estimate of frequency_equation_error
// (flightid/identify/frequency_estimators.h) with the same frequencies and
// rule, and its standard errors shrink as the maneuver goes on.
#include "flightid/identify/recursive_frequency_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flightid/core/error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/model_file.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// The last estimate of each maneuver against the batch estimate of the
// maneuvers so far. Both solve the same stacked regression on transforms
// that differ only by the order of summation (running sums against the
// batch transform's recursion or chirp-z), so they agree to rounding: 1e-8
// of each estimate is checked (the issue asks for 1 %).
void ExpectEndsOnTheBatchEstimate(const Experiment& e,
                                  const FrequencyEstimatorOptions& options) {
  const RecursiveFrequencyHistory h =
      ReplayRecursiveFrequencyEquationError(e, e.parameters, options, 2.0);
  const FitSummary batch =
      EstimateFrequencyDomainEquationError(e, e.parameters, options);
  ASSERT_FALSE(h.estimates.empty());
  const RecursiveFrequencyEstimate& end = h.estimates.back();
  ASSERT_TRUE(end.usable) << end.message;
  std::printf("  %-10s %14s %14s %12s %12s\n", "parameter", "recursive",
              "batch", "sigma", "relative");
  for (size_t a = 0; a < h.parameters.size(); ++a) {
    const EstimatedParameter& b =
        batch.estimates[static_cast<size_t>(h.parameters[a])];
    const Eigen::Index i = static_cast<Eigen::Index>(a);
    std::printf("  %-10s %14.8g %14.8g %12.4g %12.2e\n", h.names[a].c_str(),
                end.values[i], b.value, end.standard_errors[i],
                (end.values[i] - b.value) / b.value);
    EXPECT_NEAR(end.values[i], b.value, 1e-8 * std::abs(b.value)) << h.names[a];
    EXPECT_NEAR(end.standard_errors[i], b.standard_error,
                1e-6 * b.standard_error)
        << h.names[a];
  }
  std::printf("  update: %.3g us per sample (wall clock, this run)\n",
              1e6 * h.update_seconds_per_sample);
}

// The bundled NT-33A lateral doublets (every state measured), 0.05-1.5 Hz at
// the record's resolution; the sigmas at a quarter, half and all of the 40 s
// record.
TEST(RecursiveFrequencyEstimator, EndsOnTheBatchEstimateOfTheLateralFlight) {
  ExperimentSpec spec = io::ReadExperimentFile(testing::SourcePath(
      "datasets/experiments/nt33a-lateral/experiment.yaml"));
  spec.fit.method = FitMethod::kFrequencyEquationError;
  spec.fit.band_min_hz = 0.05;
  spec.fit.band_max_hz = 1.5;
  const Experiment e = LoadExperiment(spec);
  const FrequencyEstimatorOptions o =
      FrequencyEstimatorOptions::From(e.spec.fit, e);
  ExpectEndsOnTheBatchEstimate(e, o);
  // The rudder doublet comes at 12-17 s: at 10 s the rudder derivatives are
  // hardly determined, at the end they are. (The sigmas of the aileron
  // derivatives need not shrink after the aileron doublet at 2-4 s: the
  // aileron regressor's transform is fixed once da is back at zero, while the
  // transformed noise, and with it the residual variance s^2, keeps growing
  // with the record; Klein & Morelli 2006, sec. 7.3.)
  const RecursiveFrequencyHistory h =
      ReplayRecursiveFrequencyEquationError(e, e.parameters, o, 10.0);
  ASSERT_GE(h.estimates.size(), 4u);
  const RecursiveFrequencyEstimate &at10 = h.estimates[0],
                                   &at20 = h.estimates[1],
                                   &end = h.estimates.back();
  EXPECT_NEAR(at10.time_s, 10.0, 1e-9);
  EXPECT_NEAR(end.time_s, 40.0, 1e-9);
  ASSERT_TRUE(at10.usable && at20.usable && end.usable);
  int rudder = 0;
  for (Eigen::Index i = 0; i < end.values.size(); ++i) {
    const std::string& name = h.names[static_cast<size_t>(i)];
    std::printf("  %-10s sigma at 10 s %-10.3g 20 s %-10.3g 40 s %-10.3g\n",
                name.c_str(), at10.standard_errors[i], at20.standard_errors[i],
                end.standard_errors[i]);
    if (name.find("dr") == std::string::npos) continue;
    ++rudder;
    // At 10 s a rudder derivative rests on the rudder's noise-free zero
    // signal and the responses' noise alone (sigma of the order of the
    // derivative or more); the doublet must make it at least ten times
    // smaller.
    EXPECT_LT(10 * end.standard_errors[i], at10.standard_errors[i]) << name;
  }
  EXPECT_EQ(rudder, 3);  // Ldr', Ndr', Ydr*
}

// Two maneuvers stacked (synthetic short period with biases, 3-2-1-1s): the
// end of the second maneuver is the batch estimate of both; the biases Z0 and
// M0 act at zero frequency and are not estimated recursively.
TEST(RecursiveFrequencyEstimator, StacksManeuvers) {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/short_period_bias.yaml";
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  o.noise_sigma = {0.001, 0.002};
  o.segments = 2;
  o.duration_s = 25;
  const Experiment e = testing::MakeSyntheticExperiment(o);
  FrequencyEstimatorOptions f;
  f.min_frequency_hz = 0.1;
  f.max_frequency_hz = 2.0;
  ExpectEndsOnTheBatchEstimate(e, f);
  RecursiveFrequencyEquationError r(e.model, e.parameters);
  r.StartManeuver(e.segments[0].dt, AnalysisFrequencies(e.segments[0], f));
  const Eigen::VectorXd x = e.segments[0].measured_states.row(0).transpose();
  const Eigen::VectorXd u = e.segments[0].inputs.row(0).transpose();
  r.Update(x.data(), u.data());
  EXPECT_EQ(r.estimated().size(), 6u);  // all but Z0 and M0
  EXPECT_FALSE(r.Solve().usable);       // one sample: no equations yet
}

TEST(RecursiveFrequencyEstimator, RefusesWhatItCannotDo) {
  const ModelDefinition def = io::ParseModelFile(
      "states: {q: rad/s}\ninputs: {de: rad}\nparameters: {Mq: {value: -1}, "
      "Mde: {value: -2}}\n"
      "equations: [q_dot = Mq*q + Mde^2*de]\noutputs: {q: rad/s}\n",
      "nonlinear.yaml");
  const auto model = std::make_shared<const CompiledModel>(def);
  const ParameterSet p = ParameterSet::FromDeclarations(def.parameters);
  EXPECT_THROW(RecursiveFrequencyEquationError(model, p, FourierRule::kCubic),
               InputError);
  RecursiveFrequencyEquationError r(model, p);
  r.StartManeuver(0.02, Eigen::VectorXd::LinSpaced(10, 1.0, 10.0));
  const double x = 0.1, u = 0.05;
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              r.Update(&x, &u);
            }).find("linear in the free parameters"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid
