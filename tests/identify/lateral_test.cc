// Output error on a synthetic lateral-directional flight: the NT-33A primed
// body-axis model (datasets/models/nt33a_lateral_body_primed.yaml), aileron
// and rudder 3-2-1-1s, five outputs with noise and biased start values.
#include <gtest/gtest.h>

#include <cmath>

#include "flightid/identify/output_error.h"
#include "synthetic.h"

namespace flightid {
namespace {

// The NT-33A lateral derivatives of NASA CR-2144 flight condition 1, Table
// II-7 (datasets/aircraft/nt33a/derivatives.csv; all per second, so SI as
// printed), in the model file's parameter order; Yda_star is fixed at 0.
const std::vector<double> kTruth = {-0.125, -5.49,  -2.03, 0.641,   0.667,
                                    -0.116, -0.207, 6.01,  -0.0125, 0.0286,
                                    -1.24,  0.0295, 0.0};

TEST(LateralOutputError, RecoversThePrimedDerivativesWithin3Sigma) {
  testing::SyntheticOptions o;
  o.model_file = "datasets/models/nt33a_lateral_body_primed.yaml";
  o.truth = kTruth;
  for (double v : kTruth) o.start.push_back(0.7 * v);  // 30 % off
  // beta p r phi (rad, rad/s) and ay (m/s^2)
  o.noise_sigma = {0.001, 0.002, 0.001, 0.001, 0.02};
  o.duration_s = 30.0;
  o.dt = 0.02;
  o.seed = 17;
  o.segments = 2;
  const Experiment e = testing::MakeSyntheticExperiment(o);
  const FitSummary s = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(s.converged()) << s.FullReport();
  for (size_t i = 0; i + 1 < kTruth.size(); ++i) {  // the last one is fixed
    const auto& est = s.estimates[i];
    EXPECT_LT(std::abs(est.value - kTruth[i]), 3.0 * est.standard_error)
        << est.name << " = " << est.value << " +- " << est.standard_error
        << ", truth " << kTruth[i];
    std::printf("  %-9s truth %-9.4g estimate %-10.5g sigma %-9.3g (%+.2f)\n",
                est.name.c_str(), kTruth[i], est.value, est.standard_error,
                (est.value - kTruth[i]) / est.standard_error);
  }
  // R from 2 x 1501 samples: relative standard error sqrt(2/3002) = 2.6 %.
  for (int j = 0; j < 5; ++j) {
    const double sigma = o.noise_sigma[static_cast<size_t>(j)];
    EXPECT_NEAR(s.noise_variance[j] / (sigma * sigma), 1.0, 4 * 0.026) << j;
  }
}

}  // namespace
}  // namespace flightid
