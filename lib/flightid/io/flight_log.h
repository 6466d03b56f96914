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
//
// Time and memory are linear in the size of the file: a file up to 16 MiB is
// read whole into a buffer of its size, a larger one in 16 MiB blocks; the
// columns are reserved for the rows the file can hold (counted, or estimated
// from the first block, and never more than its bytes / columns); duplicate
// column names are found with a hash table. The limits of io/input_file.h
// (file size, columns, rows) are checked before the memory they bound is
// allocated, and a file that is not a regular file is refused.
#pragma once

#include <string>
#include <vector>

#include "flightid/io/input_file.h"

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
// of fields, a non-numeric cell; a file that is not a regular file, or over
// one of `limits` (the message says how to raise it); a file too large for
// the memory of the machine.
FlightLog ReadFlightLog(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());
// The same for a log already in memory (`path` names it in messages); the
// column and row limits apply, the file size limit does not.
FlightLog ParseFlightLog(
    const std::string& text,
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());

}  // namespace flightid::io
