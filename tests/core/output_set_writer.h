// The output sets of tests/core/output_set_writer.cc, shared with the test
// that kills it (output_set_kill_test.cc): which files transaction n writes
// and what each holds, so a check can tell a complete set of one transaction
// from anything else.
#pragma once

#include <string>
#include <vector>

namespace flightid::testing {

// Transaction n writes big.csv, estimates.csv and fit.json, and extra.txt
// when n is odd (so a file of an earlier set that survives is seen).
inline std::vector<std::string> WriterFileNames(long n) {
  std::vector<std::string> names = {"big.csv", "estimates.csv", "fit.json"};
  if (n % 2 != 0) names.push_back("extra.txt");
  return names;
}

// Every file starts with "transaction n" and every line carries n.
inline std::string WriterFile(long n, const std::string& name, long big_bytes) {
  const std::string tag = std::to_string(n);
  std::string text = "transaction " + tag + " " + name + "\n";
  if (name == "big.csv") {
    text.reserve(static_cast<size_t>(big_bytes) + 64);
    for (long row = 0; static_cast<long>(text.size()) < big_bytes; ++row) {
      text += tag + "," + std::to_string(row) + ",0.0123456789,-4.5e-3\n";
    }
  } else {
    for (int row = 0; row < 20; ++row) {
      text += name + " " + tag + " row " + std::to_string(row) + "\n";
    }
  }
  return text;
}

}  // namespace flightid::testing
