#include "flightid/core/csv_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace flightid {

namespace {

bool ReadsAsNumber(std::string_view s) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::string CsvWriter::Escape(std::string_view cell, char delimiter) {
  std::string out(cell);
  const bool formula = !out.empty() &&
                       (out[0] == '=' || out[0] == '+' || out[0] == '-' ||
                        out[0] == '@' || out[0] == '\t' || out[0] == '\r') &&
                       out != "-" && !ReadsAsNumber(out);
  if (formula) out.insert(out.begin(), '\'');
  if (out.find_first_of(std::string("\"\n\r") + delimiter) == std::string::npos)
    return out;
  std::string quoted = "\"";
  for (char c : out)
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void CsvWriter::Separate() {
  if (row_started_) text_ += delimiter_;
  row_started_ = true;
}

CsvWriter& CsvWriter::Text(std::string_view cell) {
  Separate();
  text_ += Escape(cell, delimiter_);
  return *this;
}

CsvWriter& CsvWriter::Number(double value, const char* format) {
  Separate();
  if (std::isnan(value)) {
    text_ += "nan";
  } else if (std::isinf(value)) {
    text_ += value > 0 ? "inf" : "-inf";
  } else {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, value);
    text_ += buffer;
  }
  return *this;
}

CsvWriter& CsvWriter::Int(long long value) {
  Separate();
  text_ += std::to_string(value);
  return *this;
}

CsvWriter& CsvWriter::Empty() {
  Separate();
  return *this;
}

CsvWriter& CsvWriter::EndRow() {
  text_ += '\n';
  row_started_ = false;
  return *this;
}

CsvWriter& CsvWriter::Comment(std::string_view text) {
  if (row_started_) EndRow();
  text_ += "# ";
  text_ += text;
  text_ += '\n';
  return *this;
}

}  // namespace flightid
