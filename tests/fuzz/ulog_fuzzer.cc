// libFuzzer target: the PX4 ULog reader must accept or refuse with an
// InputError, never crash, hang, read out of bounds or allocate more than the
// input justifies. An accepted input is also printed (FormatULogInfo,
// FormatULogMessages) and its first topic with data turned into channels: its
// first fields and, with a quaternion, the Euler angles, on its own clock and
// resampled together with a second topic when their span is short.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "flightid/core/error.h"
#include "flightid/io/ulog.h"

namespace {

void Channels(const flightid::io::ULogFile& file) {
  const flightid::io::ULogTopic* first = nullptr;
  const flightid::io::ULogTopic* second = nullptr;
  for (const auto& t : file.topics) {
    if (t.points() == 0) continue;
    if (first == nullptr) {
      first = &t;
    } else if (second == nullptr) {
      second = &t;
    }
  }
  if (first == nullptr) return;
  flightid::io::ULogChannelOptions options;
  for (size_t f = 0; f < first->fields.size() && f < 3; ++f)
    options.channels.push_back(first->Label() + "." + first->fields[f].name);
  if (first->Find("q[3]") >= 0)
    options.channels.push_back(first->Label() + ".psi");
  try {
    flightid::io::FlightLogFromULog(file, options);
  } catch (const flightid::InputError&) {
  }
  if (second == nullptr) return;
  // Spans of at most 100 s at 50 Hz: at most 5001 samples.
  for (const auto* t : {first, second}) {
    if (t->timestamps_us.back() - t->timestamps_us.front() > 100000000u) return;
  }
  options.channels.push_back(second->Label() + "." + second->fields[0].name);
  options.resample_hz = 50;
  try {
    flightid::io::FlightLogFromULog(file, options);
  } catch (const flightid::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const flightid::io::ULogFile file = flightid::io::ParseULog(
        std::string_view(reinterpret_cast<const char*>(data), size),
        "fuzz.ulg");
    flightid::io::FormatULogInfo(file);
    flightid::io::FormatULogInfo(file, false);
    flightid::io::FormatULogMessages(file);
    Channels(file);
  } catch (const flightid::InputError&) {
  }
  return 0;
}
