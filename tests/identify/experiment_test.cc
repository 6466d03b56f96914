#include "flightid/identify/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <utility>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/inputs_read.h"
#include "flightid/core/parallel_for.h"
#include "flightid/io/ulog.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

std::string Dir() { return ::testing::TempDir(); }

void Write(const std::string& name, const std::string& text) {
  std::ofstream(Dir() + name) << text;
}

std::string ModelPath() {
  return testing::SourcePath("datasets/models/short_period_bias.yaml");
}

std::string Experiment(const std::string& channels,
                       const std::string& extra = "") {
  return "model: " + ModelPath() +
         "\ntime: t\ndata:\n  - {name: a, file: log.csv}\nchannels:\n" +
         channels + "fit:\n  outputs: [alpha, q]\n" + extra;
}

std::string ErrorOf(const std::string& log, const std::string& experiment) {
  Write("log.csv", log);
  Write("exp.yaml", experiment);
  try {
    LoadExperiment(Dir() + "exp.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kChannels =
    "  alpha: {column: aoa_deg, unit: deg}\n  q: q\n  de: {expression: \"(el + "
    "er)/2\", unit: deg}\n";

TEST(Experiment, UnitsDerivedChannelsAndShifts) {
  Write("log.csv",
        "t,aoa_deg,q,el,er\n0,2,0.1,1,3\n0.1,4,0.2,2,4\n0.2,6,0.3,3,5\n0.3,8,0."
        "4,4,6\n");
  Write("exp.yaml",
        Experiment("  alpha: {column: aoa_deg, unit: deg}\n  q: {column: q, "
                   "shift: 0.1}\n"
                   "  de: {expression: \"(el + er)/2\", unit: deg}\n"));
  const flightid::Experiment e = LoadExperiment(Dir() + "exp.yaml");
  ASSERT_EQ(e.segments.size(), 1u);
  const Segment& s = e.segments[0];
  const double deg = 3.14159265358979323846 / 180;
  EXPECT_NEAR(s.measured(1, 0), 4 * deg, 1e-15);  // alpha in rad
  EXPECT_NEAR(s.inputs(2, 0), 4 * deg, 1e-15);    // (3 + 5)/2 deg
  EXPECT_NEAR(s.measured(2, 1), 0.2, 1e-12);      // q moved 0.1 s later
  EXPECT_NEAR(s.dt, 0.1, 1e-12);
  EXPECT_NEAR(s.initial_state[0], 2 * deg, 1e-15);  // first sample of alpha
  EXPECT_FALSE(s.initial_state_free[0]);
  EXPECT_EQ(s.first_row_line, 2);
  EXPECT_NE(DescribeExperiment(e).find("dt 0.1 s (10 Hz)"), std::string::npos)
      << DescribeExperiment(e);
}

TEST(Experiment, SamplingAndChannelErrorsNameTheRows) {
  const std::string exp = Experiment(kChannels);
  EXPECT_EQ(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.1,1,1,1,1\n0."
                    "3,1,1,1,1\n",
                    exp),
            Dir() +
                "log.csv:4: time does not increase (duplicate or decreasing "
                "stamps) on lines 4");
  EXPECT_EQ(
      ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n0.31,1,"
              "1,1,1\n0.4,1,1,1,1\n",
              exp)
          .substr(0, 60),
      (Dir() + "log.csv:5: irregular sampling (step differs from the median")
          .substr(0, 60));
  EXPECT_EQ(
      ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,nan,1,1,1\n0.2,1,1,1,1\n",
              exp),
      Dir() +
          "log.csv:3: channel alpha has missing or non-finite samples on lines "
          "3");
  EXPECT_EQ(
      ErrorOf("t,aoa,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n", exp),
      Dir() + "exp.yaml:6: channel alpha: no column 'aoa_deg' in " + Dir() +
          "log.csv");
  EXPECT_EQ(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n",
                    Experiment(std::string(kChannels) + "  beta: b\n")),
            Dir() +
                "exp.yaml:9: channel 'beta' is not a state, input or output of "
                "the model");
  EXPECT_EQ(
      ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n",
              Experiment(kChannels).replace(
                  Experiment(kChannels).find("[alpha, q]"), 10, "[alpha, r]")),
      Dir() +
          "exp.yaml:10: fit output 'r' is not an output of the model (did you "
          "mean 'q'?)");
  EXPECT_NE(ErrorOf("t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n",
                    Experiment(kChannels))
                .find("has 2 samples in its window; the fit needs at least 3"),
            std::string::npos);
}

// An experiment's logs are read at once on the pool (ReadLogsAhead), but
// what a user sees is what reading them one after the other gives: the
// first data item's error comes first whatever the second log holds, and the
// logs are noted as read in the order of the experiment.
TEST(Experiment, LogsReadAtOnceKeepTheOrderOfReadingThemInTurn) {
  StartParallelWorkers();  // as flightid fit does: the logs are read ahead
  const std::string exp =
      "model: " + ModelPath() +
      "\ntime: t\ndata:\n  - {name: a, file: order_a.csv}\n  - {name: b, "
      "file: order_b.csv}\nchannels:\n" +
      kChannels + "fit:\n  outputs: [alpha, q]\n";
  const std::string good =
      "t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.2,1,1,1,1\n";
  const std::string late =  // time does not increase on line 4
      "t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,1,1,1,1\n0.1,1,1,1,1\n";
  const std::string text =  // a cell that is no number on line 3
      "t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,x,1,1,1\n0.2,1,1,1,1\n";
  auto error_of = [&](const std::string& a, const std::string& b) {
    Write("order_a.csv", a);
    Write("order_b.csv", b);
    Write("order.yaml", exp);
    try {
      LoadExperiment(Dir() + "order.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string a = Dir() + "order_a.csv", b = Dir() + "order_b.csv";
  EXPECT_EQ(error_of(late, text),
            a + ":4: time does not increase (duplicate or decreasing "
                "stamps) on lines 4");
  EXPECT_EQ(error_of(text, text),
            a + ":3:5: cell 'x' of column 'aoa_deg' is not a number");
  EXPECT_EQ(error_of(good, text),
            b + ":3:5: cell 'x' of column 'aoa_deg' is not a number");
  EXPECT_EQ(error_of(good, late),
            b + ":4: time does not increase (duplicate or decreasing "
                "stamps) on lines 4");
  EXPECT_EQ(error_of(good, good), "");
  Write("order.yaml", exp);
  EXPECT_EQ(LoadExperiment(Dir() + "order.yaml").segments.size(), 2u);
  const std::vector<std::string> read = InputsRead();
  const auto at = [&](const std::string& path) {
    return std::find(read.begin(), read.end(), path) - read.begin();
  };
  ASSERT_LT(at(b), static_cast<long>(read.size())) << b << " not noted";
  EXPECT_LT(at(a), at(b));
}

// A channel expression names a column that is no identifier (a ULog field,
// "topic.field[1]") with '_' for each character an identifier cannot hold:
// PX4's altitude up is -vehicle_local_position_z.
TEST(Experiment, ExpressionsNameULogStyleColumns) {
  // The channels of kChannels with q from this expression.
  auto with_q = [](const std::string& q) {
    return Experiment(
        std::string(kChannels).replace(std::string(kChannels).find("q: q"), 4,
                                       "q: {expression: \"" + q + "\"}"));
  };
  Write("log.csv",
        "t,aoa_deg,gyro@1.rad[1],el,er\n0,2,0.1,1,3\n0.1,4,0.2,2,4\n0.2,6,0.3,"
        "3,5\n");
  Write("exp.yaml", with_q("-gyro_1_rad_1"));
  const flightid::Experiment e = LoadExperiment(Dir() + "exp.yaml");
  ASSERT_EQ(e.segments.size(), 1u);
  EXPECT_EQ(e.segments[0].measured(2, 1), -0.3);
  // A misspelt one is refused with the closest name as written in
  // expressions.
  Write("exp.yaml", with_q("-gyro_1_rad_2"));
  const std::string why = testing::MessageOf<InputError>(
      [] { LoadExperiment(Dir() + "exp.yaml"); });
  EXPECT_NE(why.find("did you mean 'gyro_1_rad_1'"), std::string::npos) << why;
}

TEST(Experiment, ResamplingOnlyOnRequestAndStated) {
  Write("log.csv",
        "t,aoa_deg,q,el,er\n0,0,0,0,0\n0.1,1,1,1,1\n0.25,2,2,2,2\n0.3,3,3,3,"
        "3\n0.4,4,4,4,4\n");
  Write("exp.yaml", Experiment(kChannels, "  resample_hz: 20\n"));
  const flightid::Experiment e = LoadExperiment(Dir() + "exp.yaml");
  EXPECT_EQ(e.segments[0].samples(), 9);  // 0 .. 0.4 s at 0.05 s
  EXPECT_NEAR(e.segments[0].measured(3, 1), 1.0 + (0.15 - 0.1) / 0.15,
              1e-12);  // linear between 0.1 and 0.25
  ASSERT_FALSE(e.notes.empty());
  EXPECT_NE(e.notes[0].find("linear interpolation"), std::string::npos);
}

// A gap (a step over 1.5 x the median) splits the log into segments, each
// with its own initial state, stated in the notes; a stretch shorter than 3
// samples between gaps is left out with a note.
TEST(Experiment, GapsSplitTheLogIntoSegments) {
  Write("log.csv",
        "t,aoa_deg,q,el,er\n0,1,1,1,1\n0.1,2,1,1,1\n0.2,3,1,1,1\n0.9,4,1,1,"
        "1\n1.5,5,1,1,1\n1.6,6,1,1,1\n1.7,7,1,1,1\n1.8,8,1,1,1\n");
  Write("exp.yaml", Experiment(kChannels));
  const flightid::Experiment e = LoadExperiment(Dir() + "exp.yaml");
  ASSERT_EQ(e.segments.size(), 2u);
  EXPECT_EQ(e.segments[0].name, "a.1");
  EXPECT_EQ(e.segments[1].name, "a.2");
  EXPECT_EQ(e.segments[0].samples(), 3);
  EXPECT_EQ(e.segments[1].samples(), 4);
  const double deg = 3.14159265358979323846 / 180;
  // Each segment starts from its own first sample of alpha.
  EXPECT_NEAR(e.segments[1].initial_state[0], 5 * deg, 1e-15);
  EXPECT_EQ(e.segments[1].first_row_line, 6);
  std::string notes;
  for (const auto& n : e.notes) notes += n + "\n";
  EXPECT_NE(notes.find("the 1 sample from t = 0.9 s between gaps left out"),
            std::string::npos)
      << notes;
  EXPECT_NE(notes.find("2 gaps in the sampling"), std::string::npos) << notes;
}

// The bundled NT-33A elevator multisine (25 Hz, 40 s): the lines before the
// data (the header) and each data row with its time.
struct LogLines {
  std::string head;
  std::vector<std::pair<double, std::string>> rows;
};

LogLines MultisineLog() {
  const std::string source = testing::ReadFile(testing::SourcePath(
      "datasets/flights/nt33a-longitudinal-multisine/log.csv"));
  LogLines log;
  size_t start = 0;
  while (start < source.size()) {
    size_t end = source.find('\n', start);
    if (end == std::string::npos) end = source.size() - 1;
    const std::string line = source.substr(start, end - start + 1);
    start = end + 1;
    if (line[0] == '#' || line[0] == 't') {
      log.head += line;
    } else {
      log.rows.emplace_back(std::stod(line), line);
    }
  }
  return log;
}

// An experiment file fitting the NT-33A multisine's channels to the
// longitudinal body-axis model, with these data items (YAML list lines).
std::string MultisineExperiment(const std::string& data_items) {
  return "model: " +
         testing::SourcePath("datasets/models/nt33a_longitudinal_body.yaml") +
         "\ntime: time_s\ndata:\n" + data_items +
         "channels:\n  de: {column: elevator_deg, unit: deg}\n  u: u_mps\n"
         "  alpha: {column: alpha_deg, unit: deg}\n  q: {column: q_dps, unit: "
         "deg/s}\n  theta: {column: theta_deg, unit: deg}\n  az: az_mps2\n"
         "fit:\n  outputs: [u, alpha, q, theta, az]\n  initial_state: "
         "estimate\n";
}

// The experiments written as `a_file` and `b_file`, loaded (each with
// `segments` segments of the same names and lengths) and fitted on one
// thread: converged, with the same estimates in the same order.
std::pair<FitSummary, FitSummary> FitBoth(const std::string& a_file,
                                          const std::string& b_file,
                                          size_t segments) {
  const flightid::Experiment a = LoadExperiment(Dir() + a_file);
  const flightid::Experiment b = LoadExperiment(Dir() + b_file);
  EXPECT_EQ(a.segments.size(), segments);
  EXPECT_EQ(b.segments.size(), segments);
  for (size_t s = 0; s < std::min(a.segments.size(), b.segments.size()); ++s) {
    EXPECT_EQ(a.segments[s].samples(), b.segments[s].samples());
    EXPECT_EQ(a.segments[s].name, b.segments[s].name);
  }
  FitPipelineOptions options;
  options.fit = a.spec.fit;
  options.threads = 1;
  std::pair<FitSummary, FitSummary> fits;
  fits.first = FitExperiment(a, options);
  options.fit = b.spec.fit;
  fits.second = FitExperiment(b, options);
  EXPECT_TRUE(fits.first.converged() && fits.second.converged());
  EXPECT_EQ(fits.first.estimates.size(), fits.second.estimates.size());
  for (size_t k = 0;
       k < std::min(fits.first.estimates.size(), fits.second.estimates.size());
       ++k) {
    EXPECT_EQ(fits.first.estimates[k].name, fits.second.estimates[k].name);
    EXPECT_EQ(fits.first.estimates[k].segment,
              fits.second.estimates[k].segment);
  }
  return fits;
}

// check(x, y) for each free estimate y of `b` and x, the same one of `a`.
template <typename Check>
void ForEachFreePair(const FitSummary& a, const FitSummary& b, Check check) {
  for (size_t i = 0; i < std::min(a.estimates.size(), b.estimates.size());
       ++i) {
    if (b.estimates[i].free) check(a.estimates[i], b.estimates[i]);
  }
}

// A log with a gap fits as it is, with the estimates of the same data split
// by hand into two windows: the same residuals in the same order, so the
// same numbers up to the rounding of the solver (1e-9 of a sigma). The NT-33A
// elevator multisine (25 Hz) with 16.04 .. 17.96 s cut out.
TEST(Experiment, LogWithAGapFitsAsTheHandSplitOne) {
  const LogLines source = MultisineLog();
  ASSERT_FALSE(source.rows.empty());
  std::string gappy = source.head;
  int cut = 0;
  for (const auto& [t, line] : source.rows) {
    if (t > 16.02 && t < 17.98) {
      ++cut;
    } else {
      gappy += line;
    }
  }
  ASSERT_EQ(cut, 49);
  Write("gappy.csv", gappy);
  Write("gappy.yaml", MultisineExperiment("  - {name: m, file: gappy.csv}\n"));
  const std::string log = testing::SourcePath(
      "datasets/flights/nt33a-longitudinal-multisine/log.csv");
  Write("split.yaml", MultisineExperiment("  - {name: m.1, file: " + log +
                                          ", window: [0, 16.01]}\n  - {name: "
                                          "m.2, file: " +
                                          log + ", window: [17.99, 40]}\n"));
  const auto [a, b] = FitBoth("gappy.yaml", "split.yaml", 2);
  ForEachFreePair(
      a, b, [](const EstimatedParameter& x, const EstimatedParameter& y) {
        EXPECT_NEAR(x.value, y.value, 1e-9 * y.standard_error + 1e-14)
            << x.name;
        EXPECT_NEAR(x.standard_error, y.standard_error, 1e-6 * y.standard_error)
            << x.name;
      });
}

// Issue 19's case: maneuvers recorded back to back with a 30 s pause in one
// log (the multisine's second half, from 20 s, stamped 30 s later) fit
// without editing, with the estimates of the same rows given by hand as two
// recordings (two files, two data items). Both are the same least-squares
// problem, the same residuals in the same order on one thread, so every
// estimate and sigma agrees to rounding: 1e-10 relative, a million times
// the double precision's 2.2e-16 for the accumulated rounding of ~20
// Gauss-Newton solves.
TEST(Experiment, ThirtySecondGapFitsAsTwoListedRecordings) {
  const LogLines source = MultisineLog();
  ASSERT_EQ(source.rows.size(), 1001u);
  std::string first = source.head, second = source.head;
  for (const auto& [t, line] : source.rows) {
    if (t < 19.99) {
      first += line;
    } else {
      second += FormatNumber("%.10g", t + 30.0) + line.substr(line.find(','));
    }
  }
  Write("pause_1.csv", first);
  Write("pause_2.csv", second);
  Write("pause.csv", first + second.substr(source.head.size()));
  Write("pause.yaml", MultisineExperiment("  - {name: m, file: pause.csv}\n"));
  Write("recordings.yaml",
        MultisineExperiment("  - {name: m.1, file: pause_1.csv}\n"
                            "  - {name: m.2, file: pause_2.csv}\n"));
  const auto [a, b] = FitBoth("pause.yaml", "recordings.yaml", 2);
  ForEachFreePair(a, b,
                  [](const EstimatedParameter& x, const EstimatedParameter& y) {
                    // Relative to |value| + sigma, for initial states near 0.
                    EXPECT_NEAR(x.value, y.value,
                                1e-10 * (std::abs(y.value) + y.standard_error))
                        << x.name;
                    EXPECT_NEAR(x.standard_error, y.standard_error,
                                1e-10 * y.standard_error)
                        << x.name;
                  });
}

// A PX4 ULog as a data item: the topics' fields become channels, resampled
// onto one grid (the log's clock jitters), the logger's dropouts are notes;
// a truncated file is one InputError naming the byte. ../shared/real-logs.
TEST(Experiment, ULogDataItems) {
  const std::string ulog = testing::SharedPath("real-logs/px4-ulog/sample.ulg");
  if (testing::ReadFile(ulog).empty()) {
    GTEST_SKIP() << "../shared/real-logs/px4-ulog/sample.ulg is absent (not "
                    "part of users' clones)";
  }
  Write("roll.yaml",
        "name: roll\nstates:\n  phi: rad\ninputs:\n  p: rad/s\nparameters:\n"
        "  p_bias: {value: 0, unit: rad/s}\nequations:\n  - phi_dot = p - "
        "p_bias\noutputs:\n  phi: rad\n");
  auto experiment = [&](const std::string& file) {
    return "model: roll.yaml\ndata:\n  - {name: flight, file: " + file +
           ", topics: {vehicle_attitude: [phi, rollspeed]}, resample_hz: "
           "50}\nchannels:\n  phi: vehicle_attitude.phi\n  p: "
           "vehicle_attitude.rollspeed\nfit:\n  outputs: [phi]\n";
  };
  Write("ulog.yaml", experiment(ulog));
  const flightid::Experiment e = LoadExperiment(Dir() + "ulog.yaml");
  ASSERT_EQ(e.segments.size(), 1u);
  EXPECT_NEAR(e.segments[0].dt, 0.02, 1e-12);
  // The reader's grid: the attitude's span at 50 Hz.
  io::ULogChannelOptions channels;
  channels.channels = {"vehicle_attitude.phi", "vehicle_attitude.rollspeed"};
  channels.resample_hz = 50;
  const io::ULogChannels read =
      io::FlightLogFromULog(io::ReadULog(ulog), channels);
  EXPECT_EQ(e.segments[0].samples(), static_cast<int>(read.log.rows()));
  EXPECT_GT(e.segments[0].samples(), 3000);  // over 60 s of the 68 s log
  std::string notes;
  for (const auto& n : e.notes) notes += n + "\n";
  EXPECT_NE(notes.find("the logger lost"), std::string::npos) << notes;
  // Truncated: the first 100000 bytes.
  const std::string bytes = testing::ReadFile(ulog);
  Write("cut.ulg", bytes.substr(0, 100000));
  Write("cut.yaml", experiment(Dir() + "cut.ulg"));
  const std::string why = testing::MessageOf<InputError>(
      [&] { LoadExperiment(Dir() + "cut.yaml"); });
  EXPECT_NE(why.find("cut.ulg"), std::string::npos) << why;
  EXPECT_NE(why.find("byte "), std::string::npos) << why;
}

}  // namespace
}  // namespace flightid
