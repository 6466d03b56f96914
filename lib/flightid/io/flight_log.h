// Flight-test logs as recorders write them: CSV with one header row of channel
// names.
//   - delimiter comma, semicolon or tab, detected from the header line;
//   - optional '#' comment lines (anywhere), CRLF line ends, a UTF-8 byte-order
//   mark;
//   - double-quoted fields (header names or cells);
//   - empty cells and "nan" are NaN (missing samples); they are kept and
//   reported, and the
//     experiment decides whether the channels it uses may contain them.
// Numbers are parsed with std::from_chars over the whole file in memory, so a
// 10^6-row, 40-column log loads in a few seconds with memory close to the size
// of the numbers (bench/io_benchmark.cc).
#pragma once

#include <string>
#include <vector>

namespace flightid::io {

struct FlightLog {
  std::string path;
  char delimiter = ',';
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // data[column][row]
  std::vector<int> line_of_row;  // file line of each data row (1-based)

  size_t rows() const { return data.empty() ? 0 : data.front().size(); }
  // Index of a column or -1.
  int Find(const std::string& name) const;
};

// Throws InputError naming the file, line and column (or row and channel):
// empty file, header only, duplicate column names, a row with the wrong number
// of fields, a non-numeric cell.
FlightLog ReadFlightLog(const std::string& path);
FlightLog ParseFlightLog(const std::string& text, const std::string& path);

}  // namespace flightid::io
