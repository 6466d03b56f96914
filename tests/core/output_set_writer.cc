// A writer of output sets in a loop, for output_set_kill_test.cc:
//   output_set_writer DIR FIRST BIG_BYTES [fallback] [nosync]
// commits transactions FIRST, FIRST+1, ... into the output folder DIR (the
// files of output_set_writer.h) until it is killed, and prints
// "committed N" after each commit. "fallback": the two-rename scheme instead
// of RENAME_EXCHANGE; "nosync": no fsync (what a killed process leaves does
// not depend on it: the page cache outlives the process).
#include "output_set_writer.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "flightid/core/error.h"
#include "flightid/core/output_set.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(
        stderr,
        "usage: output_set_writer DIR FIRST BIG_BYTES [fallback] [nosync]\n");
    return 2;
  }
  const std::string dir = argv[1];
  const long first = std::strtol(argv[2], nullptr, 10);
  const long big_bytes = std::strtol(argv[3], nullptr, 10);
  flightid::OutputSetOptions options;
  options.command = "output_set_writer";
  options.flag = "--out";
  for (int i = 4; i < argc; ++i) {
    if (std::strcmp(argv[i], "fallback") == 0) options.use_exchange = false;
    if (std::strcmp(argv[i], "nosync") == 0) options.sync = false;
  }
  try {
    for (long n = first;; ++n) {
      flightid::OutputFolder out(dir, options);
      for (const std::string& name : flightid::testing::WriterFileNames(n)) {
        out.Write(name, flightid::testing::WriterFile(n, name, big_bytes));
      }
      out.Commit();
      const std::string line = "committed " + std::to_string(n) + "\n";
      if (::write(1, line.data(), line.size()) < 0) return 1;
    }
  } catch (const flightid::InputError& e) {
    std::fprintf(stderr, "output_set_writer: %s\n", e.what());
    return 2;
  }
}
