// `flightid frequency-response` and `flightid fit --recursive`
// (apps/frequency_response_command.cc, apps/fit_command.cc) on the bundled
// NT-33A flights: what they print and write, and bad input refused with exit
// 2 and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "command.h"
#include "commands.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

// The lateral experiment with the band 0.05-1.5 Hz and method
// frequency_equation_error, written with absolute paths.
std::string LateralWithBand(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/lateral.yaml";
  std::ofstream f(path);
  f << "model: "
    << testing::SourcePath("datasets/models/nt33a_lateral_body_primed.yaml")
    << "\ntime: time_s\ndata:\n  - name: doublets\n    file: "
    << testing::SourcePath("datasets/flights/nt33a-lateral-doublets/log.csv")
    << "\n    initial_state: {beta: 0, p: 0, r: 0, phi: 0}\n"
       "channels:\n  da: {column: aileron_deg, unit: deg}\n"
       "  dr: {column: rudder_deg, unit: deg}\n"
       "  beta: {column: beta_deg, unit: deg}\n"
       "  p: {column: p_dps, unit: deg/s}\n  r: {column: r_dps, unit: deg/s}\n"
       "  phi: {column: phi_deg, unit: deg}\n  ay: ay_mps2\n"
       "fit:\n  method: frequency_equation_error\n  outputs: [beta, p, r, phi, "
       "ay]\n  band: [0.05, 1.5]\n";
  return path;
}

TEST(FrequencyResponseCommand, WritesTheResponsesAndTheEquivalentSystem) {
  const std::string out = ::testing::TempDir() + "fr_cmd_ok";
  std::filesystem::remove_all(out);
  FrequencyResponseCommand c;
  c.experiment = testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml");
  c.out = out;
  c.band = "0.05,1.5";
  c.equivalent = "q/de:1/2";
  std::ostringstream o, e;
  ASSERT_EQ(RunFrequencyResponse(c, o, e), kExitOk) << e.str();
  std::printf("%s", o.str().c_str());
  EXPECT_NE(o.str().find("q/de"), std::string::npos);
  EXPECT_NE(o.str().find("MIL-STD-1797A"), std::string::npos);
  const std::string csv = testing::ReadFile(out + "/frequency_response.csv");
  EXPECT_NE(csv.find("\nq,de,"), std::string::npos) << csv.substr(0, 200);
  EXPECT_TRUE(std::filesystem::exists(out + "/equivalent_system.csv"));
}

TEST(FrequencyResponseCommand, BadFlagsAreOneMessageAndExitCode2) {
  const std::string out = ::testing::TempDir() + "fr_cmd_bad";
  std::filesystem::remove_all(out);
  FrequencyResponseCommand c;
  c.experiment = testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml");
  c.out = out;
  c.band = "0.05,fast";
  std::ostringstream o, e;
  EXPECT_EQ(RunFrequencyResponse(c, o, e), kExitBadInput);
  EXPECT_EQ(e.str(),
            "flightid frequency-response: --fr_band=0.05,fast: fast is not a "
            "number\n");
  c.band = "";
  c.equivalent = "q/dx:1/2";
  std::ostringstream o2, e2;
  EXPECT_EQ(RunFrequencyResponse(c, o2, e2), kExitBadInput);
  EXPECT_NE(e2.str().find("dx"), std::string::npos) << e2.str();
  EXPECT_FALSE(std::filesystem::exists(out));
}

// The real-time estimator replayed: the convergence table and, at the end,
// the batch estimate (the library test checks the digits).
TEST(RecursiveFitCommand, PrintsTheConvergenceAndEndsOnTheBatchEstimate) {
  const std::string experiment =
      LateralWithBand(::testing::TempDir() + "recursive_cmd");
  std::ostringstream o, e;
  ASSERT_EQ(RunRecursiveFit({experiment, 5.0}, o, e), kExitOk) << e.str();
  std::printf("%s", o.str().c_str());
  EXPECT_NE(o.str().find("Ndr_prime"), std::string::npos);
  // Without a band: exit 2, naming the file.
  std::ostringstream o2, e2;
  EXPECT_EQ(
      RunRecursiveFit({testing::SourcePath("datasets/experiments/nt33a-lateral/"
                                           "experiment.yaml"),
                       5.0},
                      o2, e2),
      kExitBadInput);
  EXPECT_NE(e2.str().find("fit: band: [f0, f1]"), std::string::npos)
      << e2.str();
}

}  // namespace
}  // namespace flightid::apps
