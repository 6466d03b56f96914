// The identification report a reviewer reads: one self-contained HTML file
// (inline CSS and SVG, no scripts, no network) and a Markdown summary, built
// from the typed results of a fit (flightid/core/fit_summary.h), and when
// given its validation, its modes and a prediction. It reads no files:
// flightid/pipeline/report_pipeline.h gathers the inputs.
//
// Sections, each written by its own function: the outcome and the warnings
// (first, so a reviewer cannot miss them); data (segments, sampling, channel
// map, input plots); the model (states, inputs, equations); estimates (value,
// sigma, corrected sigma, % sigma, start, reference and agreement) and the
// noise covariance; the correlation matrix as a colored grid; measured vs
// model time histories per output and segment, residuals with their
// autocorrelation and the +-2/sqrt(N) whiteness band; modes with confidence
// intervals and the published values; the frequency responses (Bode plots
// of data, model and equivalent system); the prediction; the convergence
// history; the provenance (version, options, input files with SHA-256).
#pragma once

#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/core/model_definition.h"
#include "flightid/modes/fitted_modes.h"
#include "flightid/validate/validation.h"

namespace flightid {

struct ReportPrediction {
  std::string experiment;  // the experiment flown
  std::vector<OutputFit> fits;
};

// The Bode plots of a fit's data (flightid/pipeline/frequency_response_
// pipeline.h gathers them): per input-output pair the non-parametric
// frequency response with its coherence, the identified model's transfer
// function and, for one pair, a low-order equivalent system.
struct ReportBodePair {
  std::string output, input, output_unit, input_unit;
  bool conditioned = false;  // MISO, on the other inputs
  std::vector<double> magnitude_db, phase_deg, coherence;
  // Empty when there is none; the phases aligned with the data's.
  std::vector<double> model_magnitude_db, model_phase_deg;
  std::vector<double> equivalent_magnitude_db, equivalent_phase_deg;
  // Of the informative frequencies (the model's expected coherence above the
  // threshold: flightid/pipeline/frequency_response_pipeline.h), the fraction
  // where the model lies within the 95 % band of the estimate (NaN: none).
  double model_within_band = 0.0;
  int coherent_frequencies = 0;
  // The estimator's bias (the model's estimate against G(jw)): the largest
  // |dB| and |deg| over the coherent frequencies (NaN: not known).
  double estimator_bias_db = 0.0, estimator_bias_deg = 0.0;
};

// A low-order equivalent system of one pair (flightid/pipeline/
// equivalent_system_fit.h): its parameters with sigma and unit, the
// mismatch cost and how the pair and form were chosen.
struct ReportEquivalentParameter {
  std::string name;  // "K", "1/T_theta2", "wn", "zeta", "tau", ...
  double value = 0.0, sigma = 0.0;
  std::string unit;
};
struct ReportEquivalentSystem {
  std::string output, input;
  std::string formula;  // with the values
  std::string band;     // "0.1 to 10 rad/s, 40 frequencies"
  std::vector<ReportEquivalentParameter> parameters;
  double cost = 0.0;  // the MIL-STD-1797A mismatch cost J
  bool good_match = false;
  bool usable = false;
  std::string message;  // the solver's, when not usable
  // Why this pair and form (a default for frequency-domain fits, or asked).
  std::string choice;
};

struct ReportFrequencyResponses {
  std::string description;  // band, windows, how the inputs were treated
  std::vector<double> frequency_hz;
  double coherence_threshold = 0.6;
  std::vector<ReportBodePair> pairs;
  std::vector<ReportEquivalentSystem> equivalent;  // none or one
  std::vector<std::string> warnings;
};

struct ReportInputs {
  // Required, with its time histories.
  const FitSummary* fit = nullptr;
  // Optional: the model section; the modes of the identified model; the
  // comparison with a reference table; a prediction.
  const ModelDefinition* model = nullptr;
  const FittedModes* modes = nullptr;
  const ValidationReport* validation = nullptr;
  const ReportPrediction* prediction = nullptr;
  // Optional: the frequency responses (Bode plots).
  const ReportFrequencyResponses* frequency_responses = nullptr;
  // Where the fit's files are, for the first line.
  std::string folder;
};

struct IdentificationReport {
  std::string html;
  std::string markdown;
};

IdentificationReport BuildIdentificationReport(const ReportInputs& inputs);

}  // namespace flightid
