#include "flightid/pipeline/fit_folder.h"

#include <algorithm>

#include "flightid/core/inputs_read.h"
#include "flightid/io/fit_files.h"
#include "flightid/pipeline/report_pipeline.h"

namespace flightid {

const std::vector<std::string>& FitFolderNames() {
  static const std::vector<std::string> names = {"estimates.csv",
                                                 "fit.json",
                                                 "timehistories.csv",
                                                 "report.html",
                                                 "report.md",
                                                 "validation.json",
                                                 "prediction.json",
                                                 "frequency_response.csv",
                                                 "equivalent_system.csv"};
  return names;
}

std::unique_ptr<OutputFolder> OpenFitFolder(const std::string& dir,
                                            const std::string& command,
                                            const std::string& flag) {
  OutputSetOptions options;
  options.command = command;
  options.flag = flag;
  options.earlier_names = FitFolderNames();
  return std::make_unique<OutputFolder>(dir, options);
}

std::unique_ptr<OutputFolder> AmendFitFolder(const std::string& dir,
                                             const std::string& command,
                                             const std::string& flag) {
  OutputSetOptions options;
  options.command = command;
  options.flag = flag;
  options.inputs = {dir + "/fit.json", dir + "/timehistories.csv"};
  options.earlier_names = FitFolderNames();
  return std::make_unique<OutputFolder>(dir, options,
                                        OutputFolder::Mode::kAmend);
}

void WriteFitFolder(const FittedModel& fitted,
                    bool report,
                    OutputFolder* folder) {
  folder->Write("estimates.csv", io::EstimatesCsv(fitted.fit));
  folder->Write("fit.json", io::FitJson(fitted.fit, fitted.folder));
  folder->Write("timehistories.csv", io::TimeHistoriesCsv(fitted.fit));
  if (report) {
    ReportOptions options;
    options.use_folder_requests = false;
    const IdentificationReport r = ReportFit(fitted, options);
    folder->Write("report.html", r.html);
    folder->Write("report.md", r.markdown);
  }
  folder->Commit();
}

void WriteFitFolder(const FittedModel& fitted, bool report) {
  // The files the fit was made from are inputs, whatever was read since.
  for (const auto& f : fitted.fit.files) NoteInputRead(f.path);
  WriteFitFolder(fitted, report, OpenFitFolder(fitted.folder, "fit", "").get());
}

bool RewriteReport(const FittedModel& fitted,
                   const ReportOptions& options,
                   OutputFolder* folder) {
  const std::vector<std::string>& had = folder->existing_files();
  if (!std::binary_search(had.begin(), had.end(), "report.html")) return false;
  const IdentificationReport r = ReportFit(fitted, options);
  folder->Write("report.html", r.html);
  folder->Write("report.md", r.markdown);
  return true;
}

std::string FitFolderFiles(bool report) {
  return report ? "estimates.csv, fit.json, timehistories.csv, report.html, "
                  "report.md"
                : "estimates.csv, fit.json, timehistories.csv";
}

}  // namespace flightid
