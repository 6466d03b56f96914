// The identification report a reviewer reads: one self-contained HTML file
// (inline CSS and SVG, no scripts, no network) and a Markdown summary, built
// from what `flightid fit --out=DIR` and `flightid validate` wrote into DIR
// (fit.json, timehistories.csv, validation.json when present).
//
// Sections: data (segments, sampling, input plots); the model (states, inputs,
// equations); estimates (value, sigma, corrected sigma, % sigma, start,
// reference and agreement); the correlation matrix as a colored grid; measured
// vs model time histories per output and segment; residuals with their
// autocorrelation and the +-2/sqrt(N) whiteness band; modes with confidence
// intervals and the published values; the convergence history; every warning.
#pragma once

#include <string>

namespace flightid {

struct IdentificationReport {
  std::string html;
  std::string markdown;
};

// Throws InputError when DIR lacks fit.json or timehistories.csv.
IdentificationReport BuildIdentificationReport(const std::string& fit_dir);

}  // namespace flightid
