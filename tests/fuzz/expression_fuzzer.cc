// libFuzzer target: the expression compiler and its evaluation (double) on
// arbitrary text over the names x, y, z.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/expression.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> names = {"x", "y", "z"};
  try {
    flightid::TapeBuilder builder(3);
    const int out = builder.Compile(
        text, {"fuzz", 1, 1},
        [&](const std::string& n) {
          for (int i = 0; i < 3; ++i) {
            if (names[static_cast<size_t>(i)] == n) return i;
          }
          return -1;
        },
        names);
    const flightid::Tape tape = builder.Finish();
    std::vector<double> slots(static_cast<size_t>(tape.num_slots), 0.5);
    flightid::LoadConstants(tape, slots.data());
    flightid::Evaluate(tape, slots.data());
    volatile double result = slots[static_cast<size_t>(out)];
    (void)result;
  } catch (const flightid::InputError&) {
  }
  return 0;
}
