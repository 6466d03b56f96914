// A hand-written templated model (flightid/models/native_model.h) in place of
// the model file it transcribes: recorded onto the tape, the same simulation
// to the bit and the same fit; and the recording against the class evaluated
// directly.
#include "flightid/models/native_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "flightid/identify/internal/steady_state_filter.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "flightid/simulate/model_simulation.h"
#include "longitudinal_point_mass.h"
#include "point_mass_case.h"
#include "short_period.h"
#include "synthetic.h"
#include "test_util.h"

namespace flightid {
namespace {

using examples::ShortPeriod;

const char kModel[] = "datasets/models/short_period_bias.yaml";

std::shared_ptr<const CompiledModel> Native() {
  return std::make_shared<CompiledModel>(
      io::ReadModelFile(testing::SourcePath(kModel)),
      MakeNativeDynamics(ShortPeriod{}));
}

// Simulates the model from x0 over `inputs` with scalar T (Jets seeded on
// the first parameters), all outputs, row-major.
template <typename T>
std::vector<T> Simulate(const CompiledModel& model,
                        const Eigen::MatrixXd& inputs,
                        double dt,
                        const std::vector<double>& parameters,
                        const std::vector<double>& x0) {
  std::vector<T> p, x, w;
  for (size_t i = 0; i < parameters.size(); ++i) {
    p.push_back(T(parameters[i]));
    if constexpr (!std::is_same_v<T, double>) {
      if (i < static_cast<size_t>(T::DIMENSION)) p.back().v[i] = 1.0;
    }
  }
  for (double v : x0) x.push_back(T(v));
  std::vector<int> outputs;
  for (int j = 0; j < model.num_outputs(); ++j) outputs.push_back(j);
  std::vector<T> y(static_cast<size_t>(inputs.rows()) * outputs.size());
  EXPECT_EQ(SimulateOutputs(model, inputs, dt, InputInterpolation::kLinear,
                            p.data(), x.data(), outputs, w, y.data()),
            -1);
  return y;
}

// The recorded class runs the same instructions as the compiled file: the
// same bits, with doubles and with Jets (values and every derivative).
void ExpectSameSimulation(const CompiledModel& file,
                          const CompiledModel& native,
                          const Eigen::MatrixXd& inputs,
                          double dt,
                          const std::vector<double>& p,
                          const std::vector<double>& x0) {
  ASSERT_TRUE(native.has_tape()) << native.why_no_tape();
  ASSERT_EQ(native.is_affine(), file.is_affine());
  const auto a = Simulate<double>(file, inputs, dt, p, x0);
  const auto b = Simulate<double>(native, inputs, dt, p, x0);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "at " << i;
  using J = ceres::Jet<double, 8>;
  const auto c = Simulate<J>(file, inputs, dt, p, x0);
  const auto d = Simulate<J>(native, inputs, dt, p, x0);
  for (size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(c[i].a, d[i].a) << "at " << i;
    for (int k = 0; k < 8; ++k) ASSERT_EQ(c[i].v[k], d[i].v[k]) << "at " << i;
  }
}

TEST(NativeModel, SimulatesLikeTheModelFile) {
  const CompiledModel file(io::ReadModelFile(testing::SourcePath(kModel)));
  const auto native = Native();
  ASSERT_TRUE(native->is_native());
  // Recorded onto the tape: affine like the file, so both propagate the
  // transition matrices.
  ASSERT_TRUE(file.is_affine());
  const int samples = 500;
  Eigen::MatrixXd inputs(samples, 1);
  for (int k = 0; k < samples; ++k) inputs(k, 0) = 0.05 * std::sin(0.05 * k);
  ExpectSameSimulation(file, *native, inputs, 0.02,
                       {-0.009, -0.48, 0.10, 0.68, 0.48, -4.9, -2.0, -7.2},
                       {0.01, -0.02});
}

const char kPointMass[] = "datasets/models/longitudinal_point_mass.yaml";
// The point-mass class evaluated directly (the path of a class the tape
// refuses, and of every class before the recording).
struct DirectPointMass : examples::LongitudinalPointMass {
  static constexpr bool kRecordOnTape = false;
};
template <typename Model>
CompiledModel PointMass(Model model) {
  return CompiledModel(io::ReadModelFile(testing::SourcePath(kPointMass)),
                       MakeNativeDynamics(model));
}
// A 3-2-1-1 of elevator (rad) and thrust (N) about the trim, 10 Hz.
Eigen::MatrixXd PointMassInputs(int samples) {
  Eigen::MatrixXd u(samples, 2);
  for (int k = 0; k < samples; ++k) {
    const int step = k / 20;
    const double s = step == 0 ? 1.0 : step < 3 ? -1.0 : step < 5 ? 1.0 : 0.0;
    u(k, 0) = -0.02 + 0.02 * s;
    u(k, 1) = 8000.0 + 800.0 * s;
  }
  return u;
}

TEST(NativeModel, SimulatesTheNonlinearModelLikeItsFile) {
  const CompiledModel file(io::ReadModelFile(testing::SourcePath(kPointMass)));
  const CompiledModel native = PointMass(examples::LongitudinalPointMass{});
  ASSERT_FALSE(file.is_affine());  // Runge-Kutta stage by stage
  std::vector<double> p;
  for (const auto& d : file.definition().parameters) p.push_back(d.value);
  ExpectSameSimulation(file, native, PointMassInputs(300), 0.1, p,
                       {104.67, 0.05, 0.05, 0.0});
}

// The recorded tape against the class itself (evaluated directly, as before
// the recording). The tape runs the class's IEEE operations in its order, and
// with Jets the same products and sums as Ceres' operators (jet_tape.h); the
// two differ only where the tape rewrites an operation, a constant divided by
// a Jet or a power with a constant exponent (tape_recorder_test.cc covers
// those), and this class has neither: the same bits, doubles and Jets.
TEST(NativeModel, RecordedEqualsTheDirectEvaluation) {
  const CompiledModel recorded = PointMass(examples::LongitudinalPointMass{});
  const CompiledModel direct = PointMass(DirectPointMass{});
  ASSERT_TRUE(recorded.has_tape());
  ASSERT_FALSE(direct.has_tape());
  std::vector<double> p0;
  for (const auto& d : direct.definition().parameters) p0.push_back(d.value);
  using J = ceres::Jet<double, 8>;
  for (int trial = 0; trial < 20; ++trial) {
    const double s = 0.05 * (trial - 10);
    const double x[4] = {104.67 * (1 + s), 0.05 + 0.1 * s, 0.05 - 0.05 * s,
                         0.2 * s};
    const double u[2] = {-0.02 + 0.05 * s, 8000.0 * (1 - s)};
    std::vector<double> p = p0;
    for (size_t i = 0; i < p.size(); ++i) p[i] *= 1.0 + 0.3 * s;
    std::vector<double> wr(static_cast<size_t>(recorded.workspace_size())),
        wd(static_cast<size_t>(direct.workspace_size())), yr(7), yd(7);
    recorded.InitializeWorkspace(wr.data());
    direct.InitializeWorkspace(wd.data());
    recorded.Outputs(x, u, p.data(), wr.data(), yr.data());
    direct.Outputs(x, u, p.data(), wd.data(), yd.data());
    for (int j = 0; j < 7; ++j) EXPECT_EQ(yr[j], yd[j]) << "output " << j;
    std::vector<J> xj, uj, pj, wjr(wr.size()), wjd(wd.size()), yjr(7), yjd(7);
    for (int i = 0; i < 4; ++i) xj.push_back(J(x[i], i));
    for (int i = 0; i < 2; ++i) uj.push_back(J(u[i], 4 + i));
    for (size_t i = 0; i < p.size(); ++i)
      pj.push_back(J(p[i], static_cast<int>(i % 2 + 6)));
    recorded.InitializeWorkspace(wjr.data());
    direct.InitializeWorkspace(wjd.data());
    recorded.Outputs(xj.data(), uj.data(), pj.data(), wjr.data(), yjr.data());
    direct.Outputs(xj.data(), uj.data(), pj.data(), wjd.data(), yjd.data());
    for (int j = 0; j < 7; ++j) {
      EXPECT_EQ(yjr[j].a, yjd[j].a) << "output " << j;
      for (int k = 0; k < 8; ++k) {
        EXPECT_EQ(yjr[j].v[k], yjd[j].v[k])
            << "output " << j << ", derivative " << k;
      }
    }
  }
}

// Filter error linearizes a nonlinear model by nested Jets over its tape
// (TapeOutputs): the recorded class has one, and the same instructions give
// the file's values and first and second derivatives to the bit.
TEST(NativeModel, NestedJetsOverTheRecordedTape) {
  const CompiledModel file(io::ReadModelFile(testing::SourcePath(kPointMass)));
  const CompiledModel native = PointMass(examples::LongitudinalPointMass{});
  using Inner = ceres::Jet<double, 4>;
  using J = internal::SecondJet<Inner, 4>;
  std::vector<J> x, p, y1(7), y2(7), xdot1(4), xdot2(4);
  const double x0[4] = {104.67, 0.05, 0.05, 0.01}, u[2] = {-0.02, 8000.0};
  for (int i = 0; i < 4; ++i) {
    x.push_back(J(Inner(x0[i], i)));
    x.back().v[i] = Inner(1.0);
  }
  for (const auto& d : file.definition().parameters) {
    p.push_back(J(Inner(d.value)));
  }
  for (int i = 0; i < 4; ++i) p[static_cast<size_t>(i)].a.v[i] = 1.0;
  std::vector<J> w1(static_cast<size_t>(file.workspace_size())),
      w2(static_cast<size_t>(native.workspace_size()));
  file.InitializeWorkspace(w1.data());
  native.InitializeWorkspace(w2.data());
  file.TapeOutputs(x.data(), u, p.data(), w1.data(), y1.data(), xdot1.data());
  native.TapeOutputs(x.data(), u, p.data(), w2.data(), y2.data(), xdot2.data());
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(y1[j].a.a, y2[j].a.a) << "output " << j;
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(y1[j].a.v[k], y2[j].a.v[k]) << "output " << j;
      EXPECT_EQ(y1[j].v[k].a, y2[j].v[k].a) << "output " << j;
      for (int l = 0; l < 4; ++l)
        EXPECT_EQ(y1[j].v[k].v[l], y2[j].v[k].v[l]) << "output " << j;
    }
  }
}

// Output error on a synthetic flight of the model file, then with `native` in
// its place.
void ExpectSameFit(Experiment e, std::shared_ptr<const CompiledModel> native) {
  const FitSummary file = EstimateOutputError(e, OutputErrorOptions());
  e.model = std::move(native);
  const FitSummary fit = EstimateOutputError(e, OutputErrorOptions());
  ASSERT_TRUE(file.converged() && fit.converged()) << fit.FullReport();
  ASSERT_EQ(file.estimates.size(), fit.estimates.size());
  for (size_t i = 0; i < file.estimates.size(); ++i) {
    const auto& f = file.estimates[i];
    const auto& n = fit.estimates[i];
    // The same optimum: agreement far inside the statistical uncertainty (the
    // solver stops at a relative cost change of 1e-12).
    EXPECT_NEAR(n.value, f.value, 1e-4 * f.standard_error) << f.name;
    EXPECT_NEAR(n.standard_error, f.standard_error, 1e-4 * f.standard_error)
        << f.name;
  }
}

TEST(NativeModel, FitsLikeTheModelFile) {
  testing::SyntheticOptions o;
  o.model_file = kModel;
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  for (double v : o.truth) o.start.push_back(1.2 * v);
  o.noise_sigma = {0.0015, 0.003};
  o.seed = 3;
  ExpectSameFit(testing::MakeSyntheticExperiment(o), Native());
}

// The nonlinear point-mass case of the benchmarks (examples/cpp/
// point_mass_case.h: 600 samples, 11 coefficients, 7 outputs), start 10 % off,
// through the C++ class.
TEST(NativeModel, FitsTheNonlinearModelLikeItsFile) {
  ExpectSameFit(MakeSyntheticExperiment(
                    bench::PointMass600(testing::SourcePath("."), 1.1)),
                std::make_shared<const CompiledModel>(
                    PointMass(examples::LongitudinalPointMass{})));
}

}  // namespace
}  // namespace flightid
