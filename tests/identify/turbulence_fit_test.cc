// Output error in turbulence (datasets/experiments/six-dof-turbulence): the
// bundled 6-DOF flight in light Dryden turbulence, fitted with the gusts
// unknown. Output error models measurement noise only, so the turbulence is
// colored residual: the Cramer-Rao bounds understate the errors of the 22
// coefficients several times over, while the standard errors corrected for
// colored residuals (Morelli & Klein, J. Aircraft 34(6), 1997) cover the
// truth (the model file's values, which flew the data) within 3 sigma.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "test_util.h"

namespace flightid {
namespace {

TEST(TurbulenceFit, CorrectedStandardErrorsCoverTheTruth) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/six-dof-turbulence/experiment.yaml"));
  const FitSummary fit =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(fit.converged());
  const ModelDefinition truth =
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml"));
  double worst_plain = 0, worst_corrected = 0;
  int compared = 0;
  for (const auto& est : fit.estimates) {
    if (est.kind != ParameterKind::kModel || !est.free) continue;
    double value = 0;
    for (const auto& p : truth.parameters) {
      if (p.name == est.name) value = p.value;
    }
    const double plain = std::abs(est.value - value) / est.standard_error,
                 corrected =
                     std::abs(est.value - value) / est.corrected_standard_error;
    std::printf("  %-5s error %6.2f sigma (Cramer-Rao), %5.2f corrected\n",
                est.name.c_str(), plain, corrected);
    worst_plain = std::max(worst_plain, plain);
    worst_corrected = std::max(worst_corrected, corrected);
    EXPECT_LT(corrected, 3.0) << est.name;
    ++compared;
  }
  EXPECT_EQ(compared, 22);
  EXPECT_GT(worst_plain, 5.0);  // the bounds alone would mislead
}

}  // namespace
}  // namespace flightid
