#include "flightid/io/experiment_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ExperimentFile, ResolvesPathsAndReadsOptions) {
  const std::string path = Write(
      "exp.yaml",
      "model: m.yaml\ntime: t\ndata:\n  - {name: a, file: a.csv, window: [1, "
      "2]}\n"
      "  - b.csv\nchannels:\n  alpha: {column: AOA, unit: deg, shift: -0.02}\n"
      "  da: {expression: \"(r - l)/2\", unit: deg}\n"
      "fit:\n  outputs: [alpha]\n  noise: {alpha: 1e-6}\n  interpolation: "
      "zoh\n");
  const ExperimentSpec e = ReadExperimentFile(path);
  EXPECT_EQ(e.model_file, ::testing::TempDir() + "m.yaml");
  ASSERT_EQ(e.data.size(), 2u);
  EXPECT_EQ(e.data[1].name, "segment2");
  EXPECT_DOUBLE_EQ(*e.data[0].window_end, 2.0);
  EXPECT_NEAR(e.channels[0].to_si, 3.14159265358979323846 / 180, 1e-16);
  EXPECT_DOUBLE_EQ(e.channels[0].shift, -0.02);
  EXPECT_EQ(e.channels[1].expression, "(r - l)/2");
  EXPECT_FALSE(e.fit.estimate_noise);
  EXPECT_EQ(e.fit.interpolation, InputInterpolation::kZeroOrderHold);
}

std::string ErrorOf(const std::string& text) {
  try {
    ReadExperimentFile(Write("bad.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentFile, Errors) {
  const std::string p = ::testing::TempDir() + "bad.yaml";
  EXPECT_EQ(
      ErrorOf("model: m.yaml\ndata: [a.csv]\nfit:\n  methd: output_error\n"),
      p + ":4:3: unknown key 'methd' in fit (did you mean 'method'?) (expected "
          "method, outputs, "
          "initial_state, noise, biases, interpolation, max_iterations, "
          "convergence, resample_hz, start_values, robust_loss, robust_scale, "
          "f_in, f_out, multiple_shooting, shooting_interval, cross_check, "
          "band, frequency_spacing, process_noise, process_noise_fixed)");
  EXPECT_EQ(
      ErrorOf("model: m.yaml\ndata: [a.csv]\nfit: {method: least_squares}\n"),
      p + ":3:15: method must be output_error, equation_error, "
          "stepwise_regression, filter_error, stabilized_output_error, "
          "frequency_equation_error, frequency_output_error or "
          "flight_path_reconstruction");
  EXPECT_EQ(ErrorOf("model: m.yaml\n"),
            p + ":1:1: the experiment has no data (data: - {file: log.csv})");
  EXPECT_EQ(ErrorOf("model: m.yaml\ndata: [a.csv]\nchannels:\n  de: {column: "
                    "x, expression: y}\n"),
            p + ":4:3: channel de needs exactly one of column: or expression:");
  EXPECT_EQ(ErrorOf(""), p + ": empty experiment file");
}

// The frequency-domain keys: the band in Hz, the spacing, and the band the
// frequency-domain methods need.
TEST(ExperimentFile, FrequencyDomainOptions) {
  const ExperimentSpec e =
      ReadExperimentFile(Write("freq.yaml",
                               "model: m.yaml\ndata: [a.csv]\nfit:\n  method: "
                               "frequency_output_error\n  band: [0.1, 1.5]\n  "
                               "frequency_spacing: 0.02\n"));
  EXPECT_EQ(e.fit.method, FitMethod::kFrequencyOutputError);
  EXPECT_DOUBLE_EQ(e.fit.band_min_hz, 0.1);
  EXPECT_DOUBLE_EQ(e.fit.band_max_hz, 1.5);
  EXPECT_DOUBLE_EQ(e.fit.frequency_spacing_hz, 0.02);
  const std::string p = ::testing::TempDir() + "bad.yaml";
  EXPECT_EQ(ErrorOf("model: m.yaml\ndata: [a.csv]\nfit:\n  method: "
                    "frequency_equation_error\n"),
            p + ":4:11: method frequency_equation_error needs the frequency "
                "band: band: [f0, f1] (Hz)");
  EXPECT_EQ(ErrorOf("model: m.yaml\ndata: [a.csv]\nfit: {band: [2, 1]}\n"),
            p + ":3:17: band f1 must be above f0 (Hz)");
  EXPECT_EQ(ErrorOf("model: m.yaml\ndata: [a.csv]\nfit: {band: 1}\n"),
            p + ":3:13: band must be [f0, f1] in Hz");
  EXPECT_EQ(ErrorOf("model: m.yaml\ndata: [a.csv]\nfit: {frequency_spacing: "
                    "-1}\n"),
            p + ":3:26: frequency_spacing must be positive (Hz; 0 = the "
                "record resolution)");
}

TEST(ExperimentFile, RefusesWhatIsNotARegularFile) {
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(testing::MessageOf<InputError>([&] { ReadExperimentFile(dir); }),
            dir +
                ": not a regular file (a directory); flightid reads its "
                "inputs only from regular files");
  EXPECT_EQ(testing::MessageOf<InputError>(
                [&] { ReadExperimentFile(dir + "no_such_experiment.yaml"); }),
            dir +
                "no_such_experiment.yaml: cannot open experiment file for "
                "reading");
}

}  // namespace
}  // namespace flightid::io
