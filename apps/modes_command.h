// `flightid modes`: the modal analysis of a derivative table or state-space
// file.
#pragma once

#include <ostream>
#include <string>

namespace flightid::apps {

struct ModesOptions {
  std::string model;  // derivative table (name,value,unit) or state-space file
  std::string axes = "native";  // native | body | stability
  bool json = false;
  bool phasors = false;
  std::string normalize_on;  // state for the eigenvector phasors
};

// Returns an exit code (command.h); writes the table to `out`, one-line errors
// to `err`.
int RunModes(const ModesOptions& options, std::ostream& out, std::ostream& err);

}  // namespace flightid::apps
