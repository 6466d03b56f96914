// A fit's output folder written as one set: fit.json, estimates.csv and
// timehistories.csv (flightid/io/fit_files.h), and with `report` the HTML
// report and its Markdown summary (flightid/pipeline/report_pipeline.h).
#pragma once

#include <string>

#include "flightid/pipeline/fitted_model.h"

namespace flightid {

// Writes into fitted.folder (created if missing). Throws InputError naming
// the path when a file cannot be written; then none of the set is replaced.
void WriteFitFolder(const FittedModel& fitted, bool report);

// The names of the files WriteFitFolder writes, for messages.
std::string FitFolderFiles(bool report);

}  // namespace flightid
