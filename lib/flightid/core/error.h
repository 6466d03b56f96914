// Errors raised at the library boundary (STYLE.md, "three tiers of errors"):
//   - InputError: bad user data (a file, a table, a flag value). The message
//   names the place,
//     compiler style "file:line:column: what", so editors and users can jump to
//     it.
//   - NumericalError: a computation the data make impossible (a singular
//   matrix, gimbal lock,
//     a diverging simulation); the message names the symbol or time.
// Broken internal invariants are CHECKs, not exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace flightid {

class InputError : public std::runtime_error {
 public:
  // line and column are 1-based; 0 means "not applicable".
  InputError(const std::string& file,
             int line,
             int column,
             const std::string& what);
  explicit InputError(const std::string& what);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_ = 0;
  int column_ = 0;
};

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line:column: " with the parts that are known.
std::string FormatLocation(const std::string& file, int line, int column);
// One number in printf style for a message, e.g. FormatNumber("%.4g", t).
std::string FormatNumber(const char* format, double value);

}  // namespace flightid
