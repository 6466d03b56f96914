#include "flightid/core/error.h"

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

}  // namespace flightid
