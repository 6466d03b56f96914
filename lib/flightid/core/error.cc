#include "flightid/core/error.h"

#include <cstdio>

namespace flightid {

std::string FormatNumber(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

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
