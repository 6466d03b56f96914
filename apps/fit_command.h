// `flightid fit` and `flightid check`: identification from an experiment file.
#pragma once

#include <ostream>
#include <string>

namespace flightid::apps {

struct FitOptions {
  std::string experiment;
  std::string out;  // output folder; empty: print only
  bool quiet = false;
};

int RunFit(const FitOptions& options, std::ostream& out, std::ostream& err);
int RunCheck(const std::string& experiment,
             std::ostream& out,
             std::ostream& err);

}  // namespace flightid::apps
