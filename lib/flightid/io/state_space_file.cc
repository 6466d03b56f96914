#include "flightid/io/state_space_file.h"

#include <new>
#include <sstream>
#include <string_view>

#include "flightid/core/error.h"
#include "flightid/core/units.h"
#include "flightid/io/csv.h"

namespace flightid::io {

namespace {

// The lines of a text as std::getline splits them: at '\n', with a last line
// without one, and no empty line after a final '\n'.
std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

}  // namespace

bool LooksLikeStateSpaceFile(const std::string& path,
                             const ReadLimits& limits) {
  std::string text;
  try {
    text = ReadTextFile(path, "file", limits);
  } catch (const InputError&) {
    return false;
  }
  bool first = true;
  for (const std::string_view raw : Lines(text)) {
    const std::string_view line = CleanLine(raw, first);
    first = false;
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string_view::npos || line[b] == '#') continue;
    return line.substr(b).rfind("states,", 0) == 0;
  }
  return false;
}

namespace {

StateSpaceModel ParseStateSpaceFile(const std::string& text,
                                    const std::string& path) {
  std::vector<std::string> states, state_units, inputs, input_units;
  std::vector<std::vector<double>> a_rows, b_rows;
  std::vector<int> a_lines;
  std::string why;
  std::vector<CsvField> fields;
  int line_number = 0;
  for (const std::string_view raw : Lines(text)) {
    ++line_number;
    const std::string_view line = CleanLine(raw, line_number == 1);
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string_view::npos || line[b] == '#') continue;
    if (!SplitCsvLine(line, ',', &fields, &why))
      throw InputError(path, line_number, 0, why);
    const std::string& key = fields[0].text;
    std::vector<std::string> names;
    for (size_t i = 1; i < fields.size(); ++i) names.push_back(fields[i].text);
    if (key == "states") {
      states = names;
    } else if (key == "state_units") {
      state_units = names;
    } else if (key == "inputs") {
      inputs = names;
    } else if (key == "input_units") {
      input_units = names;
    } else if (key == "A" || key == "B") {
      std::vector<double> row;
      for (size_t i = 1; i < fields.size(); ++i) {
        double v = 0.0;
        if (!ParseNumber(fields[i].text, &v)) {
          throw InputError(
              path, line_number, fields[i].column,
              "'" + fields[i].text + "' in row " + key + " is not a number");
        }
        row.push_back(v);
      }
      const size_t expected = key == "A" ? states.size() : inputs.size();
      if (states.empty())
        throw InputError(path, line_number, 1,
                         "the 'states,...' line must come first");
      if (row.size() != expected) {
        throw InputError(path, line_number, 1,
                         "row " + key + " has " + std::to_string(row.size()) +
                             " values, expected " + std::to_string(expected));
      }
      (key == "A" ? a_rows : b_rows).push_back(row);
      if (key == "A") a_lines.push_back(line_number);
    } else {
      throw InputError(
          path, line_number, 1,
          "unknown line '" + key +
              "' (expected states, state_units, inputs, input_units, A or B)");
    }
  }
  const size_t n = states.size();
  if (n == 0)
    throw InputError(path, 0, 0,
                     "no 'states,...' line: not a state-space file");
  if (a_rows.size() != n) {
    throw InputError(path, 0, 0,
                     "found " + std::to_string(a_rows.size()) +
                         " rows of A for " + std::to_string(n) + " states");
  }
  if (!inputs.empty() && b_rows.size() != n) {
    throw InputError(path, 0, 0,
                     "found " + std::to_string(b_rows.size()) +
                         " rows of B for " + std::to_string(n) + " states");
  }
  auto factors = [&](const std::vector<std::string>& names,
                     const std::vector<std::string>& units, const char* what,
                     std::vector<Signal>* signals) {
    if (!units.empty() && units.size() != names.size()) {
      throw InputError(path, 0, 0,
                       std::string(what) + " units do not match the names");
    }
    Eigen::VectorXd f =
        Eigen::VectorXd::Ones(static_cast<Eigen::Index>(names.size()));
    for (size_t i = 0; i < names.size(); ++i) {
      std::string si = "-";
      if (!units.empty()) {
        const auto unit = ParseUnit(units[i], &why);
        if (!unit)
          throw InputError(path, 0, 0,
                           std::string(what) + " " + names[i] + ": " + why);
        f[static_cast<Eigen::Index>(i)] = unit->to_si;
        si = unit->dimension.SiUnit();
        if (units[i] == "rad/s" || units[i] == "deg/s") si = "rad/s";
        if (units[i] == "rad" || units[i] == "deg") si = "rad";
      }
      signals->push_back({names[i], si});
    }
    return f;
  };
  StateSpaceModel model;
  model.description = "state-space model from " + path;
  const Eigen::VectorXd dx =
      factors(states, state_units, "state", &model.states);
  const Eigen::VectorXd du =
      factors(inputs, input_units, "input", &model.inputs);
  model.A.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  model.B.resize(static_cast<Eigen::Index>(n),
                 static_cast<Eigen::Index>(inputs.size()));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) model.A(i, j) = a_rows[i][j] * dx[i] / dx[j];
    for (size_t j = 0; j < inputs.size(); ++j)
      model.B(i, j) = b_rows[i][j] * dx[i] / du[j];
  }
  model.C = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n),
                                      static_cast<Eigen::Index>(n));
  model.D = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), model.B.cols());
  model.outputs = model.states;
  return model;
}

}  // namespace

StateSpaceModel ReadStateSpaceFile(const std::string& path,
                                   const ReadLimits& limits) {
  const std::string text = ReadTextFile(path, "file", limits);
  try {
    return ParseStateSpaceFile(text, path);
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0, "not enough memory to read the table");
  }
}

std::string FormatStateSpaceFile(const StateSpaceModel& m,
                                 const std::string& comment) {
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  auto names = [&](const char* key, const std::vector<Signal>& signals,
                   bool units) {
    text += key;
    for (const Signal& s : signals) text += "," + (units ? s.unit : s.name);
    text += "\n";
  };
  names("states", m.states, false);
  names("state_units", m.states, true);
  if (m.num_inputs() > 0) {
    names("inputs", m.inputs, false);
    names("input_units", m.inputs, true);
  }
  auto rows = [&](const char* key, const Eigen::MatrixXd& M) {
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      text += key;
      for (Eigen::Index j = 0; j < M.cols(); ++j)
        text += "," + FormatNumber("%.17g", M(i, j));
      text += "\n";
    }
  };
  rows("A", m.A);
  if (m.num_inputs() > 0) rows("B", m.B);
  return text;
}

}  // namespace flightid::io
