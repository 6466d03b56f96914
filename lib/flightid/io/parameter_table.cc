#include "flightid/io/parameter_table.h"

#include <new>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/io/csv.h"

namespace flightid::io {

ParameterTable::ParameterTable(std::string path,
                               std::vector<TableEntry> entries)
    : path_(std::move(path)), title_(path_), entries_(std::move(entries)) {}

const TableEntry* ParameterTable::Find(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

double ParameterTable::ValueOr(const std::string& name, double fallback) const {
  const TableEntry* e = Find(name);
  return e ? e->value : fallback;
}

ParameterTable ParseParameterTable(const std::string& text,
                                   const std::string& path) {
  std::istringstream in(text);
  std::string raw;
  int line_number = 0;
  std::vector<std::string> header;
  std::vector<TableEntry> entries;
  std::string title;
  std::vector<CsvField> fields;
  std::string why;
  while (std::getline(in, raw)) {
    ++line_number;
    const std::string_view line = CleanLine(raw, line_number == 1);
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos) continue;
    if (line[first] == '#') {
      if (title.empty()) title = std::string(line.substr(first + 1));
      continue;
    }
    if (!SplitCsvLine(line, ',', &fields, &why))
      throw InputError(path, line_number, 0, why);
    if (header.empty()) {
      for (const auto& f : fields) header.push_back(f.text);
      if (header.size() < 3 || header[0] != "name" || header[1] != "value" ||
          header[2] != "unit") {
        throw InputError(path, line_number, 1,
                         "expected the header 'name,value,unit[,note]' of a "
                         "derivative table");
      }
      continue;
    }
    if (fields.size() < 3 || fields.size() > header.size()) {
      throw InputError(path, line_number, 1,
                       "expected " + std::to_string(header.size()) +
                           " fields (" + "name,value,unit...), found " +
                           std::to_string(fields.size()));
    }
    TableEntry entry;
    entry.line = line_number;
    entry.name = fields[0].text;
    if (entry.name.empty())
      throw InputError(path, line_number, 1, "empty name");
    if (!ParseNumber(fields[1].text, &entry.value_as_written)) {
      throw InputError(path, line_number, fields[1].column,
                       "value '" + fields[1].text + "' of " + entry.name +
                           " is not a number");
    }
    entry.unit_text = fields[2].text;
    const auto unit = ParseUnit(entry.unit_text, &why);
    if (!unit) throw InputError(path, line_number, fields[2].column, why);
    entry.unit = *unit;
    entry.value = entry.value_as_written * unit->to_si;
    for (size_t i = 3; i < fields.size(); ++i) {
      if (header[i] == "note") {
        entry.note = fields[i].text;
        continue;
      }
      if (fields[i].text.empty()) continue;
      double v = 0.0;
      if (!ParseNumber(fields[i].text, &v)) {
        throw InputError(
            path, line_number, fields[i].column,
            header[i] + " '" + fields[i].text + "' is not a number");
      }
      entry.extra_si[header[i]] = v * unit->to_si;
    }
    for (const auto& other : entries) {
      if (other.name == entry.name) {
        throw InputError(path, line_number, 1,
                         "duplicate name '" + entry.name +
                             "' (first defined on line " +
                             std::to_string(other.line) + ")");
      }
    }
    entries.push_back(std::move(entry));
  }
  if (header.empty())
    throw InputError(path, 0, 0, "empty table: no header 'name,value,unit'");
  ParameterTable table(path, std::move(entries));
  if (!title.empty()) {
    const size_t b = title.find_first_not_of(' ');
    table.set_title(b == std::string::npos ? title : title.substr(b));
  }
  return table;
}

ParameterTable ReadParameterTable(const std::string& path,
                                  const ReadLimits& limits) {
  const std::string text = ReadTextFile(path, "file", limits);
  try {
    return ParseParameterTable(text, path);
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0, "not enough memory to read the table");
  }
}

}  // namespace flightid::io
