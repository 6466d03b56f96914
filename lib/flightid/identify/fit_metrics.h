// Fit quality of model outputs against measurements, per output and segment
// (Klein & Morelli 2006, sec. 5.5 and 6.6; Jategaonkar 2015, sec. 10.2):
//   rms = sqrt(sum v^2 / N),  v = z - y
//   Theil inequality U = rms / (sqrt(sum z^2 / N) + sqrt(sum y^2 / N)), 0
//   (perfect) .. 1 R^2 = 1 - sum v^2 / sum (z - mean z)^2 whiteness: the
//   fraction of residual autocorrelation lags 1..L outside +-2/sqrt(N) (about
//   5 % for white residuals)
//   residual-input cross-correlation: the largest |normalized
//   cross-correlation| between the residual and any input over lags -L..L,
//   against the same 2/sqrt(N) bound (a model that misses an input's effect
//   leaves it in the residual)
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/identify/experiment.h"

namespace flightid {

struct OutputFit {
  std::string segment, output, unit;
  int samples = 0;
  double rms = 0;                // output unit
  double theil = 0;              // -
  double r_squared = 0;          // -
  double whiteness_outside = 0;  // fraction of lags outside the 2/sqrt(N) band
  int lags = 0;                  // L
  double max_input_correlation = 0;  // -
  std::string most_correlated_input;
  double correlation_bound = 0;  // 2/sqrt(N)
};

// model_outputs: per segment, samples x fitted outputs.
std::vector<OutputFit> ComputeFitMetrics(
    const Experiment& experiment,
    const std::vector<Eigen::MatrixXd>& model_outputs,
    const std::vector<std::string>& output_names,
    const std::vector<std::string>& output_units,
    int max_lag = 100);

}  // namespace flightid
