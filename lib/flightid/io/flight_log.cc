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

// Parses one line at a time, so a file can be read in blocks and only the
// numbers stay in memory.
class LogParser {
 public:
  explicit LogParser(const std::string& path) { log_.path = path; }

  // `remaining_bytes` (after this line) sizes the columns once the header is
  // read.
  void Line(std::string_view line, size_t expected_rows) {
    ++line_number_;
    line = CleanLine(line, line_number_ == 1);
    if (IsBlank(line)) return;
    if (line[line.find_first_not_of(" \t")] == '#') return;
    if (!header_done_) {
      Header(line, expected_rows);
      return;
    }
    Row(line);
  }

  FlightLog Finish() {
    if (!header_done_)
      throw InputError(log_.path, 0, 0,
                       "empty file: no header row of channel names");
    if (log_.rows() == 0)
      throw InputError(log_.path, 0, 0,
                       "the file has a header but no data rows");
    return std::move(log_);
  }

  bool header_done() const { return header_done_; }
  void Reserve(size_t rows) {
    for (auto& c : log_.data) c.reserve(rows);
    log_.line_of_row.reserve(rows);
  }

 private:
  void Header(std::string_view line, size_t expected_rows) {
    const std::string& path = log_.path;
    log_.delimiter = DetectDelimiter(line);
    if (!SplitCsvLine(line, log_.delimiter, &fields_, &why_))
      throw InputError(path, line_number_, 0, why_);
    for (const auto& f : fields_) {
      if (f.text.empty())
        throw InputError(path, line_number_, f.column,
                         "empty column name in the header");
      for (const auto& c : log_.columns) {
        if (c == f.text) {
          throw InputError(path, line_number_, f.column,
                           "duplicate column '" + f.text + "' in the header");
        }
      }
      log_.columns.push_back(f.text);
    }
    log_.data.resize(log_.columns.size());
    Reserve(expected_rows);
    header_done_ = true;
  }

  void Row(std::string_view line) {
    const std::string& path = log_.path;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Fast path: split on the delimiter without quotes; fall back to the CSV
    // splitter.
    const size_t ncol = log_.columns.size();
    size_t start = 0;
    const bool has_quote = line.find('"') != std::string_view::npos;
    if (has_quote && !SplitCsvLine(line, log_.delimiter, &fields_, &why_)) {
      throw InputError(path, line_number_, 0, why_);
    }
    const size_t count = has_quote
                             ? fields_.size()
                             : static_cast<size_t>(std::count(
                                   line.begin(), line.end(), log_.delimiter)) +
                                   1;
    if (count != ncol) {
      throw InputError(
          path, line_number_, 1,
          "row has " + std::to_string(count) + " fields, the header has " +
              std::to_string(ncol) +
              (count == 1 && ncol > 1 ? " (wrong delimiter?)" : ""));
    }
    for (size_t column = 0; column < ncol; ++column) {
      std::string_view cell;
      int cell_column;
      if (has_quote) {
        cell = fields_[column].text;
        cell_column = fields_[column].column;
      } else {
        size_t stop = line.find(log_.delimiter, start);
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
          throw InputError(path, line_number_, cell_column,
                           "cell '" + std::string(cell.substr(0, 40)) +
                               "' of column '" + log_.columns[column] +
                               "' is not a number");
        }
      }
      log_.data[column].push_back(v);
    }
    log_.line_of_row.push_back(line_number_);
  }

  FlightLog log_;
  int line_number_ = 0;
  bool header_done_ = false;
  std::vector<CsvField> fields_;
  std::string why_;
};

}  // namespace

FlightLog ParseFlightLog(const std::string& text, const std::string& path) {
  LogParser parser(path);
  size_t pos = 0;
  const size_t lines =
      static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    parser.Line(std::string_view(text.data() + pos, end - pos), lines);
    pos = end + 1;
  }
  return parser.Finish();
}

FlightLog ReadFlightLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, 0, 0, "cannot open flight log for reading");
  const size_t size = static_cast<size_t>(in.tellg());
  in.seekg(0);
  // Blocks of 16 MiB; the columns are sized from the mean length of the first
  // block's lines.
  constexpr size_t kBlock = 16u << 20;
  std::string buffer;
  LogParser parser(path);
  bool reserved = false;
  size_t consumed = 0;
  std::vector<char> block(kBlock);
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(kBlock));
    const size_t got = static_cast<size_t>(in.gcount());
    if (got == 0) break;
    buffer.append(block.data(), got);
    size_t pos = 0, lines = 0;
    for (;;) {
      const size_t end = buffer.find('\n', pos);
      if (end == std::string::npos) break;
      parser.Line(std::string_view(buffer.data() + pos, end - pos), 0);
      pos = end + 1;
      ++lines;
    }
    consumed += pos;
    if (!reserved && parser.header_done() && lines > 0) {
      parser.Reserve(
          static_cast<size_t>(static_cast<double>(size) /
                              (static_cast<double>(consumed) / lines) * 1.02) +
          16);
      reserved = true;
    }
    buffer.erase(0, pos);
  }
  if (!buffer.empty()) parser.Line(buffer, 0);
  return parser.Finish();
}

}  // namespace flightid::io
