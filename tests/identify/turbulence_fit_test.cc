// Output error in turbulence (datasets/experiments/six-dof-turbulence): the
// bundled 6-DOF flight in light Dryden turbulence, fitted with the gusts
// unknown. Output error models measurement noise only, so the turbulence is
// colored residual: the Cramer-Rao bounds understate the errors of the 22
// coefficients several times over, while the standard errors corrected for
// colored residuals (Morelli & Klein, J. Aircraft 34(6), 1997) cover the
// truth (the model file's values, which flew the data) within 3 sigma.
// Filter error (datasets/experiments/six-dof-turbulence-filter-error) with
// the gusts as the states of the flight's own Dryden forming filters
// (datasets/models/six_dof_dryden.yaml) puts every coefficient within 3 of its
// Cramer-Rao sigma of the truth, and the estimated process noise F within 3
// of its sigma of the Dryden intensities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flightid/identify/filter_error.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/simulate/turbulence.h"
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

// Jategaonkar 2015, ch. 5: with the process noise modelled, the Cramer-Rao
// bounds from the innovations are the errors' own; 3 sigma per coefficient.
// The truth of the 22 coefficients is the flight's truth table; that of the
// process noise the unit-intensity gains of MIL-F-8785C light turbulence at
// h = 150 m, V = 104.67 m/s, b = 14.5 m (the flight's maneuver.yaml; the
// intensities and scale lengths from flightid/simulate/turbulence.h, which
// flew it; the gains as six_dof_dryden.yaml derives them): F_ug = sigma_u
// sqrt(2 V/Lu), F_vg1 = sigma_v sqrt(V/Lv), F_wg1 = sigma_w sqrt(V/Lw), F_pg =
// sqrt(pi) H_p(0)/tp.
TEST(TurbulenceFit, FilterErrorWithDrydenStatesCoversTheTruth) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/six-dof-turbulence-filter-error/experiment.yaml"));
  const FitSummary fit =
      EstimateFilterError(e, FilterErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(fit.converged()) << fit.FullReport();
  const io::ParameterTable truth = io::ReadParameterTable(
      testing::SourcePath("datasets/flights/six-dof-turbulence/log.truth.csv"));
  double worst = 0;
  int compared = 0;
  for (const auto& est : fit.estimates) {
    if (est.kind != ParameterKind::kModel || !est.free) continue;
    ASSERT_TRUE(truth.Has(est.name)) << est.name;
    const double t = truth.ValueOr(est.name, 0.0),
                 sigmas = std::abs(est.value - t) / est.standard_error;
    std::printf(
        "  %-5s truth %-10.5g estimate %-10.5g +- %-9.3g (%4.2f sigma)\n",
        est.name.c_str(), t, est.value, est.standard_error, sigmas);
    EXPECT_LT(sigmas, 3.0) << est.name;
    worst = std::max(worst, sigmas);
    ++compared;
  }
  EXPECT_EQ(compared, 22);
  std::printf("  worst %.2f Cramer-Rao sigma\n", worst);
  constexpr double kPi = 3.14159265358979323846;
  const DrydenTurbulence t = DrydenLowAltitude("light", 150.0, 104.67, 14.5);
  const double V = t.airspeed, tp = 4 * t.span / (kPi * V),
               Hp0 = t.sigma_w * std::sqrt(0.8 / V) *
                     std::pow(kPi / (4 * t.span), 1.0 / 6) /
                     std::cbrt(t.length_w);
  const std::pair<const char*, double> dryden[] = {
      {"F_ug", t.sigma_u * std::sqrt(2 * V / t.length_u)},
      {"F_vg1", t.sigma_v * std::sqrt(V / t.length_v)},
      {"F_wg1", t.sigma_w * std::sqrt(V / t.length_w)},
      {"F_pg", std::sqrt(kPi) * Hp0 / tp}};
  for (const auto& [name, value] : dryden) {
    const EstimatedParameter* f = nullptr;
    for (const auto& est : fit.estimates) {
      if (est.kind == ParameterKind::kNoise && est.name == name) f = &est;
    }
    ASSERT_NE(f, nullptr) << name;
    std::printf("  %-5s truth %.5g estimate %.5g +- %.3g\n", name, value,
                f->value, f->standard_error);
    EXPECT_LT(std::abs(f->value - value), 3 * f->standard_error) << name;
  }
  std::printf("  %s\n", fit.BriefReport().c_str());
}

}  // namespace
}  // namespace flightid
