#include "flightid/pipeline/fit_folder.h"

#include "flightid/core/atomic_file.h"
#include "flightid/io/fit_files.h"
#include "flightid/pipeline/report_pipeline.h"

namespace flightid {

void WriteFitFolder(const FittedModel& fitted, bool report) {
  const std::string dir = fitted.folder + "/";
  std::vector<std::pair<std::string, std::string>> files = {
      {dir + "estimates.csv", io::EstimatesCsv(fitted.fit)},
      {dir + "fit.json", io::FitJson(fitted.fit, fitted.folder)},
      {dir + "timehistories.csv", io::TimeHistoriesCsv(fitted.fit)}};
  if (report) {
    ReportOptions options;
    options.use_folder_requests = false;
    const IdentificationReport r = ReportFit(fitted, options);
    files.push_back({dir + "report.html", r.html});
    files.push_back({dir + "report.md", r.markdown});
  }
  WriteFilesAtomically(files);
}

std::string FitFolderFiles(bool report) {
  return report ? "estimates.csv, fit.json, timehistories.csv, report.html, "
                  "report.md"
                : "estimates.csv, fit.json, timehistories.csv";
}

}  // namespace flightid
