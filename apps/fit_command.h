// `flightid fit` and `flightid check`: identification from an experiment file.
#pragma once

#include <ostream>
#include <string>

namespace flightid::apps {

struct FitOptions {
  std::string experiment;
  std::string out;  // output folder; empty: print only
  bool quiet = false;
  bool report = false;  // also write DIR/report.html
  int threads = 0;      // Ceres threads of a multi-maneuver fit; 0: all cores
};

// apps/report_command.cc and apps/validate_command.cc (the demo chains them).
int WriteReport(const std::string& dir,
                const std::string& html_path,
                std::ostream& out,
                std::ostream& err);
int RunPredict(const std::string& experiment_file,
               const std::string& fit_dir,
               std::ostream& out,
               std::ostream& err);
int RunValidate(const std::string& estimates,
                const std::string& reference,
                double sigma_limit,
                std::ostream& out,
                std::ostream& err);

int RunFit(const FitOptions& options, std::ostream& out, std::ostream& err);
int RunCheck(const std::string& experiment,
             std::ostream& out,
             std::ostream& err);

}  // namespace flightid::apps
