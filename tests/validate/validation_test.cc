#include "flightid/validate/validation.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "flightid/core/error.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/pipeline/validate_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

// One real fit of the bundled lateral maneuver, written as `flightid fit --out`
// would, and read back as `flightid validate` reads it.
class ValidationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ::testing::TempDir() + "validation_fit";
    const Experiment e = LoadExperiment(testing::SourcePath(
        "datasets/experiments/nt33a-lateral/experiment.yaml"));
    FitPipelineOptions options;
    options.fit = e.spec.fit;
    WriteFitFolder(FittedModelOf(FitExperiment(e, options), e.model, dir_),
                   false);
  }
  static ValidationReport Against(const std::string& table) {
    return ValidateFit(LoadFittedModel(dir_), table).report;
  }
  static std::string dir_;
};
std::string ValidationTest::dir_;

TEST_F(ValidationTest,
       AgainstTheTruthEveryDerivativePassesAndModesAreCompared) {
  const ValidationReport v =
      Against(testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  EXPECT_EQ(v.derivatives.size(), 12u);
  EXPECT_EQ(v.failed(), 0) << v.FormatText();
  EXPECT_EQ(v.mode_checks.size(),
            5u);  // spiral, roll, Dutch roll wn, zeta, period
  for (const auto& c : v.mode_checks)
    EXPECT_LT(std::abs(c.relative), 0.025) << c.mode << " " << c.quantity;
  // The longitudinal rows of the table have no estimate here: listed, not
  // ignored.
  EXPECT_NE(std::find(v.unmatched_reference.begin(),
                      v.unmatched_reference.end(), "Mq"),
            v.unmatched_reference.end());
}

TEST_F(ValidationTest, ToleranceAndSigmaColumnsAndUnitConversion) {
  const std::string table = ::testing::TempDir() + "ref.csv";
  // Lp_prime with a tolerance it violates, Nr_prime with a sigma, Lda_prime in
  // 1/(s^2 deg): converted.
  std::ofstream(table) << "name,value,unit,note,sigma,tolerance\n"
                       << "Lp_prime,-1.9,1/s,wind tunnel,,0.01\n"
                       << "Nr_prime,-0.19,1/s,handbook,0.01,\n"
                       << "Lda_prime,0.10504,1/s^2/deg,,,\n"
                       << "Qq,1,-,not in the model,,\n";
  const ValidationReport v = Against(table);
  ASSERT_EQ(v.derivatives.size(), 3u);
  for (const auto& d : v.derivatives) {
    if (d.name == "Lp_prime") {
      EXPECT_FALSE(d.pass);  // |-2.03 + 1.9| > 0.01
    }
    if (d.name == "Nr_prime") {
      EXPECT_TRUE(d.pass);  // 1.6 combined sigma
      EXPECT_NEAR(d.reference_sigma, 0.01, 1e-15);
    }
    if (d.name == "Lda_prime") {
      EXPECT_NEAR(d.reference, 0.10504 * 180 / 3.14159265358979323846, 1e-9);
    }
  }
  EXPECT_NE(std::find(v.unmatched_reference.begin(),
                      v.unmatched_reference.end(), "Qq"),
            v.unmatched_reference.end());
}

TEST_F(ValidationTest, DimensionMismatchAndMissingFitAreErrors) {
  const std::string table = ::testing::TempDir() + "bad_ref.csv";
  std::ofstream(table) << "name,value,unit\nLp_prime,-2,1/s^2\n";
  try {
    Against(table);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "bad_ref.csv:2:3: Lp_prime has unit '1/s^2' in the table"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadFittedModel(::testing::TempDir() + "no_such_fit"),
               InputError);
}

}  // namespace
}  // namespace flightid
