#include "flightid/io/csv.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace flightid::io {

namespace {
std::string Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}
}  // namespace

std::string_view CleanLine(std::string_view line, bool first_line) {
  if (first_line && line.size() >= 3 &&
      static_cast<unsigned char>(line[0]) == 0xEF &&
      static_cast<unsigned char>(line[1]) == 0xBB &&
      static_cast<unsigned char>(line[2]) == 0xBF) {
    line.remove_prefix(3);
  }
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

bool SplitCsvLine(std::string_view line,
                  char delimiter,
                  std::vector<CsvField>* fields,
                  std::string* why) {
  fields->clear();
  size_t i = 0;
  for (;;) {
    CsvField field;
    field.column = static_cast<int>(i) + 1;
    size_t b = i;
    while (b < line.size() && (line[b] == ' ' || line[b] == '\t') &&
           line[b] != delimiter)
      ++b;
    if (b < line.size() && line[b] == '"') {
      std::string text;
      size_t j = b + 1;
      bool closed = false;
      while (j < line.size()) {
        if (line[j] == '"') {
          if (j + 1 < line.size() && line[j + 1] == '"') {
            text += '"';
            j += 2;
            continue;
          }
          closed = true;
          ++j;
          break;
        }
        text += line[j++];
      }
      if (!closed) {
        if (why)
          *why =
              "column " + std::to_string(b + 1) + ": unterminated quoted field";
        return false;
      }
      while (j < line.size() && line[j] != delimiter) ++j;
      field.text = std::move(text);
      fields->push_back(std::move(field));
      if (j >= line.size()) return true;
      i = j + 1;
    } else {
      size_t j = i;
      while (j < line.size() && line[j] != delimiter) ++j;
      field.text = Trim(line.substr(i, j - i));
      fields->push_back(std::move(field));
      if (j >= line.size()) return true;
      i = j + 1;
    }
  }
}

bool ParseNumber(std::string_view text, double* value) {
  const std::string s(text);
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

}  // namespace flightid::io
