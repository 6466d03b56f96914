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
                                                 "equivalent_system.csv",
                                                 "log.csv",
                                                 "reconstruction.txt"};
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
  StageFitFolder(fitted, report, folder);
  folder->Commit();
}

void StageFitFolder(const FittedModel& fitted,
                    bool report,
                    OutputFolder* folder) {
  folder->Write("estimates.csv", io::EstimatesCsv(fitted.fit));
  folder->Write("fit.json", io::FitJson(fitted.fit, fitted.folder));
  folder->Write("timehistories.csv", io::TimeHistoriesCsv(fitted.fit));
  for (const auto& [name, contents] : fitted.method_files)
    folder->Write(name, contents);
  if (report) {
    ReportOptions options;
    options.use_folder_requests = false;
    const IdentificationReport r = ReportFit(fitted, options);
    folder->Write("report.html", r.html);
    folder->Write("report.md", r.markdown);
  }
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

std::string FitFolderFiles(const FittedModel& fitted, bool report) {
  std::string files = "estimates.csv, fit.json, timehistories.csv";
  for (const auto& f : fitted.method_files) files += ", " + f.first;
  return report ? files + ", report.html, report.md" : files;
}

}  // namespace flightid
