// Reads derivative and reference tables: CSV with a header
// `name,value,unit[,note]` (further columns such as `sigma` or `tolerance` are
// kept by name), `#` comment lines, blank lines. Every value is converted to SI
// with its unit (flightid/core/units.h). This is the format of the published
// derivative sets in datasets/reference/ (NASA CR-2144, Teper CR-96008).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/units.h"
#include "flightid/io/input_file.h"

namespace flightid::io {

struct TableEntry {
  std::string name;
  double value = 0.0;  // in SI
  double value_as_written = 0.0;
  std::string unit_text;  // as written
  Unit unit;
  std::string note;
  std::map<std::string, double>
      extra_si;  // further numeric columns, converted with `unit`
  int line = 0;
};

class ParameterTable {
 public:
  ParameterTable() = default;
  ParameterTable(std::string path, std::vector<TableEntry> entries);

  const std::string& path() const { return path_; }
  const std::vector<TableEntry>& entries() const { return entries_; }
  const TableEntry* Find(const std::string& name) const;
  bool Has(const std::string& name) const { return Find(name) != nullptr; }
  // The SI value, or `fallback` when absent.
  double ValueOr(const std::string& name, double fallback) const;
  // Title from the first comment line (without '#'), or the file name.
  const std::string& title() const { return title_; }
  void set_title(std::string t) { title_ = std::move(t); }

 private:
  std::string path_;
  std::string title_;
  std::vector<TableEntry> entries_;
};

// Throws InputError naming file, line and column for: a missing or wrong
// header, a wrong number of fields, a non-numeric value, an unknown unit, a
// duplicate name; a file that is not a regular file or is larger than
// limits.max_yaml_bytes (io/input_file.h).
ParameterTable ReadParameterTable(
    const std::string& path,
    const ReadLimits& limits = ReadLimits::FromEnvironment());
ParameterTable ParseParameterTable(const std::string& text,
                                   const std::string& path);

}  // namespace flightid::io
