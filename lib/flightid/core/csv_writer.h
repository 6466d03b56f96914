// CSV as flightid writes it (RFC 4180): estimates, time histories, batch
// summaries, signals, simulated logs, operating points. One writer, so
// quoting and the spreadsheet rule below hold for every file.
//
// Quoting: a text cell with the delimiter, a double quote or a line break is
// enclosed in double quotes, its quotes doubled.
// Spreadsheets (OWASP "CSV injection"): a text cell that begins with = + - @,
// a tab or a carriage return would be run as a formula when the file is
// opened in a spreadsheet; such a cell is written as '<cell> (a leading
// apostrophe, which spreadsheets show as text) unless it reads as a number
// or is the unit "-" alone. Numbers are never changed.
#pragma once

#include <string>
#include <string_view>

namespace flightid {

class CsvWriter {
 public:
  explicit CsvWriter(char delimiter = ',') : delimiter_(delimiter) {}

  // A text cell, quoted and guarded as above.
  CsvWriter& Text(std::string_view cell);
  // A number in printf style; NaN is "nan" and infinities "inf"/"-inf".
  CsvWriter& Number(double value, const char* format = "%.12g");
  CsvWriter& Int(long long value);
  // An empty cell (a missing sample).
  CsvWriter& Empty();
  // Ends the row (a line feed).
  CsvWriter& EndRow();
  // A whole comment line "# text" (readers skip them).
  CsvWriter& Comment(std::string_view text);

  const std::string& str() const { return text_; }
  std::string Release() { return std::move(text_); }

  // The cell as Text writes it.
  static std::string Escape(std::string_view cell, char delimiter = ',');

 private:
  void Separate();
  char delimiter_;
  bool row_started_ = false;
  std::string text_;
};

}  // namespace flightid
