// A fit's output folder written as one set: fit.json, estimates.csv and
// timehistories.csv (flightid/io/fit_files.h), and with `report` the HTML
// report and its Markdown summary (flightid/pipeline/report_pipeline.h). The
// set is one transaction (flightid/core/output_set.h): the files appear
// together with their record or not at all, a second writer of the folder is
// refused, and a folder that is, holds or lies inside an input is refused.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flightid/core/output_set.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/report_pipeline.h"

namespace flightid {

// The transaction of the fit folder DIR, opened before the fit so that a
// refusal (DIR is an input, holds files flightid did not write, is being
// written by another process) costs nothing. `command` and `flag` name the
// writer in messages ("fit", "--out"). Throws InputError naming DIR.
std::unique_ptr<OutputFolder> OpenFitFolder(const std::string& dir,
                                            const std::string& command = "fit",
                                            const std::string& flag = "--out");

// The transaction that amends the set of the fit folder DIR (validate,
// predict, report): opened, and DIR locked, before the fit is read back, so
// the files read and the files added belong to one set. fit.json and
// timehistories.csv are inputs: never rewritten nor dropped.
std::unique_ptr<OutputFolder> AmendFitFolder(const std::string& dir,
                                             const std::string& command,
                                             const std::string& flag);

// Writes the set into `folder` (from OpenFitFolder) and commits it. Throws
// InputError naming the path when a file cannot be written; then none of the
// set is replaced.
void WriteFitFolder(const FittedModel& fitted,
                    bool report,
                    OutputFolder* folder);
// The same without the commit (folder->Commit() makes the set visible):
// batch commits on a thread of its own.
void StageFitFolder(const FittedModel& fitted,
                    bool report,
                    OutputFolder* folder);
// The same into fitted.folder, opened now; the files fitted.fit names as
// those it was made from are inputs (core/inputs_read.h).
void WriteFitFolder(const FittedModel& fitted, bool report);

// When the set of `folder` (from AmendFitFolder) has a report, writes it again
// with `options` (e.g. the reference just validated against), so that the
// report of the set shows the files added with it; returns whether it did.
bool RewriteReport(const FittedModel& fitted,
                   const ReportOptions& options,
                   OutputFolder* folder);

// The names of the files WriteFitFolder writes, for messages.
std::string FitFolderFiles(const FittedModel& fitted, bool report);

// Every file name a folder of `flightid fit`, `validate`, `predict`, `report`
// and `frequency-response` can hold: a folder without a record holding only
// these is taken for the output of a flightid that wrote no record.
const std::vector<std::string>& FitFolderNames();

}  // namespace flightid
