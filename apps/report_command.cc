// `flightid report`: the HTML report (and Markdown summary) of a fit's output
// folder.
#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "command.h"
#include "commands.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/report_pipeline.h"

DEFINE_string(html,
              "",
              "Report file to write (default DIR/report.html); the Markdown "
              "summary goes beside it (.md).");

DECLARE_string(equivalent);  // flightid frequency-response's flag

namespace flightid::apps {

int RunReport(const ReportCommand& c, std::ostream& out, std::ostream& err) {
  if (c.folder.empty()) {
    err << "flightid report: usage: flightid report <fit output folder> "
           "[--html=report.html] [--equivalent=q/de:1/2]\n";
    return kExitBadInput;
  }
  return Guarded("report", err, [&]() -> int {
    const std::string html =
        c.html.empty() ? c.folder + "/report.html" : c.html;
    std::string md = html;
    if (md.size() > 5 && md.compare(md.size() - 5, 5, ".html") == 0)
      md.resize(md.size() - 5);
    md += ".md";
    ReportOptions options;  // a bad --equivalent is refused before anything
    if (!c.equivalent.empty())
      options.equivalent = ParseEquivalentSystem("equivalent", c.equivalent);
    // A report inside DIR joins its set (DIR locked before the fit is read);
    // one elsewhere is a pair of single files.
    namespace fs = std::filesystem;
    std::error_code ec;
    const bool inside =
        fs::weakly_canonical(fs::absolute(html).parent_path(), ec) ==
        fs::weakly_canonical(fs::absolute(c.folder), ec);
    std::unique_ptr<OutputFolder> folder;
    if (inside) folder = AmendFitFolder(c.folder, "report", "");
    const IdentificationReport r =
        ReportFit(LoadFittedModel(c.folder), options);
    if (folder) {
      const std::string html_name = fs::path(html).filename().string();
      const std::string md_name = fs::path(md).filename().string();
      folder->Write(html_name, r.html);
      folder->Write(md_name, r.markdown);
      folder->Commit();
    } else {
      WriteOutputFiles("report",
                       {{html, "--html", r.html}, {md, "", r.markdown}});
    }
    out << "wrote " << html << " and " << md << "\n";
    return kExitOk;
  });
}

namespace {
int ReportFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid report: usage: flightid report <fit output folder> "
                 "[--html=report.html]\n";
    return kExitBadInput;
  }
  return RunReport({positional[0], FLAGS_html, FLAGS_equivalent}, std::cout,
                   std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    report,
    "report",
    "write the self-contained HTML report of a fit (and a Markdown summary)",
    "flightid report <DIR> [--html=report.html] [--equivalent=q/de:1/2]",
    __FILE__,
    &ReportFromFlags);

}  // namespace flightid::apps
