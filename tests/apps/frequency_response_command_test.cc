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
#include "command_runner.h"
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

// --parameters=DIR: the bands drawn about the experiment's model at a fit's
// estimates, and the output says so; without it, about the model file's
// values. The 3-2-1-1's start values are about 30 % off (the model file
// says), so about them fewer estimates are inside than about the fit (the
// statistics of the count: tests/pipeline/frequency_response_pipeline_test.cc).
TEST(FrequencyResponseCommand, ComparesWithTheModelAtAFitsEstimates) {
  const std::string dir = testing::FreshFolder("fr_cmd_parameters");
  const std::string experiment = testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml");
  FitCommand fit;
  fit.experiment = experiment;
  fit.out = dir + "/fit";
  fit.quiet = true;
  const testing::Ran fitted = testing::RunCommand(RunFit, fit);
  ASSERT_EQ(fitted.code, kExitOk) << fitted.err;
  FrequencyResponseCommand c;
  c.experiment = experiment;
  c.parameters = fit.out;
  c.out = dir + "/fr";
  c.resolution_spaced = true;
  const testing::Ran at_fit = testing::RunCommand(RunFrequencyResponse, c);
  ASSERT_EQ(at_fit.code, kExitOk) << at_fit.err;
  std::printf("%s", at_fit.out.c_str());
  const std::string model_line = "model: nt33a_longitudinal_body (";
  EXPECT_NE(at_fit.out.find(model_line), std::string::npos) << at_fit.out;
  EXPECT_NE(at_fit.out.find(") with the estimates of " + fit.out +
                            ", linearized at zero"),
            std::string::npos)
      << at_fit.out;
  EXPECT_NE(at_fit.out.find("evenly spaced frequencies"), std::string::npos);
  const std::string csv = testing::ReadFile(c.out + "/frequency_response.csv");
  EXPECT_NE(csv.find("the 95 % bands drawn about it): nt33a_longitudinal_body"),
            std::string::npos);
  EXPECT_NE(csv.find("with the estimates of " + fit.out), std::string::npos);
  EXPECT_NE(csv.find(",model_magnitude_db,model_phase_deg,"),
            std::string::npos);
  // q/de, the pair with the most informative frequencies: "k of n".
  auto inside = [](const std::string& text) {
    const size_t at = text.find("  q/de ");
    const size_t of = text.find(" of ", at);
    EXPECT_NE(of, std::string::npos) << text;
    const size_t start = text.rfind(' ', of - 1) + 1;
    return std::stoi(text.substr(start, of - start));
  };
  // Without --parameters: the model file's values, said as much.
  c.parameters.clear();
  c.out.clear();
  const testing::Ran at_file = testing::RunCommand(RunFrequencyResponse, c);
  ASSERT_EQ(at_file.code, kExitOk) << at_file.err;
  EXPECT_NE(at_file.out.find(") at its file values, linearized at zero"),
            std::string::npos)
      << at_file.out;
  EXPECT_LT(inside(at_file.out), inside(at_fit.out));
}

// A bad --parameters: one line naming the folder, exit 2, nothing written.
TEST(FrequencyResponseCommand, BadParametersFolderIsOneMessageAndExitCode2) {
  const std::string dir = testing::FreshFolder("fr_cmd_bad_parameters");
  FrequencyResponseCommand c;
  c.experiment = testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml");
  c.out = dir + "/fr";
  // No such folder; a folder that holds no fit.
  std::filesystem::create_directories(dir + "/empty");
  for (const std::string& bad : {dir + "/absent", dir + "/empty"}) {
    c.parameters = bad;
    const testing::Ran r = testing::RunCommand(RunFrequencyResponse, c);
    EXPECT_EQ(r.code, kExitBadInput) << bad;
    EXPECT_TRUE(testing::IsOneLine(r.err)) << r.err;
    EXPECT_EQ(r.err.rfind("flightid frequency-response: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(std::filesystem::exists(c.out));
  }
  // A fit of another model (the lateral one): its parameters are not the
  // longitudinal model's.
  FitCommand fit;
  fit.experiment =
      testing::SourcePath("datasets/experiments/nt33a-lateral/experiment.yaml");
  fit.out = dir + "/lateral";
  fit.quiet = true;
  ASSERT_EQ(testing::RunCommand(RunFit, fit).code, kExitOk);
  c.parameters = fit.out;
  const testing::Ran r = testing::RunCommand(RunFrequencyResponse, c);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(testing::IsOneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("--parameters=" + fit.out + ": the fit is of " +
                       testing::SourcePath(
                           "datasets/models/nt33a_lateral_body_primed.yaml") +
                       " and estimated 'Yv'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(c.out));
}

// `flightid report`: a frequency-domain fit's report has the equivalent
// system of its most coherent pair by default, --equivalent asks for another;
// a malformed --equivalent is exit 2 naming the flag, with the report left as
// it was.
TEST(ReportCommand, WritesTheEquivalentSystemSection) {
  const std::string dir = ::testing::TempDir() + "report_equivalent";
  std::filesystem::remove_all(dir);
  FitCommand fit;
  fit.experiment = LateralWithBand(dir);
  fit.out = dir + "/fit";
  fit.quiet = true;
  std::ostringstream o, e;
  ASSERT_EQ(RunFit(fit, o, e), kExitOk) << e.str();
  std::ostringstream o1, e1;
  ASSERT_EQ(RunReport({fit.out, "", ""}, o1, e1), kExitOk) << e1.str();
  const std::string by_default = testing::ReadFile(fit.out + "/report.html");
  EXPECT_NE(by_default.find("<h3>Low-order equivalent system"),
            std::string::npos);
  EXPECT_NE(by_default.find("The default for a frequency-domain fit"),
            std::string::npos);
  std::ostringstream o2, e2;
  ASSERT_EQ(RunReport({fit.out, "", "r/dr:1/2,band=0.5-9"}, o2, e2), kExitOk)
      << e2.str();
  const std::string asked = testing::ReadFile(fit.out + "/report.html");
  EXPECT_NE(asked.find("<h3>Low-order equivalent system r / dr</h3>"),
            std::string::npos);
  EXPECT_NE(asked.find("0.5 to 9 rad/s"), std::string::npos);
  std::ostringstream o3, e3;
  EXPECT_EQ(RunReport({fit.out, "", "r/dr:9/2"}, o3, e3), kExitBadInput);
  EXPECT_NE(e3.str().find("--equivalent=r/dr:9/2: the orders are whole "
                          "numbers from 0 to 4"),
            std::string::npos)
      << e3.str();
  EXPECT_EQ(testing::ReadFile(fit.out + "/report.html"), asked);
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
