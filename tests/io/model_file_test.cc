#include "flightid/io/model_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseModelFile(text, "m.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, ReadsTheBundledShortPeriodModel) {
  const ModelDefinition m = ReadModelFile(
      testing::SourcePath("datasets/models/short_period_bias.yaml"));
  EXPECT_EQ(m.name, "short_period_bias");
  ASSERT_EQ(m.states.size(), 2u);
  EXPECT_EQ(m.states[1].name, "q");
  EXPECT_EQ(m.states[1].DisplayUnit(), "rad/s");
  ASSERT_EQ(m.parameters.size(), 8u);
  EXPECT_DOUBLE_EQ(m.parameters[5].value, -2.73646);
  ASSERT_EQ(m.equations.size(), 2u);
  EXPECT_EQ(m.equations[0].target, "alpha_dot");
  EXPECT_EQ(m.equations[0].expression, "Z0 + Za*alpha + (1 + Zq)*q + Zde*de");
  // "  - alpha_dot = Z0 ...": the item starts at column 5, its expression 12
  // characters later.
  EXPECT_EQ(m.equations[0].where.column, 5 + 12);
  EXPECT_EQ(m.equations[0].target_where.column, 5);
  ASSERT_EQ(m.outputs.size(), 2u);
  EXPECT_EQ(m.outputs[0].equation.expression, "alpha");
}

TEST(ModelFile, ParametersWithUnitsBoundsAndPriors) {
  const ModelDefinition m = ParseModelFile(
      "states: {u: m/s}\nparameters:\n  Xu: {value: -0.05, unit: 1/s, bounds: "
      "[-1, 0], prior: {value: -0.04, sigma: 0.01}}\n"
      "  V0: {value: 100, unit: kt, free: false}\nconstants:\n  g: {value: "
      "32.174, unit: ft/s^2}\n",
      "m.yaml");
  EXPECT_DOUBLE_EQ(*m.parameters[0].lower, -1.0);
  EXPECT_DOUBLE_EQ(*m.parameters[0].prior_sigma, 0.01);
  EXPECT_FALSE(m.parameters[1].free);
  EXPECT_DOUBLE_EQ(m.parameters[1].value, 100 * 1852.0 / 3600.0);
  EXPECT_EQ(m.parameters[1].DisplayUnit(), "m/s");
  EXPECT_NEAR(m.constants[0].value, 32.174 * 0.3048, 1e-12);
}

TEST(ModelFile, ErrorsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf("states: {alpha: rad}\nequatons: []\n"),
            "m.yaml:2:1: unknown key 'equatons' in the model file (did you "
            "mean 'equations'?) "
            "(expected name, description, states, inputs, parameters, "
            "constants, definitions, "
            "equations, outputs, tables, include)");
  EXPECT_EQ(
      ErrorOf("states:\n  alpha: radd\n"),
      "m.yaml:2:10: column 1 of unit 'radd': unknown unit 'radd' (known: m ft "
      "in km nmi kg "
      "slug lbm s min h K N lbf Pa hPa psf psi rad deg kt mph g Hz rpm -)");
  EXPECT_NE(ErrorOf("states: [alpha\n").find("m.yaml:2:1: YAML syntax"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("parameters:\n  Mq: {value: abc}\n"),
            "m.yaml:2:15: value of Mq 'abc' is not a number");
  EXPECT_EQ(ErrorOf("parameters:\n  Mq: {value: -1, bounds: [0, 1]}\n"),
            "m.yaml:2:15: start value of Mq is outside its bounds");
  EXPECT_EQ(ErrorOf("equations:\n  - alpha_dot\n"),
            "m.yaml:2:5: an equation must read 'name = expression'");
  EXPECT_EQ(ErrorOf(""), "m.yaml: empty model file");
}

// include: the included file's declarations come first and keep their own
// file in error locations; a missing file and a cycle are named.
TEST(ModelFile, IncludeMergesAndReportsWhere) {
  const std::string dir = ::testing::TempDir() + "/flightid_include";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/common.yaml")
      << "states: {alpha: rad}\nparameters: {Ma: -4.0}\n";
  std::ofstream(dir + "/top.yaml")
      << "include: common.yaml\nstates: {q: rad/s}\nequations:\n"
         "  - alpha_dot = q\n  - q_dot = Ma*alpha\noutputs: {q: rad/s}\n";
  const ModelDefinition m = ReadModelFile(dir + "/top.yaml");
  ASSERT_EQ(m.states.size(), 2u);
  EXPECT_EQ(m.states[0].name, "alpha");
  EXPECT_EQ(m.states[0].where.file, dir + "/common.yaml");
  EXPECT_EQ(m.parameters[0].name, "Ma");
  std::ofstream(dir + "/missing.yaml") << "include: [nowhere.yaml]\n";
  const std::string missing = testing::MessageOf<InputError>(
      [&] { ReadModelFile(dir + "/missing.yaml"); });
  EXPECT_NE(missing.find("missing.yaml:1:10: cannot read the included model "
                         "file"),
            std::string::npos)
      << missing;
  std::ofstream(dir + "/self.yaml") << "include: self.yaml\n";
  const std::string cycle = testing::MessageOf<InputError>(
      [&] { ReadModelFile(dir + "/self.yaml"); });
  EXPECT_NE(cycle.find("include nests deeper than 8 files"), std::string::npos)
      << cycle;
}

// A model file, or a file it includes, that is a device or over the size
// limit is refused before it is read, and the message says why; a missing
// include keeps its short message.
TEST(ModelFile, RefusesDevicesAndOversizedFiles) {
  const std::string dir = ::testing::TempDir() + "/flightid_include_limits";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(testing::MessageOf<InputError>([] { ReadModelFile("/dev/zero"); }),
            "/dev/zero: not a regular file (a character device); flightid "
            "reads its inputs only from regular files");
  std::ofstream(dir + "/device.yaml") << "include: /dev/zero\n";
  EXPECT_EQ(testing::MessageOf<InputError>(
                [&] { ReadModelFile(dir + "/device.yaml"); }),
            dir +
                "/device.yaml:1:10: cannot read the included model file "
                "/dev/zero: not a regular file (a character device); "
                "flightid reads its inputs only from regular files");
  std::ofstream(dir + "/big.yaml") << "states: {alpha: rad}\n";  // 21 bytes
  std::ofstream(dir + "/top.yaml") << "include: big.yaml\n";     // 18 bytes
  ReadLimits limits;
  limits.max_yaml_bytes = 20;
  EXPECT_EQ(testing::MessageOf<InputError>(
                [&] { ReadModelFile(dir + "/top.yaml", limits); }),
            dir + "/top.yaml:1:10: cannot read the included model file " + dir +
                "/big.yaml: the model file is 21 bytes, over the limit of 20 "
                "bytes; raise it with FLIGHTID_MAX_YAML_BYTES=21 in the "
                "environment (ReadLimits::max_yaml_bytes in the library)");
  limits.max_yaml_bytes = 21;
  EXPECT_EQ(ReadModelFile(dir + "/top.yaml", limits).states.size(), 1u);
  std::ofstream(dir + "/missing.yaml") << "include: [nowhere.yaml]\n";
  EXPECT_EQ(testing::MessageOf<InputError>(
                [&] { ReadModelFile(dir + "/missing.yaml"); }),
            dir + "/missing.yaml:1:10: cannot read the included model file " +
                dir + "/nowhere.yaml");
}

}  // namespace
}  // namespace flightid::io
