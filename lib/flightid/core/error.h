// Errors raised at the library boundary (STYLE.md, "three tiers of errors"):
//  - InputError: bad user data (a file, a table, a flag value). The message
//    names the place, compiler style "file:line:column: what", so editors and
//    users can jump to it.
//  - NumericalError: a computation the data make impossible (a singular
//    matrix, gimbal lock, a diverging simulation); the message names the
//    symbol or time.
// Broken internal invariants are CHECKs, not exceptions: FLIGHTID_CHECK always,
// FLIGHTID_DCHECK where the check is on a hot path (compiled out under NDEBUG,
// the Release build; on in Debug and in the Sanitize build the suite also
// runs). They state what a function assumes of its callers inside the library
// (sizes that agree, indices in range), never anything about user data.
#pragma once

#include <stdexcept>
#include <string>

#include "flightid/core/format.h"  // FormatNumber for messages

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
namespace internal {
[[noreturn]] void ContractViolated(const char* condition,
                                   const char* file,
                                   int line);
}  // namespace internal

}  // namespace flightid

#define FLIGHTID_CHECK(condition)                                             \
  ((condition) ? static_cast<void>(0)                                         \
               : ::flightid::internal::ContractViolated(#condition, __FILE__, \
                                                        __LINE__))
#ifdef NDEBUG
#define FLIGHTID_DCHECK(condition) static_cast<void>(0)
#else
#define FLIGHTID_DCHECK(condition) FLIGHTID_CHECK(condition)
#endif
