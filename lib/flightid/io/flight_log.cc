#include "flightid/io/flight_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <string_view>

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

// Files up to this size are read whole; larger ones in blocks of this size.
constexpr size_t kBlock = size_t{16} << 20;

struct Delimiter {
  char delimiter = ',';
  size_t count = 0;  // occurrences outside quotes
};

Delimiter DetectDelimiter(std::string_view header) {
  size_t commas = 0, semicolons = 0, tabs = 0;
  bool quoted = false;
  for (char c : header) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    commas += c == ',';
    semicolons += c == ';';
    tabs += c == '\t';
  }
  if (tabs > commas && tabs > semicolons) return {'\t', tabs};
  if (semicolons > commas) return {';', semicolons};
  return {',', commas};
}

bool IsBlank(std::string_view s) {
  return s.find_first_not_of(" \t") == std::string_view::npos;
}

// Parses one line at a time, so a file can be read in blocks and only the
// numbers stay in memory.
class LogParser {
 public:
  LogParser(const std::string& path, const ReadLimits& limits)
      : limits_(limits) {
    log_.path = path;
  }

  // The number of lines of the whole file (exact when it is all in memory,
  // else an estimate) and its size in bytes: the columns are reserved from
  // them when the header has been read.
  void SetSizeEstimate(uint64_t lines, uint64_t bytes) {
    estimated_lines_ = lines;
    estimated_bytes_ = bytes;
  }

  void Line(std::string_view line) {
    if (line_number_ == std::numeric_limits<int>::max())
      throw InputError(log_.path, 0, 0,
                       "more than " + std::to_string(line_number_) +
                           " lines: split the file");
    ++line_number_;
    bytes_done_ += line.size() + 1;
    line = CleanLine(line, line_number_ == 1);
    if (IsBlank(line)) return;
    if (line[line.find_first_not_of(" \t")] == '#') return;
    if (!header_done_) {
      Header(line);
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

 private:
  void Header(std::string_view line) {
    const std::string& path = log_.path;
    const Delimiter detected = DetectDelimiter(line);
    log_.delimiter = detected.delimiter;
    // Counted before the fields are split (and counted again after).
    CheckColumns(detected.count + 1);
    fields_.reserve(detected.count + 1);
    if (!SplitCsvLine(line, log_.delimiter, &fields_, &why_))
      throw InputError(path, line_number_, 0, why_);
    CheckColumns(fields_.size());
    // Duplicates by open addressing: a table of at least twice the fields (a
    // power of two) holding each name's index and the high half of its hash,
    // so names are compared only when their hashes agree. One allocation, no
    // node per name.
    size_t slots = 2;
    while (slots < 2 * fields_.size()) slots *= 2;
    std::vector<uint64_t> table(slots, 0);  // 0: empty; else index + 1 | tag
    const std::hash<std::string_view> hash;
    for (size_t i = 0; i < fields_.size(); ++i) {
      const CsvField& f = fields_[i];
      if (f.text.empty())
        throw InputError(path, line_number_, f.column,
                         "empty column name in the header");
      const uint64_t h = hash(f.text);
      const uint64_t tag = h & 0xFFFFFFFF00000000u;
      size_t slot = static_cast<size_t>(h) & (slots - 1);
      for (; table[slot] != 0; slot = (slot + 1) & (slots - 1)) {
        const uint64_t entry = table[slot];
        if ((entry & 0xFFFFFFFF00000000u) == tag &&
            fields_[(entry & 0xFFFFFFFFu) - 1].text == f.text) {
          throw InputError(path, line_number_, f.column,
                           "duplicate column '" + f.text + "' in the header");
        }
      }
      table[slot] = tag | (i + 1);
    }
    table = {};
    log_.columns.reserve(fields_.size());
    for (auto& f : fields_) log_.columns.push_back(std::move(f.text));
    fields_.clear();
    log_.data.resize(log_.columns.size());
    Reserve();
    header_done_ = true;
  }

  void CheckColumns(uint64_t count) const {
    // The duplicate check holds column indices in 32 bits.
    const uint64_t limit = std::min(limits_.max_columns, kMaxColumns);
    if (count <= limit) return;
    throw InputError(log_.path, line_number_, 0,
                     "the header has " + std::to_string(count) +
                         " columns, over the limit of " +
                         std::to_string(limit) + "; " +
                         HowToRaise("FLIGHTID_MAX_COLUMNS", "max_columns",
                                    std::to_string(count)));
  }

  // Room for the rows still to come: no more than the lines left, no more
  // than the bytes left can hold (a row of n fields has at least n bytes with
  // its delimiters and line end), no more than the row limit.
  void Reserve() {
    const uint64_t ncol = log_.columns.size();
    const uint64_t lines_left = estimated_lines_ > uint64_t(line_number_)
                                    ? estimated_lines_ - line_number_
                                    : 0;
    const uint64_t bytes_left =
        estimated_bytes_ > bytes_done_ ? estimated_bytes_ - bytes_done_ : 0;
    const uint64_t rows =
        std::min({lines_left, bytes_left / ncol + 1, limits_.max_rows});
    for (auto& c : log_.data) c.reserve(rows);
    log_.line_of_row.reserve(rows);
  }

  void Row(std::string_view line) {
    const std::string& path = log_.path;
    if (log_.line_of_row.size() >= limits_.max_rows) {
      const uint64_t raised = limits_.max_rows > UINT64_MAX / 10
                                  ? UINT64_MAX
                                  : limits_.max_rows * 10;
      throw InputError(path, line_number_, 0,
                       "more than " + std::to_string(limits_.max_rows) +
                           " data rows, the limit; " +
                           HowToRaise("FLIGHTID_MAX_ROWS", "max_rows",
                                      std::to_string(raised)));
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const size_t ncol = log_.columns.size();
    const bool has_quote = line.find('"') != std::string_view::npos;
    if (has_quote) {
      // A quote: the CSV splitter.
      if (!SplitCsvLine(line, log_.delimiter, &fields_, &why_))
        throw InputError(path, line_number_, 0, why_);
      CheckFieldCount(fields_.size());
    }
    // Else the fast path splits on the delimiter and counts the fields as it
    // goes; a row with the wrong number of fields is refused with that
    // message, before any message about its cells.
    auto count_fields = [&] {
      return static_cast<size_t>(
                 std::count(line.begin(), line.end(), log_.delimiter)) +
             1;
    };
    size_t start = 0;
    for (size_t column = 0; column < ncol; ++column) {
      std::string_view cell;
      int cell_column;
      if (has_quote) {
        cell = fields_[column].text;
        cell_column = fields_[column].column;
      } else {
        if (start > line.size()) CheckFieldCount(count_fields());  // fewer
        size_t stop = line.find(log_.delimiter, start);
        if (stop == std::string_view::npos) stop = line.size();
        if (column + 1 == ncol && stop != line.size())
          CheckFieldCount(count_fields());  // more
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
          if (!has_quote) CheckFieldCount(count_fields());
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

  void CheckFieldCount(size_t count) const {
    const size_t ncol = log_.columns.size();
    if (count == ncol) return;
    throw InputError(log_.path, line_number_, 1,
                     "row has " + std::to_string(count) +
                         " fields, the header has " + std::to_string(ncol) +
                         (count == 1 && ncol > 1 ? " (wrong delimiter?)" : ""));
  }

  const ReadLimits limits_;
  FlightLog log_;
  int line_number_ = 0;
  uint64_t bytes_done_ = 0;  // of the lines so far, with their line ends
  uint64_t estimated_lines_ = 0;
  uint64_t estimated_bytes_ = 0;
  bool header_done_ = false;
  std::vector<CsvField> fields_;
  std::string why_;
};

// Hands the complete lines of text[0, size) to the parser and returns the
// offset after the last line end; with `last` also the rest.
size_t ParseLines(const char* text, size_t size, bool last, LogParser* parser) {
  size_t pos = 0;
  while (pos < size) {
    const void* end = std::memchr(text + pos, '\n', size - pos);
    if (!end) break;
    const size_t stop =
        static_cast<size_t>(static_cast<const char*>(end) - text);
    parser->Line(std::string_view(text + pos, stop - pos));
    pos = stop + 1;
  }
  if (last && pos < size) {
    parser->Line(std::string_view(text + pos, size - pos));
    pos = size;
  }
  return pos;
}

// The number of '\n' in text[0, size), by memchr (vectorized; std::count
// here is a byte loop).
uint64_t CountLineEnds(const char* text, size_t size) {
  uint64_t count = 0;
  const char* end = text + size;
  for (const char* p = text; (p = static_cast<const char*>(std::memchr(
                                  p, '\n', static_cast<size_t>(end - p))));
       ++p) {
    ++count;
  }
  return count;
}

[[noreturn]] void OutOfMemory(const std::string& path, uint64_t bytes) {
  throw InputError(
      path, 0, 0,
      "not enough memory to read the flight log (" + FormatBytes(bytes) + ")");
}

}  // namespace

FlightLog ParseFlightLog(const std::string& text,
                         const std::string& path,
                         const ReadLimits& limits) {
  try {
    LogParser parser(path, limits);
    parser.SetSizeEstimate(CountLineEnds(text.data(), text.size()) + 1,
                           text.size());
    ParseLines(text.data(), text.size(), true, &parser);
    return parser.Finish();
  } catch (const std::bad_alloc&) {
    OutOfMemory(path, text.size());
  }
}

FlightLog ReadFlightLog(const std::string& path, const ReadLimits& limits) {
  InputFile file(path, "flight log", limits.max_log_bytes,
                 "FLIGHTID_MAX_LOG_BYTES", "max_log_bytes");
  try {
    LogParser parser(path, limits);
    // The whole file if it fits in a block (one byte more, so the read that
    // finds its end needs no second buffer), else a block. The buffer grows
    // only for a line longer than itself. It is not zero-filled.
    size_t capacity =
        file.size() < kBlock ? std::max<size_t>(file.size() + 1, 4096) : kBlock;
    std::unique_ptr<char[]> buffer(new char[capacity]);
    size_t filled = 0;
    bool estimated = false;
    for (;;) {
      bool end = false;
      while (filled < capacity) {
        const size_t got = file.Read(buffer.get() + filled, capacity - filled);
        if (got == 0) {
          end = true;
          break;
        }
        filled += got;
      }
      if (!estimated) {
        // Lines of the whole file: counted if it is all here, else from the
        // mean line length of this block.
        const double lines =
            static_cast<double>(CountLineEnds(buffer.get(), filled));
        const uint64_t size = std::max<uint64_t>(file.size(), filled);
        parser.SetSizeEstimate(
            end ? static_cast<uint64_t>(lines) + 1
                : static_cast<uint64_t>(lines * static_cast<double>(size) /
                                        static_cast<double>(filled) * 1.02) +
                      16,
            size);
        estimated = true;
      }
      const size_t used = ParseLines(buffer.get(), filled, end, &parser);
      if (end) break;
      if (used == 0) {
        // One line fills the buffer: twice the room.
        std::unique_ptr<char[]> larger(new char[2 * capacity]);
        std::memcpy(larger.get(), buffer.get(), filled);
        buffer = std::move(larger);
        capacity *= 2;
        continue;
      }
      std::memmove(buffer.get(), buffer.get() + used, filled - used);
      filled -= used;
    }
    return parser.Finish();
  } catch (const std::bad_alloc&) {
    OutOfMemory(path, file.size());
  }
}

}  // namespace flightid::io
