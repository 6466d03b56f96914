// Flight-path reconstruction (flightid/pipeline/reconstruct_pipeline.h) on a
// simulated flight whose sensors carry known errors, and on the ATTAS
// maneuvers (../shared; skipped when absent).
#include "flightid/pipeline/reconstruct_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/flight_log.h"
#include "flightid/simulate/maneuver_file.h"
#include "flightid/simulate/synthetic_log.h"
#include "test_util.h"

namespace flightid {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const EstimatedParameter* Estimate(const FitSummary& fit,
                                   const std::string& name) {
  for (const auto& est : fit.estimates) {
    if (est.name == name) return &est;
  }
  return nullptr;
}

ReconstructionSummary Reconstruct(const std::string& experiment) {
  const Experiment e = LoadExperiment(experiment);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.threads = 1;
  return ReconstructFlightPath(e, options);
}

// The reconstruction of the simulated flight, once for the tests below.
const ReconstructionSummary& SimulatedFlight() {
  static const ReconstructionSummary r = Reconstruct(
      testing::SourcePath("datasets/experiments/fpr-six-dof/experiment.yaml"));
  return r;
}

struct Planted {
  const char* name;
  double truth;  // SI
};

// datasets/flights/fpr-six-dof/maneuver.yaml plants these errors (SI; the
// gyro biases are given there in deg/s, the vane biases in deg; a delay tau
// is the shift -tau); fpr-six-dof-wind plants the same.
constexpr Planted kSensorErrors[] = {
    {"ax_bias", 0.05},          {"ay_bias", -0.03},
    {"az_bias", 0.08},          {"p_bias", 0.2 * kDeg},
    {"q_bias", -0.15 * kDeg},   {"r_bias", 0.1 * kDeg},
    {"alpha_bias", 0.5 * kDeg}, {"alpha_scale", 0.04},
    {"beta_bias", -0.4 * kDeg}, {"beta_scale", -0.03},
    {"shift_alpha", -0.05},     {"shift_beta", -0.05},
};

// Each planted value must be estimated, free, with a finite Cramer-Rao
// sigma, and within 3 of those sigmas of the truth.
template <size_t N>
void ExpectWithinThreeSigma(const FitSummary& fit,
                            const Planted (&planted)[N]) {
  for (const Planted& p : planted) {
    const EstimatedParameter* est = Estimate(fit, p.name);
    ASSERT_NE(est, nullptr) << p.name;
    ASSERT_TRUE(est->free) << p.name;
    ASSERT_TRUE(std::isfinite(est->standard_error) && est->standard_error > 0)
        << p.name;
    EXPECT_NEAR(est->value, p.truth, 3 * est->standard_error)
        << p.name << ": " << est->value << " +- " << est->standard_error;
  }
}

// Each of the planted errors within 3 of its Cramer-Rao sigmas: the flight
// has no turbulence and the model is the kinematics the simulation
// integrates, so the estimates are unbiased up to the IMU noise the
// output-error formulation does not model (small here: 0.002 m/s^2,
// 0.005 deg/s).
TEST(Reconstruction, SimulatedSensorErrorsAreRecoveredWithinThreeSigma) {
  const ReconstructionSummary& r = SimulatedFlight();
  ASSERT_TRUE(r.fit.converged()) << r.fit.message;
  EXPECT_EQ(r.fit.method, FitMethod::kFlightPathReconstruction);
  ExpectWithinThreeSigma(r.fit, kSensorErrors);
}

// The same flight in a constant wind, 5 m/s north and -3 m/s east, no
// vertical wind (datasets/flights/fpr-six-dof-wind), with the GPS velocity
// in NED axes fitted and the three wind components free: each wind
// component and each sensor error within 3 Cramer-Rao sigmas of the truth,
// for the reason above. And the wind is determined, not merely bracketed by
// a wide sigma: the fit of 1501 samples must know each component better
// than one GPS velocity sample does (its noise, 0.05 m/s).
TEST(Reconstruction, ConstantWindIsRecoveredWithinThreeSigma) {
  const ReconstructionSummary r = Reconstruct(testing::SourcePath(
      "datasets/experiments/fpr-six-dof-wind/experiment.yaml"));
  ASSERT_TRUE(r.fit.converged()) << r.fit.message;
  constexpr Planted kWind[] = {
      {"wind_north", 5.0}, {"wind_east", -3.0}, {"wind_down", 0.0}};
  ExpectWithinThreeSigma(r.fit, kWind);
  ExpectWithinThreeSigma(r.fit, kSensorErrors);
  for (const Planted& w : kWind) {
    const EstimatedParameter* est = Estimate(r.fit, w.name);
    ASSERT_NE(est, nullptr) << w.name;
    EXPECT_LT(est->standard_error, 0.05) << w.name;
    EXPECT_NE(r.Note().find(std::string(w.name) + " = "), std::string::npos)
        << r.Note();
  }
}

// The simulated flight again (seed 2026) with both vanes lagging `delay` s in
// place of the bundled flight's 50 ms.
ReconstructionSummary WithVaneDelay(double delay) {
  ManeuverSpec maneuver = ReadManeuverFile(
      testing::SourcePath("datasets/flights/fpr-six-dof/maneuver.yaml"));
  for (auto& channel : maneuver.channels) {
    if (channel.delay != 0) channel.delay = delay;
  }
  ExperimentSpec spec = io::ReadExperimentFile(
      testing::SourcePath("datasets/experiments/fpr-six-dof/experiment.yaml"));
  const std::map<std::string, io::FlightLog> logs = {
      {spec.data.front().file, GenerateSyntheticLog(maneuver, 2026).log}};
  const Experiment e = LoadExperiment(spec, logs);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.threads = 1;
  return ReconstructFlightPath(e, options);
}

// The vanes lagging 40 ms, two whole samples at 50 Hz: each shift within 3
// sigma of -0.04 s. An output's shift moves the simulated output, y(t_k + s)
// against the recorded z(t_k) (flightid/identify/channel_shift.h); before,
// it moved the noisy measurement, whose interpolation between samples
// averages the noise and drew the estimate toward half a sample (-0.0334 +-
// 0.0002 s here, 30 sigma off; the bundled 50 ms, 2.5 samples, is such a
// point and hid it).
TEST(Reconstruction, WholeSampleOutputDelaysAreRecovered) {
  const ReconstructionSummary r = WithVaneDelay(0.04);
  ASSERT_TRUE(r.fit.converged()) << r.fit.message;
  constexpr Planted kDelays[] = {{"shift_alpha", -0.04}, {"shift_beta", -0.04}};
  ExpectWithinThreeSigma(r.fit, kDelays);
}

// A delay that is neither whole nor half a sample: 33 ms, 1.65 samples. The
// simulation delays the vanes by linear interpolation of its samples and the
// estimator interpolates the model by the Catmull-Rom spline; on these slow
// angles the two differ by far less than the vane noise (0.05 deg).
TEST(Reconstruction, FractionalSampleOutputDelaysAreRecovered) {
  const ReconstructionSummary r = WithVaneDelay(0.033);
  ASSERT_TRUE(r.fit.converged()) << r.fit.message;
  constexpr Planted kDelays[] = {{"shift_alpha", -0.033},
                                 {"shift_beta", -0.033}};
  ExpectWithinThreeSigma(r.fit, kDelays);
}

// The corrected log: the recorded columns with the estimated errors taken
// out, in their own names and units. p_dps moves by exactly -p_bias (its
// scale factor is fixed at 0); columns the experiment does not map (the
// elevator) are copied as recorded.
TEST(Reconstruction, CorrectedLogTakesTheErrorsOut) {
  const ReconstructionSummary& r = SimulatedFlight();
  const std::string path = ::testing::TempDir() + "corrected.csv";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(r.corrected_log.c_str(), f);
    std::fclose(f);
  }
  const io::FlightLog corrected = io::ReadFlightLog(path);
  const io::FlightLog recorded = io::ReadFlightLog(
      testing::SourcePath("datasets/flights/fpr-six-dof/log.csv"));
  ASSERT_EQ(corrected.rows(), recorded.rows());
  ASSERT_EQ(corrected.columns, recorded.columns);
  const EstimatedParameter* p_bias = Estimate(r.fit, "p_bias");
  ASSERT_NE(p_bias, nullptr);
  auto column = [](const io::FlightLog& log, const std::string& name) {
    return log.data[static_cast<size_t>(log.Find(name))];
  };
  const auto p0 = column(recorded, "p_dps"), p1 = column(corrected, "p_dps");
  for (size_t k = 0; k < p0.size(); k += 100) {
    // p_scale is fixed at 0: p_true = p - p_bias; the CSV's 12 digits.
    EXPECT_NEAR(p1[k], p0[k] - p_bias->value / kDeg, 1e-9) << k;
  }
  EXPECT_EQ(column(corrected, "elevator_deg"),
            column(recorded, "elevator_deg"));
  EXPECT_NE(r.Note().find("shift_alpha"), std::string::npos) << r.Note();
  EXPECT_NE(r.Note().find("alpha (column alpha_deg, deg): shifted"),
            std::string::npos)
      << r.Note();
}

TEST(Reconstruction, RefusesAModelWithoutTrueOutputs) {
  const std::string why = testing::MessageOf<InputError>([] {
    const Experiment e = LoadExperiment(testing::SourcePath(
        "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
    FitPipelineOptions options;
    options.fit = e.spec.fit;
    ReconstructFlightPath(e, options);
  });
  EXPECT_NE(why.find("needs a kinematic model whose outputs <name>_true"),
            std::string::npos)
      << why;
}

// The ATTAS elevator maneuvers (Jategaonkar 2015 supplement): the
// reconstruction converges, every sensor error it estimates (the ax, az and
// q biases, the alpha channel's bias and scale factor) is identifiable with
// a finite Cramer-Rao bound, and the note lists them with their sigma. The
// book gives no reference values for this check; the figures are printed.
TEST(Reconstruction, AttasRunsAndReportsTheBiases) {
  const std::string exp = testing::SourcePath(
      "datasets/experiments/attas-flight-path-reconstruction/experiment.yaml");
  if (!std::filesystem::exists(testing::SharedPath(
          "flight-data/attas-short-period/attas_elv1.csv"))) {
    GTEST_SKIP() << "../shared/flight-data/attas-short-period is absent (it "
                    "is not part of users' clones)";
  }
  const ReconstructionSummary r = Reconstruct(exp);
  ASSERT_TRUE(r.fit.converged()) << r.fit.message;
  for (const char* name :
       {"ax_bias", "az_bias", "q_bias", "alpha_bias", "alpha_scale"}) {
    const EstimatedParameter* est = Estimate(r.fit, name);
    ASSERT_NE(est, nullptr) << name;
    EXPECT_TRUE(est->free && est->identifiable) << name;
    EXPECT_TRUE(std::isfinite(est->standard_error) && est->standard_error > 0)
        << name;
    EXPECT_NE(r.Note().find(std::string(name) + " = "), std::string::npos)
        << r.Note();
  }
  std::printf("%s", r.Note().c_str());

  // Reproducible: `flightid reconstruct` (every core: the two maneuvers
  // evaluated in parallel) gives the corrected log and the estimates of the
  // one-thread fit bit for bit, after the other fits of this program have
  // left the heap as they did (the order in which Ceres eliminated the
  // segments followed their addresses; output_error_core.h). Only the fit's
  // wall time may differ between runs.
  const Experiment e = LoadExperiment(exp);
  FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.threads = 0;
  const ReconstructionSummary again = ReconstructFlightPath(e, options);
  EXPECT_TRUE(again.corrected_log == r.corrected_log);
  EXPECT_EQ(again.estimates, r.estimates);
  ASSERT_EQ(again.fit.estimates.size(), r.fit.estimates.size());
  for (size_t k = 0; k < r.fit.estimates.size(); ++k) {
    EXPECT_EQ(again.fit.estimates[k].value, r.fit.estimates[k].value)
        << r.fit.estimates[k].name;
    EXPECT_EQ(again.fit.estimates[k].standard_error,
              r.fit.estimates[k].standard_error)
        << r.fit.estimates[k].name;
  }
}

}  // namespace
}  // namespace flightid
