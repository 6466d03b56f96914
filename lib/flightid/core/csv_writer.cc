#include "flightid/core/csv_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "flightid/core/internal/general_format.h"

namespace flightid {

namespace {

bool ReadsAsNumber(std::string_view s) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// A printf format of the form %g, %.Ng, %.Nf or %.Ne (no flags, no width):
// std::to_chars with that precision writes exactly what printf writes in the
// C locale (C++17 [utility.to.chars]) and is several times faster (libstdc++
// implements it with Ryu printf, Adams 2019). Other formats go to snprintf.
bool PlainFormat(const char* format, std::chars_format* kind, int* precision) {
  if (format[0] != '%') return false;
  const char* p = format + 1;
  *precision = 6;
  if (*p == '.') {
    ++p;
    int digits = 0;
    *precision = 0;
    for (; *p >= '0' && *p <= '9' && digits < 3; ++p, ++digits)
      *precision = 10 * *precision + (*p - '0');
    if (digits == 0) return false;
  }
  if (p[1] != '\0') return false;
  switch (*p) {
    case 'g':
      *kind = std::chars_format::general;
      return true;
    case 'f':
      *kind = std::chars_format::fixed;
      return true;
    case 'e':
      *kind = std::chars_format::scientific;
      return true;
    default:
      return false;
  }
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
    // 1e308 in %.3f takes 313 characters.
    char buffer[512];
    std::chars_format kind{};
    int precision = 0;
    if (PlainFormat(format, &kind, &precision)) {
      if (kind == std::chars_format::general) {
        // The common %.12g of samples: the fast exact path where it can
        // be sure of the digits (core/internal/general_format.h).
        char* end = internal::FormatGeneral(
            value, precision == 0 ? 1 : precision, buffer);
        if (end) {
          text_.append(buffer, end);
          return *this;
        }
      }
      const std::to_chars_result written =
          std::to_chars(buffer, buffer + sizeof buffer, value, kind, precision);
      if (written.ec == std::errc()) {
        text_.append(buffer, written.ptr);
        return *this;
      }
    }
    const int length = std::snprintf(buffer, sizeof buffer, format, value);
    if (length >= 0 && static_cast<size_t>(length) < sizeof buffer) {
      text_.append(buffer, static_cast<size_t>(length));
    } else if (length > 0) {
      std::string long_text(static_cast<size_t>(length) + 1, '\0');
      std::snprintf(long_text.data(), long_text.size(), format, value);
      long_text.pop_back();
      text_ += long_text;
    }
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
