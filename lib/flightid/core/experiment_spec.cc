#include "flightid/core/experiment_spec.h"

namespace flightid {

const ChannelSpec* ExperimentSpec::Channel(const std::string& name) const {
  for (const auto& c : channels) {
    if (c.model_name == name) return &c;
  }
  return nullptr;
}

std::vector<std::string> DataSpec::Files() const {
  std::vector<std::string> files = {file};
  files.insert(files.end(), more_files.begin(), more_files.end());
  return files;
}

}  // namespace flightid
