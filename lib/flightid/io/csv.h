// Minimal RFC 4180 field splitting shared by the table and state-space readers:
// a delimiter, double-quoted fields with "" escapes, CR/LF line ends,
// surrounding blanks trimmed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace flightid::io {

struct CsvField {
  std::string text;
  int column = 1;  // 1-based character column where the field starts
};

// Splits one line. Returns false (and says why) on an unterminated quote.
bool SplitCsvLine(std::string_view line,
                  char delimiter,
                  std::vector<CsvField>* fields,
                  std::string* why);

// Strips a UTF-8 byte-order mark and a trailing '\r'.
std::string_view CleanLine(std::string_view line, bool first_line);

// Parses a whole-field floating-point number ("1.5e-3", "-0.2", "nan" is
// rejected).
bool ParseNumber(std::string_view text, double* value);

}  // namespace flightid::io
