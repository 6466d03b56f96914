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
// intervals and the published values; the prediction; the convergence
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

struct ReportInputs {
  // Required, with its time histories.
  const FitSummary* fit = nullptr;
  // Optional: the model section; the modes of the identified model; the
  // comparison with a reference table; a prediction.
  const ModelDefinition* model = nullptr;
  const FittedModes* modes = nullptr;
  const ValidationReport* validation = nullptr;
  const ReportPrediction* prediction = nullptr;
  // Where the fit's files are, for the first line.
  std::string folder;
};

struct IdentificationReport {
  std::string html;
  std::string markdown;
};

IdentificationReport BuildIdentificationReport(const ReportInputs& inputs);

}  // namespace flightid
