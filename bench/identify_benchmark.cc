// Identification speed: the cases of issue #5 and the model-file evaluation
// of issue #4.
//  - BM_FitLongitudinal6000: NT-33A 4-state longitudinal model file, 10 free
//    parameters, one maneuver of 6000 samples (100 Hz, 60 s), 4 outputs,
//    start 30 % off.
//  - BM_FitNonlinearHardStart: the point-mass model from the textbook-hard
//    start of issue 20, both noise schedules.
//  - BM_FitAttas: the ATTAS short period, real data (skipped without
//    ../shared).
//  - BM_FitLateralPrBetaInput: lateral p-r model, beta as input, 2 x 1500
//    samples, 12 parameters.
//  - BM_FitSamples: one maneuver, 10^3 .. 10^6 samples (cost linear in N).
//  - BM_FitManeuvers: 1 .. 100 maneuvers of 500 samples with per-maneuver
//    initial states.
//  - BM_Instructions: the headline fits to count under callgrind.
//  - BM_Batch: `flightid batch` of 8 fits on one and on two cores.
//  - BM_ModelFile / BM_NativeModel / BM_NativeDirect / BM_HandWritten: one
//    evaluation of the short-period dynamics, double and Jet.
//  - BM_Simulate / BM_SimulateHandWritten: 6000 RK4 steps of it, double and
//    Jet.
//  - BM_SimulatePointMass, BM_FitShortPeriod, BM_FitPointMass: the same
//    equations as a model file and as a C++ class (issue #20: within 1.5x):
//    0 model file, 1 C++ class (recorded onto the tape), 2 the class
//    evaluated directly (as every class was before the recording).
// The fits also report their peak heap against their Jacobian (CountMemory).
#include <benchmark/benchmark.h>
#include <ceres/jet.h>
#include <valgrind/callgrind.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <type_traits>

#include "flightid/identify/output_error.h"
#include "flightid/identify/synthetic_experiment.h"
#include "flightid/io/model_file.h"
#include "flightid/models/native_model.h"
#include "flightid/pipeline/batch_pipeline.h"
#include "flightid/simulate/model_simulation.h"
#include "heap_tracker.h"
#include "longitudinal_point_mass.h"
#include "point_mass_case.h"
#include "short_period.h"

namespace {

std::string Source(const std::string& p) {
  return std::string(FLIGHTID_SOURCE_DIR) + "/" + p;
}

flightid::Experiment Longitudinal(int samples,
                                  double dt,
                                  int segments,
                                  bool estimate_x0) {
  flightid::SyntheticExperimentOptions o;
  o.model = flightid::io::ReadModelFile(
      Source("datasets/models/nt33a_longitudinal_body.yaml"));
  o.model.outputs.pop_back();  // u, alpha, q, theta: 4 outputs
  // CR-2144 NT-33A values in SI (datasets/aircraft/nt33a/derivatives.csv).
  o.truth = {-0.0391,     0.0815, -0.248,   -0.936,   0.00104331,
             -0.0271325,  -0.694, 0.157277, -4.08432, -4.19,
             -0.00498688, 0.0,    0.0};
  for (size_t i = 0; i < o.truth.size(); ++i)
    o.start.push_back(i < 10 ? 1.3 * o.truth[i] : o.truth[i]);
  o.noise_sigma = {0.1, 0.001, 0.001, 0.001};
  o.dt = dt;
  o.duration_s = (samples - 1) * dt;
  o.segments = segments;
  o.estimate_initial_state = estimate_x0;
  o.amplitude = 0.03;
  return flightid::MakeSyntheticExperiment(o);
}

// The memory of one more fit, outside the timed loop (issue #7: a fit within 2x
// the size of its Jacobian): heap_MB the peak heap the fit held beyond its
// input (bench/heap_tracker.h), jacobian_MB the nonzeros of the output-error
// Jacobian, sum over segments of samples x fitted outputs x (free model
// parameters + that segment's own unknowns) x 8 bytes.
void CountMemory(benchmark::State& state,
                 const flightid::Experiment& e,
                 const flightid::OutputErrorOptions& options) {
  int64_t peak = 0;
  flightid::FitSummary s;
  {
    flightid::bench::HeapTracker tracker;
    s = flightid::EstimateOutputError(e, options);
    peak = tracker.PeakBytes();
  }
  int shared = 0;
  for (const auto& est : s.estimates)
    shared += est.free && est.kind == flightid::ParameterKind::kModel;
  double jacobian = 0;
  for (const auto& seg : e.segments) {
    int local = static_cast<int>(seg.bias_outputs.size());
    for (bool f : seg.initial_state_free) local += f;
    jacobian += 8.0 * seg.samples() *
                static_cast<double>(e.fit_outputs.size()) * (shared + local);
  }
  state.counters["heap_MB"] = static_cast<double>(peak) / 1e6;
  state.counters["jacobian_MB"] = jacobian / 1e6;
  state.counters["heap/jacobian"] = static_cast<double>(peak) / jacobian;
}

void Fit(benchmark::State& state,
         const flightid::Experiment& e,
         const flightid::OutputErrorOptions& options) {
  bool converged = true;
  for (auto _ : state) {
    const auto s = flightid::EstimateOutputError(e, options);
    converged = converged && s.converged();
    benchmark::DoNotOptimize(s.estimates.size());
  }
  if (!converged) state.SkipWithError("a fit did not converge");
  CountMemory(state, e, options);
}

void Fit(benchmark::State& state,
         const flightid::Experiment& e,
         int threads = 1) {
  flightid::OutputErrorOptions options;
  options.solver.num_threads = threads;
  Fit(state, e, options);
}

// The noise schedule of arg `schedule` (0 the default kAuto, 1 kRelaxation,
// 2 kGaussNewton), and a label with the schedule that ran, the solver
// iterations and det R of a fit with them.
flightid::OutputErrorOptions WithSchedule(benchmark::State& state,
                                          const flightid::Experiment& e,
                                          int64_t schedule) {
  flightid::OutputErrorOptions options;
  options.schedule = schedule == 1   ? flightid::NoiseSchedule::kRelaxation
                     : schedule == 2 ? flightid::NoiseSchedule::kGaussNewton
                                     : flightid::NoiseSchedule::kAuto;
  const auto s = flightid::EstimateOutputError(e, options);
  char det[32];
  std::snprintf(det, sizeof(det), "%.9e", s.noise_variance.prod());
  const bool gauss_newton = s.message.find("Gauss-Newton") != std::string::npos;
  state.SetLabel(std::string(gauss_newton ? "gauss-newton" : "relaxation") +
                 ", " + std::to_string(s.solver_iterations) + " iterations, " +
                 std::to_string(s.relaxations) + " R updates, det R " + det);
  state.counters["iterations"] = s.solver_iterations;
  return options;
}

void BM_FitLongitudinal6000(benchmark::State& state) {
  Fit(state, Longitudinal(6000, 0.01, 1, false));
}
BENCHMARK(BM_FitLongitudinal6000)->Unit(benchmark::kMillisecond);

// The nonlinear longitudinal point-mass model file
// (datasets/models/longitudinal_point_mass.yaml), 11 free coefficients, 600
// samples (60 s at 10 Hz), 7 outputs, elevator and thrust 3-2-1-1, start values
// 5, 10 and 20 % off (20 %: the case of
// tests/identify/nonlinear_model_test.cc), under the noise schedule of the
// second arg (WithSchedule).
void BM_FitNonlinear600(benchmark::State& state) {
  const flightid::Experiment e =
      flightid::MakeSyntheticExperiment(flightid::bench::PointMass600(
          FLIGHTID_SOURCE_DIR, 0.01 * static_cast<double>(state.range(0))));
  Fit(state, e, WithSchedule(state, e, state.range(1)));
}
BENCHMARK(BM_FitNonlinear600)
    ->ArgsProduct({{105, 110, 120}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

// The same flight from the textbook-hard start of issue 20: each coefficient
// (CD0 CDV CDa CL0 CLV CLa Cm0 CmV Cma Cmq Cmde) times these factors; the
// arg is the schedule (WithSchedule: 0 the default, which takes Gauss-Newton
// with R re-estimated at every iterate from here, 1 the relaxation, 2
// Gauss-Newton).
flightid::Experiment HardStart() {
  const double kFactors[] = {0.05, -0.15, 2.9, 1.55,  0.72, 1.67,
                             0.37, -1.36, 0.5, 0.955, 0.69};
  flightid::SyntheticExperimentOptions o =
      flightid::bench::PointMass600(FLIGHTID_SOURCE_DIR, 1.0);
  for (size_t i = 0; i < o.start.size(); ++i) o.start[i] *= kFactors[i];
  return flightid::MakeSyntheticExperiment(o);
}

// The second arg is the threads of the fit: 2, both cores of the machine,
// is what `flightid fit` uses there (the one segment's sensitivities as two
// half-width simulations at once, SegmentCost::set_column_threads).
void BM_FitNonlinearHardStart(benchmark::State& state) {
  const flightid::Experiment e = HardStart();
  flightid::OutputErrorOptions options = WithSchedule(state, e, state.range(0));
  options.solver.num_threads = static_cast<int>(state.range(1));
  Fit(state, e, options);
}
BENCHMARK(BM_FitNonlinearHardStart)
    ->ArgNames({"schedule", "threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({0, 2})
    ->Unit(benchmark::kMillisecond);

void BM_FitAttas(benchmark::State& state) {
  const std::string exp =
      Source("datasets/experiments/attas-short-period/experiment.yaml");
  if (!std::filesystem::exists(
          Source("../shared/flight-data/attas-short-period/attas_elv1.csv"))) {
    state.SkipWithError("../shared/flight-data is absent");
    return;
  }
  const flightid::Experiment e = flightid::LoadExperiment(exp);
  auto options = flightid::OutputErrorOptions::From(e.spec.fit, e);
  // Arg: the threads (2: the two maneuvers at once, as `flightid fit` here).
  options.solver.num_threads = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        flightid::EstimateOutputError(e, options).estimates.size());
  CountMemory(state, e, options);
}
BENCHMARK(BM_FitAttas)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);

// The lateral p-r model with sideslip as a measured input
// (datasets/models/lateral_pr_beta_input.yaml; Klein & Morelli 2006, sec.
// 6.5): 12 primed derivatives and biases, 2 maneuvers x 1500 samples at 25 Hz
// (60 s), outputs p, r, pdot, rdot, start values 20 % off (the zero ones at
// zero).
flightid::Experiment LateralPrBetaInput() {
  flightid::SyntheticExperimentOptions o;
  o.model = flightid::io::ReadModelFile(
      Source("datasets/models/lateral_pr_beta_input.yaml"));
  for (const auto& p : o.model.parameters) {
    o.truth.push_back(p.value);
    o.start.push_back(1.2 * p.value);
  }
  o.noise_sigma = {0.001, 0.001, 0.01, 0.01};
  o.segments = 2;
  o.dt = 0.04;
  o.duration_s = 1499 * 0.04;
  return flightid::MakeSyntheticExperiment(o);
}

void BM_FitLateralPrBetaInput(benchmark::State& state) {
  const flightid::Experiment e = LateralPrBetaInput();
  const auto s =
      flightid::EstimateOutputError(e, flightid::OutputErrorOptions());
  state.SetLabel(std::to_string(s.solver_iterations) + " iterations");
  Fit(state, e, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_FitLateralPrBetaInput)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);

// Instruction counts of the headline fits, which do not drift with the load of
// a shared machine as wall times do: exactly kInstructionFits fits of case
// arg (0 hard start, 1 ATTAS, 2 lateral p-r), with callgrind collecting only
// inside them when run as
//   valgrind --tool=callgrind --collect-atstart=no identify_benchmark
//       --benchmark_filter=BM_Instructions/<arg>
// (bench/run.sh divides the total by kInstructionFits). Outside valgrind the
// client requests do nothing.
constexpr int kInstructionFits = 5;
void BM_Instructions(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const std::string attas =
      Source("datasets/experiments/attas-short-period/experiment.yaml");
  if (which == 1 &&
      !std::filesystem::exists(
          Source("../shared/flight-data/attas-short-period/attas_elv1.csv"))) {
    state.SkipWithError("../shared/flight-data is absent");
    return;
  }
  const flightid::Experiment e = which == 0   ? HardStart()
                                 : which == 1 ? flightid::LoadExperiment(attas)
                                              : LateralPrBetaInput();
  // The options of the timed cases above.
  const auto options = which == 1
                           ? flightid::OutputErrorOptions::From(e.spec.fit, e)
                           : flightid::OutputErrorOptions();
  for (auto _ : state) {
    CALLGRIND_TOGGLE_COLLECT;
    for (int i = 0; i < kInstructionFits; ++i)
      benchmark::DoNotOptimize(
          flightid::EstimateOutputError(e, options).estimates.size());
    CALLGRIND_TOGGLE_COLLECT;
  }
}
BENCHMARK(BM_Instructions)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

void BM_FitSamples(benchmark::State& state) {
  Fit(state, Longitudinal(static_cast<int>(state.range(0)), 0.01, 1, false));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FitSamples)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

void BM_FitManeuvers(benchmark::State& state) {
  Fit(state, Longitudinal(500, 0.02, static_cast<int>(state.range(0)), true));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FitManeuvers)
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

// The same on every core: Ceres evaluates the maneuvers' residual blocks in
// parallel (solver.num_threads; `flightid fit` sets it for multi-maneuver
// fits). Wall time, not CPU time, is what the user waits for.
void BM_FitManeuversAllCores(benchmark::State& state) {
  Fit(state, Longitudinal(500, 0.02, static_cast<int>(state.range(0)), true),
      static_cast<int>(std::thread::hardware_concurrency()));
}
BENCHMARK(BM_FitManeuversAllCores)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// `flightid batch` (flightid/pipeline/batch_pipeline.h): 8 fits of the
// bundled NT-33A longitudinal experiment (1501 samples, 10 derivatives, the
// three output files each) with arg fits at once. The speed-up is the ratio of
// /1 to /2 (wall time); each iteration starts from empty output folders.
void BM_Batch(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() /
      ("flightid_bench_batch_" + std::to_string(state.range(0)));
  std::vector<flightid::BatchRow> rows;
  for (int i = 0; i < 8; ++i) {
    flightid::BatchRow row;
    row.experiment =
        Source("datasets/experiments/nt33a-longitudinal/experiment.yaml");
    row.out = (dir / ("fit" + std::to_string(i))).string();
    row.line = i + 2;
    rows.push_back(row);
  }
  flightid::BatchOptions options;
  options.jobs = static_cast<int>(state.range(0));
  int failed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    fs::create_directories(dir);
    state.ResumeTiming();
    failed += flightid::RunBatch(rows, options).failed();
  }
  fs::remove_all(dir);
  if (failed > 0) state.SkipWithError("a fit of the batch failed");
}
BENCHMARK(BM_Batch)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The short-period dynamics, from the model file and hand-written
// (examples/cpp/short_period.h).
using flightid::examples::ShortPeriod;
template <typename T>
void HandWritten(const T* x, const T* u, const T* p, T* xdot) {
  ShortPeriod().Derivatives(x, u, p, xdot);
}

// A C++ class evaluated directly: the path of a class the tape refuses
// (flightid/models/internal/tape_recorder.h), and of all before it.
template <typename Model>
struct Direct : Model {
  static constexpr bool kRecordOnTape = false;
};

flightid::ModelDefinition ShortPeriodDefinition() {
  return flightid::io::ReadModelFile(
      Source("datasets/models/short_period_bias.yaml"));
}

// One evaluation of x' = f(x, u) as the simulation makes it: parameters bound
// once per run, then f at each Runge-Kutta stage.
template <typename T>
void Evaluate(benchmark::State& state, const flightid::CompiledModel& model) {
  std::vector<T> w(static_cast<size_t>(model.workspace_size())), p(8);
  model.InitializeWorkspace(w.data());
  for (int i = 0; i < 8; ++i) p[static_cast<size_t>(i)] = T(0.1 * (i + 1));
  model.BindParameters(p.data(), w.data());
  T x[2] = {T(0.03), T(0.01)}, u[1] = {T(0.02)}, xdot[2];
  for (auto _ : state) {
    model.BoundDerivatives(x, u, w.data(), xdot);
    benchmark::DoNotOptimize(xdot);
    // Every argument moves, so no part of f is loop-invariant (with x[0]
    // alone moving, the compiler hoists the rest of the inlined hand-written
    // f out of the loop and times two of its eight products).
    x[0] = x[0] + T(1e-12), x[1] = x[1] + T(1e-12), u[0] = u[0] + T(1e-12);
  }
}
template <typename T>
void BM_ModelFile(benchmark::State& state) {
  Evaluate<T>(state, flightid::CompiledModel(ShortPeriodDefinition()));
}
// The hand-written model through the C++ API (one virtual call).
template <typename T>
void BM_NativeModel(benchmark::State& state) {
  Evaluate<T>(state, flightid::CompiledModel(
                         ShortPeriodDefinition(),
                         flightid::MakeNativeDynamics(ShortPeriod{})));
}
template <typename T>
void BM_NativeDirect(benchmark::State& state) {
  Evaluate<T>(state, flightid::CompiledModel(
                         ShortPeriodDefinition(),
                         flightid::MakeNativeDynamics(Direct<ShortPeriod>{})));
}
// The hand-written function inlined into the loop.
template <typename T>
void BM_HandWritten(benchmark::State& state) {
  std::vector<T> p(8);
  for (int i = 0; i < 8; ++i) p[static_cast<size_t>(i)] = T(0.1 * (i + 1));
  T x[2] = {T(0.03), T(0.01)}, u[1] = {T(0.02)}, xdot[2];
  for (auto _ : state) {
    HandWritten(x, u, p.data(), xdot);
    benchmark::DoNotOptimize(xdot);
    // Every argument moves, so no part of f is loop-invariant (with x[0]
    // alone moving, the compiler hoists the rest of the inlined hand-written
    // f out of the loop and times two of its eight products).
    x[0] = x[0] + T(1e-12), x[1] = x[1] + T(1e-12), u[0] = u[0] + T(1e-12);
  }
}
using Jet8 = ceres::Jet<double, 8>;
BENCHMARK_TEMPLATE(BM_ModelFile, double);
BENCHMARK_TEMPLATE(BM_NativeModel, double);
BENCHMARK_TEMPLATE(BM_NativeDirect, double);
BENCHMARK_TEMPLATE(BM_HandWritten, double);
BENCHMARK_TEMPLATE(BM_ModelFile, Jet8);
BENCHMARK_TEMPLATE(BM_NativeModel, Jet8);
BENCHMARK_TEMPLATE(BM_NativeDirect, Jet8);
BENCHMARK_TEMPLATE(BM_HandWritten, Jet8);

// A whole simulation, 6000 RK4 steps, as output error runs it: with doubles
// (the cost alone) and with Jets over the 8 parameters (one Jacobian):
//   0 model file, stage by stage   1 model file, transition matrices (affine)
//   2 C++ class, recorded (affine: transition matrices, as 1)
//   3 C++ class, recorded, stage by stage (as 0)
//   4 C++ class evaluated directly, stage by stage (before the recording)
template <typename T>
T Seeded(double value, int i) {
  if constexpr (std::is_same_v<T, double>) {
    return value;
  } else {
    return T(value, i);
  }
}

template <typename T>
void BM_Simulate(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const flightid::CompiledModel model =
      kind == 2 || kind == 3
          ? flightid::CompiledModel(ShortPeriodDefinition(),
                                    flightid::MakeNativeDynamics(ShortPeriod{}))
      : kind == 4 ? flightid::CompiledModel(
                        ShortPeriodDefinition(),
                        flightid::MakeNativeDynamics(Direct<ShortPeriod>{}))
                  : flightid::CompiledModel(ShortPeriodDefinition());
  Eigen::MatrixXd inputs(6000, 1);
  for (int k = 0; k < 6000; ++k) inputs(k, 0) = 0.02 * std::sin(0.01 * k);
  std::vector<T> p(8), x0 = {T(0.0), T(0.0)}, y(12000), w;
  for (int i = 0; i < 8; ++i)
    p[static_cast<size_t>(i)] = Seeded<T>(0.1 * (i + 1), i);
  for (auto _ : state) {
    benchmark::DoNotOptimize(flightid::SimulateOutputs(
        model, inputs, 0.01, flightid::InputInterpolation::kLinear, p.data(),
        x0.data(), {0, 1}, w, y.data(), static_cast<T*>(nullptr),
        kind == 1 || kind == 2));
  }
}
BENCHMARK_TEMPLATE(BM_Simulate, double)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Simulate, Jet8)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMicrosecond);

// The nonlinear point-mass model (examples/cpp/point_mass_case.h): 0 the model
// file, 1 the C++ class examples/cpp/longitudinal_point_mass.h (recorded), 2
// the class evaluated directly.
std::shared_ptr<const flightid::CompiledModel> PointMassModel(int kind) {
  flightid::ModelDefinition d = flightid::io::ReadModelFile(
      Source("datasets/models/longitudinal_point_mass.yaml"));
  using flightid::examples::LongitudinalPointMass;
  if (kind == 0) return std::make_shared<flightid::CompiledModel>(d);
  return std::make_shared<flightid::CompiledModel>(
      d, kind == 1
             ? flightid::MakeNativeDynamics(LongitudinalPointMass{})
             : flightid::MakeNativeDynamics(Direct<LongitudinalPointMass>{}));
}

// One simulation of the point-mass fit's flight (600 RK4 steps at 10 Hz,
// the 7 outputs), with doubles and with Jets over the 11 coefficients (the
// width output error takes for them, 12).
template <typename T>
void BM_SimulatePointMass(benchmark::State& state) {
  const auto model = PointMassModel(static_cast<int>(state.range(0)));
  const flightid::Experiment e = flightid::MakeSyntheticExperiment(
      flightid::bench::PointMass600(FLIGHTID_SOURCE_DIR, 1.0));
  const flightid::Segment& segment = e.segments.front();
  std::vector<T> p, x0, y(static_cast<size_t>(segment.samples()) * 7), w;
  for (size_t i = 0; i < 11; ++i)
    p.push_back(Seeded<T>(model->definition().parameters[i].value,
                          static_cast<int>(i)));
  for (int i = 0; i < 4; ++i) x0.push_back(T(segment.initial_state[i]));
  for (auto _ : state) {
    benchmark::DoNotOptimize(flightid::SimulateOutputs(
        *model, segment.inputs, segment.dt,
        flightid::InputInterpolation::kLinear, p.data(), x0.data(),
        {0, 1, 2, 3, 4, 5, 6}, w, y.data()));
  }
}
using Jet12 = ceres::Jet<double, 12>;
BENCHMARK_TEMPLATE(BM_SimulatePointMass, double)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_SimulatePointMass, Jet12)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMicrosecond);

// Whole output-error fits of the same equations as model file and C++ class.
// The short period (affine): 30 s at 25 Hz, the 8 parameters from 20 % off
// (the case of tests/identify/native_model_test.cc).
void BM_FitShortPeriod(benchmark::State& state) {
  flightid::SyntheticExperimentOptions o;
  o.model = ShortPeriodDefinition();
  o.truth = {-8.98779e-3, -0.483362, 0.104198, 0.676322,
             0.475234,    -4.92651,  -2.00573, -7.20806};
  for (double v : o.truth) o.start.push_back(1.2 * v);
  o.noise_sigma = {0.0015, 0.003};
  o.duration_s = 30.0;
  o.seed = 3;
  flightid::Experiment e = flightid::MakeSyntheticExperiment(o);
  const int kind = static_cast<int>(state.range(0));
  if (kind > 0) {
    e.model = std::make_shared<flightid::CompiledModel>(
        ShortPeriodDefinition(),
        kind == 1 ? flightid::MakeNativeDynamics(ShortPeriod{})
                  : flightid::MakeNativeDynamics(Direct<ShortPeriod>{}));
  }
  Fit(state, e);
}
BENCHMARK(BM_FitShortPeriod)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The point-mass fit of BM_FitNonlinear600 from 10 % off.
void BM_FitPointMass(benchmark::State& state) {
  flightid::Experiment e = flightid::MakeSyntheticExperiment(
      flightid::bench::PointMass600(FLIGHTID_SOURCE_DIR, 1.1));
  e.model = PointMassModel(static_cast<int>(state.range(0)));
  Fit(state, e);
}
BENCHMARK(BM_FitPointMass)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The same simulation written out by hand around the inlined function: the
// fastest plain C++ (RK4, linear input interpolation, outputs = states).
template <typename T>
void BM_SimulateHandWritten(benchmark::State& state) {
  Eigen::MatrixXd inputs(6000, 1);
  for (int k = 0; k < 6000; ++k) inputs(k, 0) = 0.02 * std::sin(0.01 * k);
  std::vector<T> p(8), y(12000);
  for (int i = 0; i < 8; ++i)
    p[static_cast<size_t>(i)] = Seeded<T>(0.1 * (i + 1), i);
  const double dt = 0.01;
  for (auto _ : state) {
    T x[2] = {T(0.0), T(0.0)}, k1[2], k2[2], k3[2], k4[2], t[2], u[1];
    for (int k = 0; k < 6000; ++k) {
      y[2 * k] = x[0], y[2 * k + 1] = x[1];
      if (k + 1 == 6000) break;
      u[0] = T(inputs(k, 0));
      HandWritten(x, u, p.data(), k1);
      u[0] = T(0.5 * (inputs(k, 0) + inputs(k + 1, 0)));
      for (int i = 0; i < 2; ++i) t[i] = x[i] + (0.5 * dt) * k1[i];
      HandWritten(t, u, p.data(), k2);
      for (int i = 0; i < 2; ++i) t[i] = x[i] + (0.5 * dt) * k2[i];
      HandWritten(t, u, p.data(), k3);
      u[0] = T(inputs(k + 1, 0));
      for (int i = 0; i < 2; ++i) t[i] = x[i] + dt * k3[i];
      HandWritten(t, u, p.data(), k4);
      for (int i = 0; i < 2; ++i)
        x[i] += (dt / 6.0) * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK_TEMPLATE(BM_SimulateHandWritten, double)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_SimulateHandWritten, Jet8)->Unit(benchmark::kMicrosecond);

}  // namespace

// main(): bench/bench_main.cc.
