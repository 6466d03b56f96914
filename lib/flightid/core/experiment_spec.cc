#include "flightid/core/experiment_spec.h"

namespace flightid {

const ChannelSpec* ExperimentSpec::Channel(const std::string& name) const {
  for (const auto& c : channels) {
    if (c.model_name == name) return &c;
  }
  return nullptr;
}

}  // namespace flightid
