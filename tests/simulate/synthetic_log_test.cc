#include "flightid/simulate/synthetic_log.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

// The bundled flights regenerate byte for byte with the command their truth
// file names (seed 2026), so every log in datasets/flights is reproducible.
TEST(SyntheticLog, BundledFlightsRegenerateIdentically) {
  for (const char* flight :
       {"nt33a-longitudinal-3211", "nt33a-lateral-doublets",
        "nt33a-longitudinal-multisine", "six-dof-turbulence",
        "closed-loop-unstable",
        // Issue 19: the flights with planted sensor errors.
        "nt33a-multisine-elevator-delay", "fpr-six-dof", "fpr-six-dof-wind"}) {
    const std::string dir = "datasets/flights/" + std::string(flight) + "/";
    const ManeuverSpec m = ReadManeuverFile(
        dir + "maneuver.yaml");  // relative paths as in the README
    const SyntheticLog log = GenerateSyntheticLog(m, 2026);
    EXPECT_TRUE(SyntheticLogCsv(log) ==
                testing::ReadFile(testing::SourcePath(dir + "log.csv")))
        << flight << ": SyntheticLogCsv(log) differs";
    EXPECT_TRUE(log.truth_table ==
                testing::ReadFile(testing::SourcePath(dir + "log.truth.csv")))
        << flight << ": truth differs";
  }
}

TEST(SyntheticLog, SeedChangesTheNoiseOnly) {
  const ManeuverSpec m =
      ReadManeuverFile("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  const SyntheticLog a = GenerateSyntheticLog(m, 1),
                     b = GenerateSyntheticLog(m, 2);
  EXPECT_NE(SyntheticLogCsv(a), SyntheticLogCsv(b));
  EXPECT_EQ(a.samples(), b.samples());
  EXPECT_EQ(SyntheticLogCsv(a).substr(0, SyntheticLogCsv(a).find('\n')),
            SyntheticLogCsv(b).substr(
                0, SyntheticLogCsv(b).find('\n')));  // same header
}

TEST(SyntheticLog, UnknownChannelIsAnInputError) {
  ManeuverSpec m =
      ReadManeuverFile("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  m.channels.push_back({"alpha", "alpha_deg", "deg", 0.0174, 0.0, 0.0});
  EXPECT_THROW(GenerateSyntheticLog(m, 1), InputError);
}

// One column of a generated log (empty cells as NaN).
std::vector<double> Column(const std::string& csv, size_t column) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    values.push_back(cells[column].empty() ? std::nan("")
                                           : std::stod(cells[column]));
  }
  return values;
}

// Scale factor, delay, quantization and dropouts, each against the clean
// recording of the same channel (noise and bias off).
TEST(SyntheticLog, SensorErrors) {
  ManeuverSpec m =
      ReadManeuverFile("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  for (auto& c : m.channels) c.noise = 0, c.bias = 0;
  const std::vector<double> clean =
      Column(SyntheticLogCsv(GenerateSyntheticLog(m, 1)), 1);
  const size_t n = clean.size();
  const double dt = 1.0 / m.sample_rate;
  auto with = [&](auto set) {
    ManeuverSpec e = m;
    set(e.channels[0]);
    return Column(SyntheticLogCsv(GenerateSyntheticLog(e, 1)), 1);
  };
  const auto scaled = with([](SensorSpec& s) { s.scale = 0.1; });
  const auto lagged = with([&](SensorSpec& s) { s.delay = 2 * dt; });
  const auto coarse = with([](SensorSpec& s) { s.resolution = 0.5; });
  const auto gappy = with([](SensorSpec& s) { s.dropout = 0.1; });
  int dropped = 0;
  for (size_t k = 0; k < n; ++k) {
    // The log prints 9 significant digits.
    EXPECT_NEAR(scaled[k], 1.1 * clean[k], 1e-8 * (1 + std::abs(clean[k])));
    if (k >= 2) {
      EXPECT_NEAR(lagged[k], clean[k - 2], 1e-8 * (1 + std::abs(clean[k])));
    }
    EXPECT_NEAR(coarse[k], 0.5 * std::round(clean[k] / 0.5), 1e-12);
    dropped += std::isnan(gappy[k]);
    if (!std::isnan(gappy[k])) {
      EXPECT_EQ(gappy[k], clean[k]);
    }
  }
  // Binomial(n, 0.1): within 4 standard deviations.
  const double mean = 0.1 * n, sd = std::sqrt(n * 0.1 * 0.9);
  EXPECT_NEAR(dropped, mean, 4 * sd);
}

// The envelope: a wide one changes nothing; a tight one refuses the flight,
// naming the output, the time and the bound; an unknown output is named.
TEST(SyntheticLog, EnvelopeGuard) {
  ManeuverSpec m = ReadManeuverFile(
      "datasets/flights/nt33a-longitudinal-3211/maneuver.yaml");
  const std::string free_flight = SyntheticLogCsv(GenerateSyntheticLog(m, 3));
  m.envelope = {{"alpha", -1.0, 1.0, 7}};
  EXPECT_EQ(SyntheticLogCsv(GenerateSyntheticLog(m, 3)), free_flight);
  m.envelope = {{"alpha", -0.001, 0.001, 7}};
  const std::string what =
      testing::MessageOf<NumericalError>([&] { GenerateSyntheticLog(m, 3); });
  EXPECT_NE(what.find("leaves the envelope at t = "), std::string::npos);
  EXPECT_NE(what.find("alpha = "), std::string::npos) << what;
  EXPECT_NE(what.find(":7:"), std::string::npos) << what;
  m.envelope = {{"alpah", -1.0, 1.0, 7}};
  const std::string unknown =
      testing::MessageOf<InputError>([&] { GenerateSyntheticLog(m, 3); });
  EXPECT_NE(unknown.find("did you mean 'alpha'"), std::string::npos) << unknown;
}

// Accelerometers away from the c.g. against the rigid-body formula, exact:
// a body turning at constant angular accelerations (p = P t, ...) whose c.g.
// specific force is zero, so an accelerometer at r records w' x r + w x (w x r)
// with w = (P t, Q t, R t) known in closed form.
TEST(SyntheticLog, OffsetAccelerometers) {
  const std::string dir = ::testing::TempDir() + "/flightid_offset_acc";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/spin.yaml") << R"(
name: spin
states: {p: rad/s, q: rad/s, r: rad/s}
inputs: {f: m/s^2}
parameters:
  P: {value: 0.3, unit: rad/s^2}
  Q: {value: -0.2, unit: rad/s^2}
  R: {value: 0.1, unit: rad/s^2}
equations:
  - p_dot = P
  - q_dot = Q
  - r_dot = R
outputs:
  ax: {unit: m/s^2, equation: f}
  ay: {unit: m/s^2, equation: f}
  az: {unit: m/s^2, equation: f}
)";
  std::ofstream(dir + "/spin_maneuver.yaml") << R"(
model: spin.yaml
duration: 4
sample_rate: 10
channels:
  ax: {column: ax_g, unit: g, at: [1.5, -0.5, 0.25]}
  ay: {column: ay_mps2, unit: m/s^2, at: [1.5, -0.5, 0.25]}
  az: {column: az_mps2, unit: m/s^2, at: [1.5, -0.5, 0.25]}
)";
  const SyntheticLog log =
      GenerateSyntheticLog(ReadManeuverFile(dir + "/spin_maneuver.yaml"), 1);
  const Eigen::Vector3d r(1.5, -0.5, 0.25), wdot(0.3, -0.2, 0.1);
  const std::vector<double> ax = Column(SyntheticLogCsv(log), 1),
                            ay = Column(SyntheticLogCsv(log), 2),
                            az = Column(SyntheticLogCsv(log), 3);
  ASSERT_EQ(ax.size(), 41u);
  for (size_t k = 0; k < ax.size(); ++k) {
    const Eigen::Vector3d w = wdot * (0.1 * static_cast<double>(k));
    const Eigen::Vector3d a = wdot.cross(r) + w.cross(w.cross(r));
    // RK4 integrates p = P t exactly; the log prints 9 digits.
    EXPECT_NEAR(ax[k] * 9.80665, a.x(), 1e-8 * (1 + std::abs(a.x()))) << k;
    EXPECT_NEAR(ay[k], a.y(), 1e-8 * (1 + std::abs(a.y()))) << k;
    EXPECT_NEAR(az[k], a.z(), 1e-8 * (1 + std::abs(a.z()))) << k;
  }
  EXPECT_NE(log.truth_table.find("accelerometer axis x at [1.5, -0.5, 0.25] m"),
            std::string::npos);
}

// Turbulence draws from its own stream: switching it on changes the response
// but not the noise of a recorded input; the seed fixes both.
TEST(SyntheticLog, TurbulenceHasItsOwnStream) {
  ManeuverSpec m =
      ReadManeuverFile("datasets/flights/six-dof-turbulence/maneuver.yaml");
  m.duration = 8;
  const std::string rough = SyntheticLogCsv(GenerateSyntheticLog(m, 5));
  EXPECT_EQ(SyntheticLogCsv(GenerateSyntheticLog(m, 5)), rough);
  m.turbulent = false;
  const std::string calm = SyntheticLogCsv(GenerateSyntheticLog(m, 5));
  EXPECT_EQ(Column(rough, 1), Column(calm, 1));  // elevator_deg
  EXPECT_NE(Column(rough, 5), Column(calm, 5));  // alpha_deg
}

// A run that blows up names the time and the state, with either integrator:
// x' = x^2 + y, y' = 0 from x = 1 is infinite at t = 1.
TEST(SyntheticLog, DivergenceNamesTheTimeAndTheState) {
  const std::string dir = ::testing::TempDir() + "/flightid_blowup";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/blowup.yaml") << R"(
name: blowup
states: {y: m, x: m}
inputs: {f: m/s}
parameters: {k: {value: 1.0, unit: 1/(m*s)}}
equations:
  - y_dot = f
  - x_dot = k*x^2
outputs: {x: m}
)";
  std::ofstream(dir + "/fly.yaml") << "model: blowup.yaml\nduration: 3\n"
                                      "sample_rate: 10\n"
                                      "initial_state: {x: 1}\n"
                                      "channels: {x: {column: x_m}}\n";
  ManeuverSpec m = ReadManeuverFile(dir + "/fly.yaml");
  for (bool adaptive : {false, true}) {
    m.adaptive = adaptive;
    const std::string what =
        testing::MessageOf<NumericalError>([&] { GenerateSyntheticLog(m, 1); });
    // RK4 steps past the pole (t = 1.3 s, x not finite); the adaptive pair
    // stops before it (t = 1.1 s, the first sample it cannot reach) with x
    // the largest state.
    EXPECT_NE(
        what.find(adaptive ? "diverges at t = 1.1 s: the largest state, x,"
                           : "diverges at t = 1.3 s: state x is not "
                             "finite"),
        std::string::npos)
        << what;
  }
}

// The stated input interpolation: x' = f with f a unit step at t = 0.05 s,
// sampled at 10 Hz (f_0 = 0, f_k = 1 after). Linear between samples, f ramps
// over the first interval and x_k = dt/2 + (k - 1) dt; held (zoh), f stays 0
// there and x_k = (k - 1) dt. RK4 integrates both exactly (Simpson's rule on
// a piecewise-linear input); the log prints 9 digits.
TEST(SyntheticLog, InputInterpolationIsTheStatedOne) {
  const std::string dir = ::testing::TempDir() + "/flightid_interp";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/integrator.yaml")
      << "name: integrator\nstates: {x: m}\ninputs: {f: m/s}\n"
         "equations:\n  - x_dot = f\noutputs: {x: m}\n";
  for (const char* how : {"linear", "zoh"}) {
    std::ofstream(dir + "/step.yaml")
        << "model: integrator.yaml\nduration: 2\nsample_rate: 10\n"
           "interpolation: "
        << how
        << "\ninputs:\n  f: {signal: step, start: 0.05, amplitude: 1}\n"
           "channels: {x: {column: x_m}}\n";
    const std::vector<double> x =
        Column(SyntheticLogCsv(GenerateSyntheticLog(
                   ReadManeuverFile(dir + "/step.yaml"), 1)),
               1);
    ASSERT_EQ(x.size(), 21u);
    const double dt = 0.1, first = std::string(how) == "linear" ? dt / 2 : 0.0;
    EXPECT_EQ(x[0], 0.0);
    for (size_t k = 1; k < x.size(); ++k)
      EXPECT_NEAR(x[k], first + (k - 1) * dt, 1e-9) << how << " " << k;
  }
}

}  // namespace
}  // namespace flightid
