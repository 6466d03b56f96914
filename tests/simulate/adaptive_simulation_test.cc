// The adaptive Dormand-Prince integrator (flightid/simulate/
// adaptive_simulation.h): its error follows the tolerance where a fixed RK4
// step cannot, it agrees with a converged RK4 on the nonlinear 6-DOF model,
// and a solution that blows up ends the run at the sample where it does.
#include "flightid/simulate/adaptive_simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/io/model_file.h"
#include "test_util.h"

namespace flightid {
namespace {

// x'' = -w^2 x, x(0) = 1: x = cos(w t).
constexpr char kOscillator[] = R"(
name: oscillator
states: {x: m, v: m/s}
inputs: {f: m/s^2}
parameters: {w: {value: 2.0, unit: 1/s}}
equations:
  - x_dot = v
  - v_dot = -w^2*x + f
outputs: {x: m}
)";

std::vector<double> Fly(const CompiledModel& model,
                        double dt,
                        int samples,
                        std::vector<double> x0,
                        bool adaptive,
                        double tolerance,
                        int* failed_at = nullptr,
                        AdaptiveStepStatistics* stats = nullptr) {
  const Eigen::MatrixXd inputs =
      Eigen::MatrixXd::Zero(samples, model.num_inputs());
  std::vector<double> p;
  for (const auto& q : model.definition().parameters) p.push_back(q.value);
  std::vector<double> y(static_cast<size_t>(samples), NAN), workspace;
  AdaptiveStepOptions options;
  options.relative_tolerance = options.absolute_tolerance = tolerance;
  auto sink = [&](Eigen::Index k, const double* yk) { y[k] = yk[0]; };
  const int bad =
      adaptive ? SimulateModelAdaptive(
                     model, inputs, dt, InputInterpolation::kLinear, p.data(),
                     x0.data(), {0}, options, workspace, sink, stats)
               : SimulateModel(model, inputs, dt, InputInterpolation::kLinear,
                               p.data(), x0.data(), {0}, workspace, sink,
                               static_cast<double*>(nullptr), false);
  if (failed_at) *failed_at = bad;
  return y;
}

double MaxError(const std::vector<double>& y, double dt) {
  double e = 0;
  for (size_t k = 0; k < y.size(); ++k)
    e = std::max(e, std::abs(y[k] - std::cos(2.0 * k * dt)));
  return e;
}

TEST(AdaptiveSimulation, ErrorFollowsTheTolerance) {
  const CompiledModel model(io::ParseModelFile(kOscillator, "oscillator.yaml"));
  // Samples 0.5 s apart (a sixth of the period): RK4 at that step errs by
  // percents over 20 periods; the adaptive pair subdivides.
  const double dt = 0.5;
  const int n = 125;
  const double rk4 = MaxError(Fly(model, dt, n, {1, 0}, false, 0), dt);
  EXPECT_GT(rk4, 1e-2);
  double previous = 1.0;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    AdaptiveStepStatistics stats;
    const double e =
        MaxError(Fly(model, dt, n, {1, 0}, true, tol, nullptr, &stats), dt);
    // The global error of a well-conditioned problem stays within a small
    // multiple of the local tolerance times the number of steps.
    EXPECT_LT(e, 100 * tol * static_cast<double>(stats.accepted)) << tol;
    EXPECT_LT(e, previous) << tol;     // tighter tolerance, smaller error
    EXPECT_GT(stats.accepted, n - 1);  // it subdivides the sample interval
    previous = e;
  }
  EXPECT_LT(previous, 1e-7);
}

TEST(AdaptiveSimulation, AgreesWithConvergedRk4OnTheSixDofModel) {
  const CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  const int n = 401;  // 8 s at 50 Hz, with an aileron doublet and elevator
  const double dt = 0.02, V = 104.67, a = 0.05;
  Eigen::MatrixXd inputs = Eigen::MatrixXd::Zero(n, model.num_inputs());
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    inputs(k, 0) = -0.02 + (t > 1 && t < 2 ? 0.02 : 0.0);  // de
    inputs(k, 1) = t > 1 && t < 2 ? 0.05 : (t < 3 ? -0.05 * (t >= 2) : 0);
    inputs(k, 3) = 8000;  // FE
  }
  std::vector<double> p, x0(12, 0.0);
  for (const auto& q : model.definition().parameters) p.push_back(q.value);
  x0[0] = V * std::cos(a), x0[2] = V * std::sin(a), x0[7] = a;
  std::vector<int> outputs;
  for (int j = 0; j < model.num_outputs(); ++j) outputs.push_back(j);
  const int ny = model.num_outputs();
  std::vector<double> adaptive(static_cast<size_t>(n * ny)), workspace;
  AdaptiveStepOptions options;
  options.relative_tolerance = options.absolute_tolerance = 1e-11;
  ASSERT_EQ(
      SimulateModelAdaptive(model, inputs, dt, InputInterpolation::kLinear,
                            p.data(), x0.data(), outputs, options, workspace,
                            [&](Eigen::Index k, const double* y) {
                              std::copy(y, y + ny, adaptive.data() + k * ny);
                            }),
      -1);
  // RK4 at dt/16 with the inputs interpolated linearly onto the fine grid:
  // the same problem, error ~ (dt/16)^4 x the fifth derivative, below 1e-9.
  const int f = 16, nf = (n - 1) * f + 1;
  Eigen::MatrixXd fine(nf, model.num_inputs());
  for (int k = 0; k < nf; ++k) {
    const int i = std::min(k / f, n - 2);
    const double s = static_cast<double>(k - i * f) / f;
    fine.row(k) = (1 - s) * inputs.row(i) + s * inputs.row(i + 1);
  }
  std::vector<double> rk4(static_cast<size_t>(nf * ny));
  ASSERT_EQ(
      SimulateOutputs(model, fine, dt / f, InputInterpolation::kLinear,
                      p.data(), x0.data(), outputs, workspace, rk4.data()),
      -1);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < ny; ++j) {
      const double a_kj = adaptive[static_cast<size_t>(k * ny + j)],
                   r_kj = rk4[static_cast<size_t>(k * f * ny + j)];
      EXPECT_NEAR(a_kj, r_kj, 1e-7 * (1 + std::abs(r_kj)))
          << model.definition().outputs[static_cast<size_t>(j)].name
          << " at t = " << k * dt;
    }
  }
}

TEST(AdaptiveSimulation, BlowUpEndsTheRunWhereItHappens) {
  // x' = x^2, x(0) = 1/1.05: x = 1 / (1.05 - t), infinite at t = 1.05.
  const CompiledModel model(io::ParseModelFile(R"(
name: blowup
states: {x: "-"}
inputs: {f: 1/s}
equations:
  - x_dot = x^2 + f
outputs: {x: "-"}
)",
                                               "blowup.yaml"));
  int failed_at = -1;
  const std::vector<double> y =
      Fly(model, 0.1, 30, {1 / 1.05}, true, 1e-8, &failed_at);
  // The step size collapses approaching t = 1.05: sample 11 (t = 1.1) is the
  // first one not reached.
  EXPECT_EQ(failed_at, 11);
  EXPECT_NEAR(y[5], 1 / 0.55, 1e-6);   // x(0.5)
  EXPECT_NEAR(y[10], 1 / 0.05, 1e-5);  // x(1.0)
}

}  // namespace
}  // namespace flightid
