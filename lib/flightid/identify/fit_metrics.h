// Fit quality of model outputs against measurements, per output and segment:
// the metrics of OutputFit (flightid/core/fit_summary.h, where they are
// defined), with the autocorrelations and cross-correlations by FFT
// (flightid/identify/information.h, LagCorrelator).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/identify/experiment.h"

namespace flightid {

// model_outputs: per segment, samples x fitted outputs.
std::vector<OutputFit> ComputeFitMetrics(
    const Experiment& experiment,
    const std::vector<Eigen::MatrixXd>& model_outputs,
    const std::vector<std::string>& output_names,
    const std::vector<std::string>& output_units,
    int max_lag = 100);

// The normalized autocorrelation r(tau) / r(0), tau = 0 .. lags, of a
// demeaned residual sequence (by FFT, LagCorrelator): what the whiteness test
// of ComputeFitMetrics counts and the report plots.
std::vector<double> ResidualAutocorrelation(const Eigen::VectorXd& residual,
                                            int lags);

}  // namespace flightid
