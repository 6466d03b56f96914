// The files of a fit's output folder (`flightid fit --out=DIR`), written and
// read in this one module (COLMAP's Reconstruction::ReadText/WriteText):
//
//   fit.json           the FitSummary (flightid/core/fit_summary.h) but the
//                      time histories: estimates, the covariance as estimated,
//                      R, metrics, the convergence history, warnings, the
//                      experiment as used (options, channel map, segments) and
//                      the input files with their SHA-256
//   estimates.csv      name, kind, segment, value, unit, standard error,
//                      corrected standard error, start value, free/fixed,
//                      identifiable, at bound (for spreadsheets)
//   timehistories.csv  per segment and sample: time, inputs, and per fitted
//                      output the measured and model values and the residual
//
// Paths in fit.json are written relative to DIR and resolved against DIR when
// read, so a command run from another working directory, or on a folder moved
// together with its inputs, finds the model and the experiment; a folder moved
// alone finds them where they were ("written_in", the absolute DIR of the
// fit). Numbers are written to round-trip
// exactly (JSON) or with 12 significant digits (CSV).
//
// Two small files of other commands live there too and are read here for the
// requests they record: validation.json (`flightid validate`: the reference
// table and sigma limit) and prediction.json (`flightid predict`: the
// experiment flown), so `flightid report DIR` can redo both.
#pragma once

#include <optional>
#include <string>

#include "flightid/core/fit_summary.h"

namespace flightid::io {

std::string EstimatesCsv(const FitSummary& summary);
// `folder`: where fit.json will be; its paths are made relative to it.
std::string FitJson(const FitSummary& summary, const std::string& folder);
std::string TimeHistoriesCsv(const FitSummary& summary);

// DIR/fit.json and DIR/timehistories.csv as a FitSummary (paths resolved
// against DIR). Throws InputError naming the file (and line) when one is
// missing, malformed or from another version.
FitSummary ReadFitFolder(const std::string& folder);
// Only DIR/fit.json: the summary without time histories (segments hold names
// only), for tables over many fits.
FitSummary ReadFitJson(const std::string& folder);

// What `flightid validate` and `flightid predict` recorded in DIR.
struct ValidationRequest {
  std::string reference;  // resolved path of the reference table
  double sigma_limit = 3.0;
};
std::optional<ValidationRequest> ReadValidationRequest(
    const std::string& folder);
// The resolved path of the experiment `flightid predict` flew, if any.
std::optional<std::string> ReadPredictionRequest(const std::string& folder);

// prediction.json: the experiment flown (relative to `folder`), the model
// parameters it had to keep at the model file's values, the fit metrics.
std::string PredictionJson(const std::string& experiment,
                           const std::vector<std::string>& parameters_not_given,
                           const std::vector<OutputFit>& fits,
                           const std::string& folder);

// `path` relative to `folder` (both made absolute first), and back. The
// files write "written_in", the absolute folder they were written in: a path
// that does not exist relative to `folder` (the folder was moved, the files
// it names were not) resolves against `written_in` where it exists there.
// The resolved path is absolute.
std::string PathRelativeTo(const std::string& path, const std::string& folder);
std::string ResolveInFolder(const std::string& path,
                            const std::string& folder,
                            const std::string& written_in = "");
// `folder` made absolute and normal ("." for "").
std::string AbsoluteFolder(const std::string& folder);

}  // namespace flightid::io
