#pragma once

#include <string>

namespace flightid::testing {
// The fixed seed of this test run.
unsigned Seed();
// A path inside the source tree (tests run with the source root as working
// directory).
std::string SourcePath(const std::string& relative);
// The whole file as bytes ("" when it cannot be read).
std::string ReadFile(const std::string& path);
// A path inside ../shared (present on developer machines and CI, absent in
// users' clones).
std::string SharedPath(const std::string& relative);
// The message of the E that f() throws; "" when it throws none (so a test
// looking for a fragment of the message fails).
template <typename E, typename F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}
}  // namespace flightid::testing
