#include "flightid/pipeline/init_pipeline.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/units.h"
#include "flightid/io/flight_log.h"
#include "flightid/io/model_file.h"
#include "flightid/models/compiled_model.h"

namespace flightid {

bool InitOptions::IsValid(std::string* why) const {
  if (logs.empty() || model.empty()) {
    if (why)
      *why =
          "give the log (--log=flight.csv) and the model file "
          "(--model=model.yaml)";
    return false;
  }
  return true;
}

std::string ExperimentPathForLog(const std::string& log) {
  std::string stem = log;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0)
    stem.resize(stem.size() - 4);
  return stem + ".experiment.yaml";
}

namespace {

// Lower case, letters and digits only: "Pitch Rate" -> "pitchrate".
std::string Key(const std::string& name) {
  std::string key;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return key;
}

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Units written as the last part of a name ("alpha_deg", "q_radps").
const std::map<std::string, std::string>& SuffixUnits() {
  static const std::map<std::string, std::string> units = {
      {"rad", "rad"},
      {"deg", "deg"},
      {"radps", "rad/s"},
      {"rps", "rad/s"},
      {"rads", "rad/s"},
      {"dps", "deg/s"},
      {"degps", "deg/s"},
      {"degs", "deg/s"},
      {"radps2", "rad/s^2"},
      {"dps2", "deg/s^2"},
      {"degps2", "deg/s^2"},
      {"mps", "m/s"},
      {"ms", "m/s"},
      {"mps2", "m/s^2"},
      {"ms2", "m/s^2"},
      {"fps", "ft/s"},
      {"ftps", "ft/s"},
      {"fps2", "ft/s^2"},
      {"kt", "kt"},
      {"kts", "kt"},
      {"knots", "kt"},
      {"m", "m"},
      {"ft", "ft"},
      {"s", "s"},
      {"sec", "s"},
      {"g", "g"},
      {"n", "N"},
      {"lbf", "lbf"},
      {"pa", "Pa"},
      {"kgpm3", "kg/m^3"},
      {"nd", "-"},
      {"k", "K"},
  };
  return units;
}

// Names of the same quantity, by Key(): the first is the usual model name.
const std::vector<std::vector<std::string>>& Synonyms() {
  static const std::vector<std::vector<std::string>> groups = {
      {"alpha", "aoa", "alfa", "angleofattack", "incidence"},
      {"beta", "aos", "sideslip", "sideslipangle", "angleofsideslip"},
      {"p", "rollrate"},
      {"q", "pitchrate"},
      {"r", "yawrate"},
      {"phi", "roll", "rollangle", "bank", "bankangle"},
      {"theta", "pitch", "pitchangle", "pitchattitude"},
      {"psi", "yaw", "heading", "yawangle"},
      {"v", "tas", "vtas", "airspeed", "trueairspeed"},
      {"de", "elevator", "elev", "dele", "deltae", "elevatorangle",
       "elevatordeflection"},
      {"da", "aileron", "ail", "dela", "deltaa", "aileronangle"},
      {"dr", "rudder", "rud", "delr", "deltar", "rudderangle"},
      {"h", "altitude", "alt", "height"},
      {"qdot", "pitchacceleration"},
      {"pdot", "rollacceleration"},
      {"rdot", "yawacceleration"},
  };
  return groups;
}

const std::vector<std::string>* GroupOf(const std::string& key) {
  for (const auto& g : Synonyms()) {
    if (std::find(g.begin(), g.end(), key) != g.end()) return &g;
  }
  return nullptr;
}

// A column name split into the quantity and the unit written in it.
struct ColumnName {
  std::string column;
  std::string base;       // "Elevator", "alpha"
  std::string unit;       // "deg", "rad/s"; empty: none written
  std::string unit_from;  // how the unit was found, for the comment
};

ColumnName SplitColumn(const std::string& column) {
  ColumnName c{column, Trim(column), "", ""};
  const std::string t = Trim(column);
  if (!t.empty() && (t.back() == ']' || t.back() == ')')) {
    const char open = t.back() == ']' ? '[' : '(';
    const size_t at = t.rfind(open);
    if (at != std::string::npos && at > 0) {
      const std::string unit = Trim(t.substr(at + 1, t.size() - at - 2));
      std::string why;
      if (!unit.empty() && ParseUnit(unit, &why)) {
        c.base = Trim(t.substr(0, at));
        c.unit = unit;
        c.unit_from = "unit " + unit + " from the header";
        return c;
      }
    }
  }
  const size_t underscore = t.rfind('_');
  if (underscore != std::string::npos && underscore > 0) {
    const auto it = SuffixUnits().find(Key(t.substr(underscore + 1)));
    if (it != SuffixUnits().end()) {
      c.base = t.substr(0, underscore);
      c.unit = it->second;
      c.unit_from = "unit " + it->second + " from the suffix _" +
                    t.substr(underscore + 1);
    }
  }
  return c;
}

std::string YamlText(const std::string& s) {
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) ||
                              s[0] == '_' || s[0] == '.');
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ||
          c == '/' || c == '-'))
      plain = false;
  }
  static const std::set<std::string> reserved = {
      "y", "n", "yes", "no", "true", "false", "on", "off", "null"};
  if (reserved.count(Key(s))) plain = false;
  if (plain) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string RelativeTo(const std::string& path, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(file).parent_path();
  const fs::path target = fs::absolute(path);
  const fs::path rel =
      target.lexically_normal().lexically_relative(base.lexically_normal());
  return rel.empty() ? target.string() : rel.generic_string();
}

std::optional<Unit> UnitOf(const std::string& text) {
  std::string why;
  return ParseUnit(text, &why);
}

struct ModelName {
  std::string name, unit, role;  // role: state, input, output
};

// The score of `column` for `name`: 4 the same name, 3 the same ignoring
// case and punctuation, 2 a name of the same quantity, 1 the model name as a
// word of the column's ("Pitch rate, q"), 0 none.
int Score(const ModelName& name, const ColumnName& column) {
  if (column.base == name.name) return 4;
  const std::string a = Key(name.name), b = Key(column.base);
  if (a.empty() || b.empty()) return 0;
  if (a == b) return 3;
  const auto* group = GroupOf(a);
  if (group && std::find(group->begin(), group->end(), b) != group->end())
    return 2;
  std::string word;
  for (char c : column.base + " ") {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else {
      if (word == a) return 1;
      word.clear();
    }
  }
  return 0;
}

bool IsTimeName(const ColumnName& c) {
  const std::string k = Key(c.base);
  return k == "time" || k == "t" || k == "timestamp" || k == "times" ||
         k == "elapsed" || k == "elapsedtime";
}

class YamlBuilder {
 public:
  int Add(const std::string& text) {
    lines_.push_back(text);
    return static_cast<int>(lines_.size());
  }
  std::string Text() const {
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s;
  }

 private:
  std::vector<std::string> lines_;
};

// A comment aligned after `text`.
std::string WithComment(const std::string& text, const std::string& comment) {
  std::string s = text;
  if (s.size() < 44) s += std::string(44 - s.size(), ' ');
  return s + "  # " + comment;
}

}  // namespace

InitSummary InitExperiment(const InitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("init: " + why);
  const std::shared_ptr<const CompiledModel> loaded =
      LoadModelFile(options.model);
  const CompiledModel& model = *loaded;
  const ModelDefinition& def = model.definition();
  std::vector<io::FlightLog> logs;
  for (const auto& path : options.logs) logs.push_back(io::ReadFlightLog(path));

  InitSummary summary;
  YamlBuilder y;
  std::vector<std::pair<int, std::string>> next;  // (priority, text)
  const std::string experiment =
      options.experiment.empty() ? ExperimentPathForLog(options.logs.front())
                                 : options.experiment;

  // Columns of the first log (the others must have the same names).
  const io::FlightLog& first = logs.front();
  std::vector<ColumnName> columns;
  for (const auto& c : first.columns) columns.push_back(SplitColumn(c));
  for (size_t i = 1; i < logs.size(); ++i) {
    for (const auto& c : first.columns) {
      if (logs[i].Find(c) < 0)
        throw InputError(options.logs[i], 1, 0,
                         "has no column '" + c + "', which " +
                             options.logs.front() +
                             " has: init needs logs of one recorder");
    }
  }

  // The time column.
  int time = -1;
  std::string time_why;
  if (!options.time_column.empty()) {
    time = first.Find(options.time_column);
    if (time < 0)
      throw InputError(options.logs.front(), 1, 0,
                       "no time column '" + options.time_column + "'");
    time_why = "given";
  } else {
    for (size_t c = 0; c < columns.size() && time < 0; ++c) {
      if (IsTimeName(columns[c])) {
        time = static_cast<int>(c);
        time_why = "guessed: named time";
      }
    }
    if (time < 0) {
      time = 0;
      time_why = "guessed: the first column (no column is named time)";
      next.push_back({2, "the time column is a guess (the first column, '" +
                             first.columns[0] + "')"});
    }
  }
  summary.time_column = first.columns[static_cast<size_t>(time)];
  if (!columns[static_cast<size_t>(time)].unit.empty()) {
    const auto u = UnitOf(columns[static_cast<size_t>(time)].unit);
    if (u && u->to_si != 1.0)
      next.push_back({0, "the time column '" + summary.time_column +
                             "' is in " +
                             columns[static_cast<size_t>(time)].unit +
                             ": flightid needs seconds; convert the column"});
  }

  y.Add("# Experiment written by flightid init from " + options.logs.front() +
        (logs.size() > 1 ? " and " + std::to_string(logs.size() - 1) + " more"
                         : "") +
        " and " + options.model + ".");
  y.Add("# Every guess has a comment; check them, then: flightid check " +
        experiment);
  y.Add("model: " + YamlText(RelativeTo(options.model, experiment)));
  y.Add(WithComment("time: " + YamlText(summary.time_column), time_why));

  // The channel map: states, inputs, then outputs; a name once.
  std::vector<ModelName> names;
  std::set<std::string> seen;
  auto add_names = [&](const auto& list, const char* role) {
    for (const auto& q : list) {
      if (seen.insert(q.name).second)
        names.push_back({q.name, q.DisplayUnit(), role});
    }
  };
  add_names(def.states, "state");
  add_names(def.inputs, "input");
  add_names(def.outputs, "output");
  // Every (name, column) pair that matches, best first; each name and column
  // taken once. Ties go to the model's order of names, then the log's of
  // columns.
  struct Candidate {
    int score;
    size_t name, column;
  };
  std::vector<Candidate> candidates;
  std::vector<std::string> rejected;  // "column (unit) for name (unit)"
  for (size_t n = 0; n < names.size(); ++n) {
    const auto model_unit = UnitOf(names[n].unit);
    for (size_t c = 0; c < columns.size(); ++c) {
      if (static_cast<int>(c) == time) continue;
      const int score = Score(names[n], columns[c]);
      if (score == 0) continue;
      if (!columns[c].unit.empty() && model_unit) {
        const auto u = UnitOf(columns[c].unit);
        if (u && u->dimension != model_unit->dimension) {
          rejected.push_back("'" + columns[c].column + "' (" + columns[c].unit +
                             ") for " + names[n].name + " (" + names[n].unit +
                             ")");
          continue;
        }
      }
      candidates.push_back({score, n, c});
    }
  }
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  std::vector<int> column_of(names.size(), -1), score_of(names.size(), 0);
  std::vector<bool> used(columns.size(), false);
  for (const auto& k : candidates) {
    if (column_of[k.name] >= 0 || used[k.column]) continue;
    column_of[k.name] = static_cast<int>(k.column);
    score_of[k.name] = k.score;
    used[k.column] = true;
  }
  std::map<std::string, const ChannelGuess*> mapped;
  for (size_t i = 0; i < names.size(); ++i) {
    const ModelName& n = names[i];
    const int best = column_of[i], best_score = score_of[i];
    if (best < 0) continue;
    const auto model_unit = UnitOf(n.unit);
    const ColumnName& c = columns[static_cast<size_t>(best)];
    ChannelGuess g;
    g.model_name = n.name;
    g.column = c.column;
    const char* match = best_score == 4   ? "the same name"
                        : best_score == 3 ? "the same name but for case"
                        : best_score == 2
                            ? "a name of the same quantity"
                            : "the name as a word of the column's";
    g.why = "'" + c.column + "': " + match;
    if (!c.unit.empty()) {
      const auto u = UnitOf(c.unit);
      if (u && u->to_si != 1.0) g.unit = c.unit;
      g.why += ", " + c.unit_from;
    } else {
      g.why += ", no unit written: read as SI (" + n.unit + ")";
      // An angle or rate without a unit whose values exceed any plausible
      // radian value is probably in degrees.
      if (model_unit && model_unit->angle != 0) {
        double peak = 0;
        for (const auto& log : logs) {
          for (double v : log.data[static_cast<size_t>(best)]) {
            if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
          }
        }
        if (peak > 2 * 3.14159265358979) {
          g.why += "; values up to " + FormatNumber("%.4g", peak) +
                   ": degrees? then add unit: deg";
        }
      }
    }
    summary.channels.push_back(g);
  }
  for (const auto& g : summary.channels) mapped[g.model_name] = &g;

  // Segments from gaps in time.
  y.Add("data:");
  bool irregular_any = false;
  double rate = 0;
  for (size_t i = 0; i < logs.size(); ++i) {
    const std::vector<double>& t = logs[i].data[static_cast<size_t>(time)];
    const std::string stem =
        std::filesystem::path(options.logs[i]).stem().string();
    std::vector<double> steps;
    for (size_t k = 1; k < t.size(); ++k) steps.push_back(t[k] - t[k - 1]);
    if (steps.empty())
      throw InputError(options.logs[i], 0, 0,
                       "has one sample: a fit needs a record");
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    const double dt = sorted[sorted.size() / 2];
    if (!(dt > 0))
      throw InputError(options.logs[i], 0, 0,
                       "time does not increase (median step " +
                           FormatNumber("%.6g", dt) + ")");
    if (rate == 0) rate = 1.0 / dt;
    std::vector<std::pair<size_t, size_t>> runs;  // [first, last]
    size_t begin = 0;
    int irregular = 0;
    for (size_t k = 0; k < steps.size(); ++k) {
      if (steps[k] > 1.5 * dt) {
        runs.push_back({begin, k});
        begin = k + 1;
      } else if (std::abs(steps[k] - dt) > 0.01 * dt) {
        ++irregular;
      }
    }
    runs.push_back({begin, t.size() - 1});
    irregular_any = irregular_any || irregular > 0;
    const std::string file = YamlText(RelativeTo(options.logs[i], experiment));
    const bool one = runs.size() == 1;
    int number = 0;
    for (const auto& [a, b] : runs) {
      if (b - a + 1 < 3) {
        y.Add("  # " + FormatNumber("%.6g", t[a]) +
              " s: " + std::to_string(b - a + 1) +
              " samples between gaps left out (a fit needs at least 3)");
        continue;
      }
      ++number;
      ++summary.segments;
      const std::string name = one ? stem : stem + "_" + std::to_string(number);
      std::string item = "  - {name: " + YamlText(name) + ", file: " + file;
      std::string comment = std::to_string(b - a + 1) + " samples at " +
                            FormatNumber("%.4g", 1.0 / dt) + " Hz";
      if (!one) {
        item += ", window: [" + FormatNumber("%.12g", t[a]) + ", " +
                FormatNumber("%.12g", t[b]) + "]";
        comment += "; between gaps in time";
      }
      y.Add(WithComment(item + "}", comment));
    }
    if (irregular > 0) {
      next.push_back({1, options.logs[i] + ": " + std::to_string(irregular) +
                             " irregular time steps; the fit resamples to " +
                             FormatNumber("%.6g", 1.0 / dt) +
                             " Hz (resample_hz), check that this is wanted"});
    }
  }
  if (summary.segments == 0)
    throw InputError(options.logs.front(), 0, 0,
                     "no stretch of 3 samples between gaps in time");

  y.Add("channels:");
  for (const auto& n : names) {
    const auto it = mapped.find(n.name);
    if (it == mapped.end()) {
      const int line =
          y.Add("  # " + n.name + ": <column>" +
                std::string(n.name.size() < 20 ? 20 - n.name.size() : 1, ' ') +
                "# no column found for " + n.role + " " + n.name + " (" +
                n.unit + ")");
      if (n.role == std::string("input")) {
        next.push_back({0, "line " + std::to_string(line) + ": input " +
                               n.name + " (" + n.unit +
                               ") has no column: the fit needs it; write "
                               "its column (and unit) there and remove the #"});
      } else {
        next.push_back({1, "line " + std::to_string(line) + ": " + n.role +
                               " " + n.name +
                               " has no column: map it there if the log "
                               "records it"});
      }
      continue;
    }
    const ChannelGuess& g = *it->second;
    const std::string value = g.unit.empty()
                                  ? YamlText(g.column)
                                  : "{column: " + YamlText(g.column) +
                                        ", unit: " + YamlText(g.unit) + "}";
    const int line = y.Add(WithComment("  " + n.name + ": " + value, g.why));
    if (g.why.find("degrees?") != std::string::npos)
      next.push_back({1, "line " + std::to_string(line) + ": " + n.name +
                             " looks like degrees; add unit: deg if so"});
  }
  for (const auto& r : rejected)
    y.Add("  # not taken: " + r + ", another dimension");

  // The fit.
  std::vector<std::string> outputs, missing_outputs;
  for (const auto& o : def.outputs) {
    (mapped.count(o.name) ? outputs : missing_outputs).push_back(o.name);
  }
  bool every_state = true;
  for (const auto& s : def.states)
    every_state = every_state && mapped.count(s.name);
  bool every_input = true;
  for (const auto& u : def.inputs)
    every_input = every_input && mapped.count(u.name);
  summary.complete = every_input && !outputs.empty();
  y.Add("fit:");
  y.Add("  method: output_error");
  std::string list;
  for (const auto& o : outputs) list += (list.empty() ? "" : ", ") + o;
  const int outputs_line = y.Add(WithComment(
      "  outputs: [" + list + "]", missing_outputs.empty()
                                       ? "every model output has a column"
                                       : "without a column: " + [&] {
                                           std::string s;
                                           for (const auto& o : missing_outputs)
                                             s += (s.empty() ? "" : ", ") + o;
                                           return s;
                                         }()));
  if (outputs.empty())
    next.push_back({0, "line " + std::to_string(outputs_line) +
                           ": no model output has a column; map at least "
                           "one under channels:"});
  y.Add(WithComment(std::string("  initial_state: ") +
                        (every_state ? "first_sample" : "estimate"),
                    every_state
                        ? "every state has a column: its first sample"
                        : "a state has no column: estimated per segment"));
  if (irregular_any)
    y.Add(WithComment("  resample_hz: " + FormatNumber("%.6g", rate),
                      "irregular sampling: linear interpolation to the "
                      "median rate"));
  summary.yaml = y.Text();
  std::stable_sort(next.begin(), next.end(), [](const auto& a, const auto& b) {
    return a.first < b.first;
  });
  for (const auto& n : next) summary.next.push_back(n.second);
  return summary;
}

std::string ExperimentForManeuver(const ManeuverSpec& maneuver,
                                  const std::string& log,
                                  const std::string& experiment) {
  const std::shared_ptr<const CompiledModel> loaded =
      LoadModelFile(maneuver.model_file);
  const CompiledModel& model = *loaded;
  const ModelDefinition& def = model.definition();
  YamlBuilder y;
  y.Add("# Experiment of the simulated flight " + log +
        " (flightid simulate, "
        "maneuver " +
        maneuver.path +
        "): the maneuver's channels, its model "
        "and initial state.");
  y.Add("model: " + YamlText(RelativeTo(maneuver.model_file, experiment)));
  y.Add("time: time_s");
  y.Add("data:");
  std::string initial;
  for (const auto& s : def.states) {
    double value = 0;
    for (const auto& [name, v] : maneuver.initial_state) {
      if (name == s.name) value = v;
    }
    initial += (initial.empty() ? "" : ", ") + s.name + ": " +
               FormatNumber("%.17g", value);
  }
  y.Add("  - name: " + YamlText(std::filesystem::path(log).stem().string()));
  y.Add("    file: " + YamlText(RelativeTo(log, experiment)));
  y.Add("    initial_state: {" + initial + "}");
  y.Add("channels:");
  std::vector<std::string> outputs;
  for (const auto& c : maneuver.channels) {
    std::string value = "{column: " + YamlText(c.column);
    if (!c.unit_text.empty()) value += ", unit: " + YamlText(c.unit_text);
    // The recorder holds the sample of time t - delay at t: moved back.
    if (c.delay != 0) value += ", shift: " + FormatNumber("%.17g", -c.delay);
    y.Add("  " + c.model_name + ": " + value + "}");
    if (model.FindOutput(c.model_name) >= 0 &&
        std::find(outputs.begin(), outputs.end(), c.model_name) ==
            outputs.end())
      outputs.push_back(c.model_name);
  }
  y.Add("fit:");
  y.Add("  method: output_error");
  std::string list;
  for (const auto& o : outputs) list += (list.empty() ? "" : ", ") + o;
  y.Add("  outputs: [" + list + "]");
  y.Add("  interpolation: " + ToString(maneuver.interpolation));
  return y.Text();
}

}  // namespace flightid
