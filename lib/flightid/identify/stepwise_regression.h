// Stepwise regression: which terms of an equation-error model the data
// support (Klein & Morelli, "Aircraft System Identification", AIAA 2006,
// sec. 5.4; SIDPAC's swr; Draper & Smith, "Applied Regression Analysis", 3rd
// ed., 1998, ch. 15). Each state equation's candidate terms are the free
// parameters that appear in it alone (flightid/identify/equation_error.h,
// BuildEquationRegression); a parameter in several equations is always kept.
// From no terms, each step
//   - adds the candidate of largest partial F,
//       F = (SSE(S) - SSE(S + j)) / (SSE(S + j) / (N - |S + j|)),
//     when F >= f_in, then
//   - removes the selected term of smallest partial F when F < f_out,
// until nothing changes. Sums of squares come from the normal equations of
// the equation's regressors, so a step costs O(k^3), not O(N k^2). For the
// model chosen the result gives R^2 = 1 - SSE / SST (SST: the variation of
// the measured state derivative about its mean) and the predicted
// residual sum of squares PRESS = sum_t (e_t / (1 - h_tt))^2 (the
// leave-one-out residuals, h the hat matrix).
#pragma once

#include <string>
#include <vector>

#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"

namespace flightid {

struct StepwiseOptions {
  double f_in = 4.0;   // partial F to enter (about the 95 % point of F(1, N))
  double f_out = 4.0;  // partial F to stay; f_out <= f_in avoids cycling
  int max_steps = 200;
};

struct StepwiseStep {
  std::string equation;   // "q_dot"
  bool added = true;      // or removed
  std::string parameter;  // the term
  double partial_f = 0;
  double r_squared = 0;  // of the equation after the step
};

struct StepwiseEquation {
  std::string equation;
  std::vector<std::string> selected, dropped, shared;
  double r_squared = 0, press = 0, sse = 0;  // of the final model (SI^2)
  int samples = 0;
};

struct StepwiseResult {
  std::vector<StepwiseStep> steps;
  std::vector<StepwiseEquation> equations;
  std::vector<std::string> dropped;  // over all equations
};

// The candidates are the free parameters of `parameters`. Throws InputError
// as EstimateEquationError does.
StepwiseResult SelectTermsStepwise(const Experiment& experiment,
                                   const ParameterSet& parameters,
                                   const StepwiseOptions& options = {});
// With the experiment's own parameters.
StepwiseResult SelectTermsStepwise(const Experiment& experiment,
                                   const StepwiseOptions& options = {});

// The parameters with the dropped terms fixed at 0.
ParameterSet WithoutDroppedTerms(const ParameterSet& parameters,
                                 const StepwiseResult& result);

// The steps and the chosen model per equation, as `flightid fit` prints them.
std::string FormatStepwise(const StepwiseResult& result);

}  // namespace flightid
