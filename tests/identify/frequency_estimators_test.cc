// Frequency-domain equation and output error (flightid/identify/
// frequency_estimators.h) on the bundled simulated NT-33A flights
// (datasets/flights/nt33a-*): the estimates against the simulation's truth
// (log.truth.csv) and against time-domain output error on the same data.
#include "flightid/identify/frequency_estimators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/parameter_table.h"
#include "test_util.h"

namespace flightid {
namespace {

struct Case {
  const char* experiment;
  const char* truth;
  double f0, f1;  // Hz
};

Experiment Load(const Case& c, FitMethod method) {
  ExperimentSpec spec =
      io::ReadExperimentFile(testing::SourcePath(c.experiment));
  spec.fit.method = method;
  spec.fit.band_min_hz = c.f0;
  spec.fit.band_max_hz = c.f1;
  return LoadExperiment(spec);
}

void Compare(const Case& c, FitMethod method) {
  const Experiment e = Load(c, method);
  const FrequencyEstimatorOptions o =
      FrequencyEstimatorOptions::From(e.spec.fit, e);
  const FitSummary s =
      method == FitMethod::kFrequencyEquationError
          ? EstimateFrequencyDomainEquationError(e, e.parameters, o)
          : EstimateFrequencyDomainOutputError(e, e.parameters, o);
  const FitSummary td =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  const io::ParameterTable truth =
      io::ReadParameterTable(testing::SourcePath(c.truth));
  std::printf("%s\n%s%s", s.BriefReport().c_str(), s.log.c_str(),
              s.FullReport().c_str());
  for (const auto& est : s.estimates) {
    if (!est.free) continue;
    const double t = truth.ValueOr(est.name, NAN);
    const EstimatedParameter* time = td.Find(est.name);
    std::printf(
        "  %-10s fd %-11.5g sigma %-9.3g truth %-11.5g (%+.2f) td %-11.5g "
        "sigma %-9.3g (%+.2f)\n",
        est.name.c_str(), est.value, est.standard_error, t,
        (est.value - t) / est.standard_error, time->value, time->standard_error,
        (est.value - time->value) / est.standard_error);
  }
}

TEST(FrequencyEstimators, Explore) {
  const Case lateral{"datasets/experiments/nt33a-lateral/experiment.yaml",
                     "datasets/flights/nt33a-lateral-doublets/log.truth.csv",
                     0.05, 1.5};
  const Case longitudinal{
      "datasets/experiments/nt33a-longitudinal/experiment.yaml",
      "datasets/flights/nt33a-longitudinal-3211/log.truth.csv", 0.0, 1.5};
  const Case multisine{
      "datasets/experiments/nt33a-longitudinal-multisine/experiment.yaml",
      "datasets/flights/nt33a-longitudinal-multisine/log.truth.csv", 0.0, 1.5};
  const Case attas{"datasets/experiments/attas-short-period/experiment.yaml",
                   "datasets/flights/nt33a-lateral-doublets/log.truth.csv", 0.0,
                   1.5};
  for (const Case& c : {attas, lateral, longitudinal, multisine}) {
    Compare(c, FitMethod::kFrequencyEquationError);
    Compare(c, FitMethod::kFrequencyOutputError);
  }
}

}  // namespace
}  // namespace flightid
