// A hand-written templated model (flightid/models/native_model.h) in place of
// the model file it transcribes: the same simulation and the same fit.
#include "flightid/models/native_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "flightid/simulate/model_simulation.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

// datasets/models/short_period_bias.yaml, by hand.
struct ShortPeriod {
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = p[0] + p[1] * x[0] + (1.0 + p[2]) * x[1] + p[3] * u[0];
    xdot[1] = p[4] + p[5] * x[0] + p[6] * x[1] + p[7] * u[0];
  }
  template <typename T>
  void Outputs(const T* x, const T*, const T*, const T*, T* y) const {
    y[0] = x[0];
    y[1] = x[1];
  }
};

const char kModel[] = "datasets/models/short_period_bias.yaml";

std::shared_ptr<const CompiledModel> Native() {
  return std::make_shared<CompiledModel>(
      io::ReadModelFile(testing::SourcePath(kModel)),
      MakeNativeDynamics(ShortPeriod{}));
}

TEST(NativeModel, SimulatesLikeTheModelFile) {
  const CompiledModel file(io::ReadModelFile(testing::SourcePath(kModel)));
  const auto native = Native();
  ASSERT_TRUE(native->is_native());
  ASSERT_FALSE(native->is_affine());  // stage-by-stage Runge-Kutta
  ASSERT_TRUE(file.is_affine());      // transition matrices
  const int samples = 500;
  Eigen::MatrixXd inputs(samples, 1);
  for (int k = 0; k < samples; ++k) inputs(k, 0) = 0.05 * std::sin(0.05 * k);
  const std::vector<double> p = {-0.009, -0.48, 0.10, 0.68,
                                 0.48,   -4.9,  -2.0, -7.2};
  const std::vector<double> x0 = {0.01, -0.02};
  std::vector<double> a(2 * samples), b(2 * samples), w1, w2;
  ASSERT_EQ(SimulateOutputs(file, inputs, 0.02, InputInterpolation::kLinear,
                            p.data(), x0.data(), {0, 1}, w1, a.data()),
            -1);
  ASSERT_EQ(SimulateOutputs(*native, inputs, 0.02, InputInterpolation::kLinear,
                            p.data(), x0.data(), {0, 1}, w2, b.data()),
            -1);
  // Both are the same RK4 scheme; they differ by the order of rounding only.
  double scale = 0.0;
  for (double v : a) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < a.size(); ++i)
    ASSERT_NEAR(a[i], b[i], 1e-13 * scale) << "at " << i;
}

TEST(NativeModel, FitsLikeTheModelFile) {
  testing::SyntheticOptions o;
  o.model_file = kModel;
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  for (double v : o.truth) o.start.push_back(1.2 * v);
  o.noise_sigma = {0.0015, 0.003};
  o.seed = 3;
  Experiment e = testing::MakeSyntheticExperiment(o);
  const FitSummary file = EstimateOutputError(e, OutputErrorOptions());
  e.model = Native();
  const FitSummary native = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(file.converged() && native.converged()) << native.FullReport();
  for (size_t i = 0; i < o.truth.size(); ++i) {
    const auto& f = file.estimates[i];
    const auto& n = native.estimates[i];
    // The same optimum: agreement far inside the statistical uncertainty (the
    // solver stops at a relative cost change of 1e-12).
    EXPECT_NEAR(n.value, f.value, 1e-4 * f.standard_error) << f.name;
    EXPECT_NEAR(n.standard_error, f.standard_error, 1e-4 * f.standard_error)
        << f.name;
  }
}

}  // namespace
}  // namespace flightid
