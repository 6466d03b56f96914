// The filter-error method (flightid/identify/filter_error.h): the
// output-error limit F -> 0, a linear flight in Dryden turbulence with its
// truth, the real ATTAS data, and the options.
#include "flightid/identify/filter_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "test_util.h"

namespace flightid {
namespace {

const EstimatedParameter* Noise(const FitSummary& s, const std::string& name) {
  for (const auto& e : s.estimates) {
    if (e.kind == ParameterKind::kNoise && e.name == name) return &e;
  }
  return nullptr;
}

// 5 significant digits: |a - b| <= 0.5e-4 |b|.
bool AgreesTo5Digits(double a, double b) {
  return std::abs(a - b) <= 0.5e-4 * std::abs(b);
}

// F -> 0: with the process noise held at 1e-7 (state unit)/sqrt(s) the gain
// is of the order h F^2 / R ~ 1e-11, so filter error is output error: the
// bundled NT-33A flight (no turbulence) gives the same 10 derivatives and R
// to 5 digits.
TEST(FilterError, NoProcessNoiseIsOutputError) {
  ExperimentSpec spec = io::ReadExperimentFile(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  const Experiment e = LoadExperiment(spec);
  const FitSummary oe =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(oe.converged());
  FilterErrorOptions options;
  options.process_noise = {"w", "q"};
  options.process_noise_start = {1e-7, 1e-7};
  options.estimate_process_noise = false;
  const FitSummary fe = EstimateFilterError(e, options);
  ASSERT_TRUE(fe.converged()) << fe.FullReport();
  EXPECT_EQ(fe.method, FitMethod::kFilterError);
  int compared = 0;
  for (const auto& est : oe.estimates) {
    if (est.kind != ParameterKind::kModel || !est.free) continue;
    const EstimatedParameter* f = fe.Find(est.name);
    ASSERT_NE(f, nullptr);
    std::printf(
        "  %-5s output error %-13.8g filter error %-13.8g sigma %.4g / %.4g\n",
        est.name.c_str(), est.value, f->value, est.standard_error,
        f->standard_error);
    EXPECT_TRUE(AgreesTo5Digits(f->value, est.value)) << est.name;
    EXPECT_TRUE(AgreesTo5Digits(f->standard_error, est.standard_error))
        << est.name;
    ++compared;
  }
  EXPECT_EQ(compared, 10);
  for (Eigen::Index j = 0; j < oe.noise_variance.size(); ++j)
    EXPECT_TRUE(AgreesTo5Digits(fe.noise_variance[j], oe.noise_variance[j]))
        << j;
  ASSERT_NE(Noise(fe, "F_w"), nullptr);
  EXPECT_FALSE(Noise(fe, "F_w")->free);
}

// The flight in moderate Dryden turbulence
// (datasets/flights/nt33a-longitudinal-turbulence, generated with its
// truth): filter error with the Dryden gust states
// (datasets/experiments/nt33a-longitudinal-turbulence) puts every derivative
// within 3 of its own Cramer-Rao sigma of the truth; output error on the same
// data misses by several of its sigma.
TEST(FilterError, LinearFlightInTurbulence) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml"));
  FitPipelineOptions pipeline;
  pipeline.fit = e.spec.fit;
  const FitSummary fe = FitExperiment(e, pipeline);
  ASSERT_TRUE(fe.converged()) << fe.FullReport();
  // Output error of the same aircraft model with the gusts as inputs held
  // at zero (the turbulence unknown).
  ExperimentSpec spec = io::ReadExperimentFile(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml"));
  spec.model_file =
      testing::SourcePath("datasets/models/nt33a_longitudinal_gust.yaml");
  spec.fit.method = FitMethod::kOutputError;
  spec.fit.process_noise.clear();
  spec.fit.initial_state = InitialStateMode::kFirstSample;
  for (const char* gust : {"ug", "wg"}) {
    ChannelSpec zero;
    zero.model_name = gust;
    zero.expression = "0*elevator_deg";
    spec.channels.push_back(zero);
  }
  const Experiment plain = LoadExperiment(spec);
  const FitSummary oe = EstimateOutputError(
      plain, OutputErrorOptions::From(plain.spec.fit, plain));
  ASSERT_TRUE(oe.converged());
  const io::ParameterTable truth = io::ReadParameterTable(testing::SourcePath(
      "datasets/flights/nt33a-longitudinal-turbulence/log.truth.csv"));
  double worst_fe = 0, worst_oe = 0;
  int compared = 0;
  for (const auto& est : fe.estimates) {
    if (est.kind != ParameterKind::kModel || !est.free) continue;
    ASSERT_TRUE(truth.Has(est.name)) << est.name;
    const double t = truth.ValueOr(est.name, 0.0);
    const EstimatedParameter* o = oe.Find(est.name);
    ASSERT_NE(o, nullptr);
    const double fe_sigmas = std::abs(est.value - t) / est.standard_error,
                 oe_sigmas = std::abs(o->value - t) / o->standard_error;
    std::printf(
        "  %-5s truth %-11.5g filter error %-11.5g (%5.2f sigma)  output "
        "error %-11.5g (%6.2f sigma)\n",
        est.name.c_str(), t, est.value, fe_sigmas, o->value, oe_sigmas);
    EXPECT_LT(fe_sigmas, 3.0) << est.name;
    worst_fe = std::max(worst_fe, fe_sigmas);
    worst_oe = std::max(worst_oe, oe_sigmas);
    ++compared;
  }
  EXPECT_EQ(compared, 10);
  std::printf("  worst: filter error %.2f sigma, output error %.2f sigma\n",
              worst_fe, worst_oe);
  EXPECT_GT(worst_oe, 4.0);  // output error's bounds would mislead
  // The process noise: the Dryden intensities of the flight (F_ug = 2.0384,
  // F_wg1 = 1.8195 m/s^1.5) within 3 sigma.
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"F_ug", 2.0384},
        std::pair<const char*, double>{"F_wg1", 1.8195}}) {
    const EstimatedParameter* f = Noise(fe, name);
    ASSERT_NE(f, nullptr) << name;
    std::printf("  %-5s truth %.4g estimate %.4g sigma %.3g\n", name, value,
                f->value, f->standard_error);
    EXPECT_LT(std::abs(f->value - value), 3 * f->standard_error) << name;
  }
  std::printf("  %s\n", fe.BriefReport().c_str());
}

// The bound of a process-noise term (FilterShared): the body model of the
// NT-33A (no gust states) on the turbulence flight, with process noise on u
// and w: bench/filter_error_benchmark's linear case. Its iterates reach the
// bound F_u = 0 at the third iteration. With F as the unknown the likelihood
// is flat in F there (it depends on F^2), and the fit stopped at the optimum
// of the model without F_u (det B 8.50e-18, F_u "not identifiable"); with
// q = F^2 it leaves the bound again to the maximum with F_u > 0 (det B
// 2.74e-18). Against the fit with process noise on w alone the
// likelihood-ratio statistic N/2 ln(det B_w / det B_uw) exceeds 5.41, half
// the 99.9 % point of chi^2 with 1 degree of freedom (Wilks), and F_u is
// more than 3 sigma from 0.
TEST(FilterError, ProcessNoiseLeavesItsBound) {
  ExperimentSpec spec = io::ReadExperimentFile(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml"));
  spec.model_file =
      testing::SourcePath("datasets/models/nt33a_longitudinal_body.yaml");
  spec.fit.process_noise = {"u", "w"};
  const Experiment both = LoadExperiment(spec);
  const FitSummary uw =
      EstimateFilterError(both, FilterErrorOptions::From(both.spec.fit, both));
  ASSERT_TRUE(uw.converged()) << uw.FullReport();
  spec.fit.process_noise = {"w"};
  const Experiment w_only = LoadExperiment(spec);
  const FitSummary w = EstimateFilterError(
      w_only, FilterErrorOptions::From(w_only.spec.fit, w_only));
  ASSERT_TRUE(w.converged()) << w.FullReport();
  const double N = static_cast<double>(both.segments[0].samples());
  const double statistic =
      N / 2 * std::log(w.history.back().det_r / uw.history.back().det_r);
  std::printf("  det B: noise on u, w %.6g; on w %.6g; N/2 ln ratio %.1f\n",
              uw.history.back().det_r, w.history.back().det_r, statistic);
  EXPECT_GT(statistic, 5.41);
  const EstimatedParameter* f_u = Noise(uw, "F_u");
  ASSERT_NE(f_u, nullptr);
  EXPECT_TRUE(f_u->identifiable);
  EXPECT_GT(f_u->value, 3 * f_u->standard_error)
      << f_u->value << " +- " << f_u->standard_error;
}

// The real ATTAS short-period data (Jategaonkar 2015 supplement): filter
// error with process noise on alpha and q converges, and its estimates are
// within 3 sigma (its own) of output error's. The note of the run gives det R,
// F and the time.
TEST(FilterError, AttasShortPeriod) {
  if (!std::filesystem::exists(testing::SharedPath(
          "flight-data/attas-short-period/attas_elv1.csv"))) {
    GTEST_SKIP() << "../shared/flight-data/attas-short-period is absent (it "
                    "is not part of a user's clone); the ATTAS test runs on "
                    "developer and CI machines";
  }
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/attas-short-period/experiment.yaml"));
  const FitSummary oe =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(oe.converged());
  FilterErrorOptions options = FilterErrorOptions::From(e.spec.fit, e);
  options.process_noise = {"alpha", "q"};
  const FitSummary fe = EstimateFilterError(e, options);
  ASSERT_TRUE(fe.converged()) << fe.FullReport();
  for (const auto& est : oe.estimates) {
    if (est.kind != ParameterKind::kModel || !est.free) continue;
    const EstimatedParameter* f = fe.Find(est.name);
    ASSERT_NE(f, nullptr);
    const double sigmas = std::abs(f->value - est.value) / f->standard_error;
    std::printf(
        "  %-4s output error %-11.5g filter error %-11.5g sigma %-9.3g "
        "(%4.2f sigma apart)\n",
        est.name.c_str(), est.value, f->value, f->standard_error, sigmas);
    EXPECT_LT(sigmas, 3.0) << est.name;
  }
  std::printf("  det R: output error %.5g, filter error %.5g; %s\n",
              oe.noise_variance.prod(), fe.noise_variance.prod(),
              fe.log.c_str());
  std::printf("  %s\n", fe.BriefReport().c_str());
}

// Options a file gives: a name that is neither a state nor an input is one
// InputError naming the experiment file and the line of process_noise.
TEST(FilterError, UnknownProcessNoiseName) {
  ExperimentSpec spec = io::ReadExperimentFile(testing::SourcePath(
      "datasets/experiments/nt33a-longitudinal/experiment.yaml"));
  spec.fit.method = FitMethod::kFilterError;
  spec.fit.process_noise = {"q", "qq"};
  spec.fit.process_noise_line = 17;
  const Experiment e = LoadExperiment(spec);
  const std::string message = testing::MessageOf<InputError>(
      [&] { FilterErrorOptions::From(e.spec.fit, e); });
  EXPECT_NE(message.find("experiment.yaml:17"), std::string::npos) << message;
  EXPECT_NE(message.find("'qq' is neither a state nor an input"),
            std::string::npos)
      << message;
}

// An estimated shift is output error's: filter error refuses it, naming the
// experiment file and the channel's line, before any filtering.
TEST(FilterError, RefusesAnEstimatedShift) {
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/nt33a-multisine-elevator-delay/experiment.yaml"));
  ASSERT_EQ(e.shifts.size(), 1u);
  const std::string message = testing::MessageOf<InputError>(
      [&] { EstimateFilterError(e, FilterErrorOptions()); });
  EXPECT_NE(
      message.find("experiment.yaml:" + std::to_string(e.shifts.front().line)),
      std::string::npos)
      << message;
  EXPECT_NE(message.find("channel de: shift: estimate needs output error"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace flightid
