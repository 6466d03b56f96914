#include "flightid/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace flightid {

std::string FormatLocation(const std::string& file, int line, int column) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (line > 0 && column > 0) where += ":" + std::to_string(column);
  return where.empty() ? std::string() : where + ": ";
}

InputError::InputError(const std::string& file,
                       int line,
                       int column,
                       const std::string& what)
    : std::runtime_error(FormatLocation(file, line, column) + what),
      file_(file),
      line_(line),
      column_(column) {}

InputError::InputError(const std::string& what) : std::runtime_error(what) {}

namespace internal {
void ContractViolated(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: internal contract violated: %s\n", file, line,
               condition);
  std::abort();
}
}  // namespace internal

}  // namespace flightid
