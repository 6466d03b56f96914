// The nonlinear longitudinal point-mass model
// (datasets/models/longitudinal_point_mass.yaml): its trim, and output error on
// a synthetic flight of it.
#include <gtest/gtest.h>

#include <cmath>

#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

const char kModel[] = "datasets/models/longitudinal_point_mass.yaml";
// The trim point the model file's parameters were chosen for.
const std::vector<double> kTrimState = {104.67, 0.05, 0.05, 0.0};
const std::vector<double> kTrimInput = {-0.02, 8000.0};

TEST(LongitudinalPointMass, ParametersTrimTheAircraft) {
  const CompiledModel model(io::ReadModelFile(testing::SourcePath(kModel)));
  ASSERT_FALSE(model.is_affine());
  std::vector<double> p, w(static_cast<size_t>(model.workspace_size())),
      xdot(4);
  for (const auto& d : model.definition().parameters) p.push_back(d.value);
  model.InitializeWorkspace(w.data());
  model.Derivatives(kTrimState.data(), kTrimInput.data(), p.data(), w.data(),
                    xdot.data());
  // CD0 and CL0 are printed to 6 digits: a coefficient error below 5e-8 gives
  // |V'| < 5e-8 qbar S / m = 1e-6 m/s^2 and |alpha'| < 1e-8 rad/s; Cm trims
  // exactly.
  EXPECT_LT(std::abs(xdot[0]), 1e-6);
  EXPECT_LT(std::abs(xdot[1]), 1e-8);
  EXPECT_EQ(xdot[2], 0.0);
  EXPECT_LT(std::abs(xdot[3]), 1e-12);
}

// 60 s at 10 Hz (600 samples), elevator 3-2-1-1 and a thrust 3-2-1-1, all
// seven outputs with noise, start values 20 % off: each of the 11 estimates
// within 3 standard errors of the truth.
testing::SyntheticOptions Flight(unsigned seed, double start_factor) {
  testing::SyntheticOptions o;
  o.model_file = kModel;
  const ModelDefinition d = io::ReadModelFile(testing::SourcePath(kModel));
  for (const auto& p : d.parameters) {
    o.truth.push_back(p.value);
    o.start.push_back(start_factor * p.value);
  }
  // V alpha theta q qdot ax az
  o.noise_sigma = {0.1, 0.001, 0.001, 0.001, 0.005, 0.05, 0.05};
  o.duration_s = 59.9;
  o.dt = 0.1;
  o.seed = seed;
  o.amplitude = 0.02;              // rad of elevator
  o.input_scale = {1.0, 40000.0};  // thrust steps of 0.02 x 40000 = 800 N
  o.initial_state = kTrimState;
  o.input_offset = kTrimInput;
  return o;
}

TEST(LongitudinalPointMass, OutputErrorRecoversTheCoefficients) {
  const testing::SyntheticOptions o = Flight(1, 1.2);
  const Experiment e = testing::MakeSyntheticExperiment(o);
  ASSERT_EQ(e.segments[0].samples(), 600);
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(s.converged()) << s.FullReport();
  for (size_t i = 0; i < o.truth.size(); ++i) {
    const auto& est = s.estimates[i];
    EXPECT_LT(std::abs(est.value - o.truth[i]), 3.0 * est.standard_error)
        << est.name << " = " << est.value << " +- " << est.standard_error
        << ", truth " << o.truth[i];
    std::printf("  %-5s truth %-10.6g estimate %-10.6g sigma %-9.3g (%+.2f)\n",
                est.name.c_str(), o.truth[i], est.value, est.standard_error,
                (est.value - o.truth[i]) / est.standard_error);
  }
}

}  // namespace
}  // namespace flightid
