#include "flightid/io/flight_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/io/csv.h"

namespace flightid::io {

int FlightLog::Find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

char DetectDelimiter(std::string_view header) {
  size_t commas = 0, semicolons = 0, tabs = 0;
  bool quoted = false;
  for (char c : header) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    commas += c == ',';
    semicolons += c == ';';
    tabs += c == '\t';
  }
  if (tabs > commas && tabs > semicolons) return '\t';
  if (semicolons > commas) return ';';
  return ',';
}

bool IsBlank(std::string_view s) {
  return s.find_first_not_of(" \t") == std::string_view::npos;
}

}  // namespace

FlightLog ParseFlightLog(const std::string& text, const std::string& path) {
  FlightLog log;
  log.path = path;
  size_t pos = 0;
  int line_number = 0;
  bool header_done = false;
  std::vector<CsvField> fields;
  std::string why;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_number;
    line = CleanLine(line, line_number == 1);
    if (IsBlank(line)) continue;
    if (line[line.find_first_not_of(" \t")] == '#') continue;
    if (!header_done) {
      log.delimiter = DetectDelimiter(line);
      if (!SplitCsvLine(line, log.delimiter, &fields, &why))
        throw InputError(path, line_number, 0, why);
      for (const auto& f : fields) {
        if (f.text.empty())
          throw InputError(path, line_number, f.column,
                           "empty column name in the header");
        for (const auto& c : log.columns) {
          if (c == f.text) {
            throw InputError(path, line_number, f.column,
                             "duplicate column '" + f.text + "' in the header");
          }
        }
        log.columns.push_back(f.text);
      }
      log.data.resize(log.columns.size());
      const size_t expected_rows =
          static_cast<size_t>(std::count(text.begin() + static_cast<long>(pos),
                                         text.end(), '\n')) +
          1;
      for (auto& c : log.data) c.reserve(expected_rows);
      log.line_of_row.reserve(expected_rows);
      header_done = true;
      continue;
    }
    // Fast path: split on the delimiter without quotes; fall back to the CSV
    // splitter.
    const size_t ncol = log.columns.size();
    size_t column = 0, start = 0;
    const bool has_quote = line.find('"') != std::string_view::npos;
    if (has_quote) {
      if (!SplitCsvLine(line, log.delimiter, &fields, &why))
        throw InputError(path, line_number, 0, why);
    }
    const size_t count = has_quote
                             ? fields.size()
                             : static_cast<size_t>(std::count(
                                   line.begin(), line.end(), log.delimiter)) +
                                   1;
    if (count != ncol) {
      throw InputError(
          path, line_number, 1,
          "row has " + std::to_string(count) + " fields, the header has " +
              std::to_string(ncol) +
              (count == 1 && ncol > 1 ? " (wrong delimiter?)" : ""));
    }
    for (column = 0; column < ncol; ++column) {
      std::string_view cell;
      int cell_column;
      if (has_quote) {
        cell = fields[column].text;
        cell_column = fields[column].column;
      } else {
        size_t stop = line.find(log.delimiter, start);
        if (stop == std::string_view::npos) stop = line.size();
        cell = line.substr(start, stop - start);
        cell_column = static_cast<int>(start) + 1;
        start = stop + 1;
      }
      while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t'))
        cell.remove_prefix(1);
      while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t'))
        cell.remove_suffix(1);
      double v = nan;
      if (!cell.empty() && cell != "nan" && cell != "NaN" && cell != "NA") {
        const char* b = cell.data();
        if (*b == '+') ++b;
        const auto r = std::from_chars(b, cell.data() + cell.size(), v);
        if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) {
          throw InputError(path, line_number, cell_column,
                           "cell '" + std::string(cell.substr(0, 40)) +
                               "' of column '" + log.columns[column] +
                               "' is not a number");
        }
      }
      log.data[column].push_back(v);
    }
    log.line_of_row.push_back(line_number);
  }
  if (!header_done)
    throw InputError(path, 0, 0, "empty file: no header row of channel names");
  if (log.rows() == 0)
    throw InputError(path, 0, 0, "the file has a header but no data rows");
  return log;
}

FlightLog ReadFlightLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, 0, 0, "cannot open flight log for reading");
  const std::streamsize size = in.tellg();
  std::string text(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(text.data(), size);
  return ParseFlightLog(text, path);
}

}  // namespace flightid::io
