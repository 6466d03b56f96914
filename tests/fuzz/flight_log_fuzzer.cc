// libFuzzer target: the CSV flight-log reader must accept or refuse with an
// InputError, never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <string>

#include "flightid/core/error.h"
#include "flightid/io/flight_log.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    flightid::io::ParseFlightLog(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  } catch (const flightid::InputError&) {
  }
  return 0;
}
