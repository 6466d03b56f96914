#include "flightid/io/model_file.h"

#include <yaml-cpp/yaml.h>

#include <new>

#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/yaml_reader.h"

namespace flightid::io {

namespace {

ModelDefinition ParseModelFileAt(const std::string& text,
                                 const std::string& path,
                                 int depth,
                                 const ReadLimits& limits);

// The declarations of `from` appended to `to` (an included file's come first).
void Merge(ModelDefinition from, ModelDefinition* to) {
  auto append = [](auto& source, auto& target) {
    target.insert(target.end(), std::make_move_iterator(source.begin()),
                  std::make_move_iterator(source.end()));
  };
  append(from.states, to->states);
  append(from.inputs, to->inputs);
  append(from.parameters, to->parameters);
  append(from.constants, to->constants);
  append(from.definitions, to->definitions);
  append(from.equations, to->equations);
  append(from.outputs, to->outputs);
  append(from.tables, to->tables);
  append(from.includes, to->includes);
}

class Reader : public YamlReader {
 public:
  Reader(std::string path, int depth, const ReadLimits& limits)
      : YamlReader(std::move(path)), depth_(depth), limits_(limits) {}

  // A name with a unit; `unit_node` is null when no unit is written ("-").
  // A declared name: an identifier (a letter or '_', then letters, digits
  // and '_'), the only names an equation can use; anything else (a name
  // starting with '=' would be a formula where estimates.csv is opened in a
  // spreadsheet) is refused at its key.
  std::string Name(const YAML::Node& key) const {
    const std::string name = Scalar(key, "name");
    const auto letter = [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    bool ok = !name.empty() && letter(name[0]);
    for (char c : name) ok = ok && (letter(c) || (c >= '0' && c <= '9'));
    if (!ok) {
      std::string shown;  // bytes outside printable ASCII as '?'
      for (char c : name.substr(0, 60)) shown += c >= ' ' && c <= '~' ? c : '?';
      Fail(key, "'" + shown +
                    "' is not a name an equation can use: begin with a letter "
                    "or '_', then letters, digits and '_'");
    }
    return name;
  }

  DeclaredQuantity Declare(const YAML::Node& key,
                           const YAML::Node& unit_node) const {
    DeclaredQuantity q;
    q.name = Name(key);
    q.where = Where(key, 0);
    q.unit_text = unit_node && !unit_node.IsNull()
                      ? Scalar(unit_node, "unit of " + q.name)
                      : "-";
    q.unit = ParseUnitAt(unit_node && !unit_node.IsNull() ? unit_node : key,
                         q.unit_text);
    return q;
  }

  // name: unit   or   name: {unit: ...}
  DeclaredQuantity Quantity(const YAML::Node& key,
                            const YAML::Node& value) const {
    if (value.IsMap()) {
      CheckKeys(value, {"unit"}, key.as<std::string>());
      return Declare(key, value["unit"]);
    }
    return Declare(key, value);
  }

  EquationText Equation(const YAML::Node& node, const std::string& what) const {
    const std::string text = Scalar(node, what);
    const size_t eq = text.find('=');
    if (eq == std::string::npos)
      Fail(node, what + " must read 'name = expression'");
    EquationText e;
    e.target = text.substr(0, eq);
    e.target.erase(0, e.target.find_first_not_of(" \t"));
    e.target.erase(e.target.find_last_not_of(" \t") + 1);
    size_t rhs = eq + 1;
    while (rhs < text.size() && (text[rhs] == ' ' || text[rhs] == '\t')) ++rhs;
    e.expression = text.substr(rhs);
    e.where = Where(node, rhs);
    e.target_where = Where(node, text.find_first_not_of(" \t"));
    if (e.target.empty()) Fail(node, what + " has no name before '='");
    return e;
  }

  ModelDefinition Read(const YAML::Node& root) const {
    if (!root.IsMap()) {
      if (root.IsNull()) throw InputError(path(), 0, 0, "empty model file");
      Fail(root,
           "a model file is a YAML mapping (name:, states:, equations:, ...)");
    }
    CheckKeys(
        root,
        {"name", "description", "states", "inputs", "parameters", "constants",
         "definitions", "equations", "outputs", "tables", "include"},
        "the model file");
    ModelDefinition m;
    m.file = path();
    // include: [file, ...]: those files' declarations first (paths relative
    // to this file), so several models share their aerodynamics.
    if (const YAML::Node inc = root["include"]) {
      const std::vector<std::string> files =
          inc.IsSequence() ? StringList(inc, "include")
                           : std::vector<std::string>{Scalar(inc, "include")};
      for (const std::string& f : files) {
        if (depth_ >= 8)
          Fail(inc, "include nests deeper than 8 files: is there a cycle?");
        const std::string resolved = ResolvePath(path(), f);
        std::string text;
        try {
          text = Slurp(resolved, "model file", limits_);
        } catch (const InputError& e) {
          // A file that is not there keeps the short message; a file refused
          // (not a regular file, over the size limit) says why.
          const std::string why = e.what();
          const std::string prefix = FormatLocation(resolved, 0, 0);
          const std::string reason = why.compare(0, prefix.size(), prefix) == 0
                                         ? why.substr(prefix.size())
                                         : why;
          Fail(inc, "cannot read the included model file " + resolved +
                        (reason == "cannot open model file for reading"
                             ? ""
                             : ": " + reason));
        }
        m.includes.push_back(resolved);
        Merge(ParseModelFileAt(text, resolved, depth_ + 1, limits_), &m);
      }
    }
    if (root["name"]) m.name = Scalar(root["name"], "name");
    if (root["description"])
      m.description = Scalar(root["description"], "description");
    auto map_of = [&](const char* key) {
      const YAML::Node n = root[key];
      if (n && !n.IsMap() && !n.IsNull())
        Fail(n, std::string(key) + " must be a mapping name: ...");
      return n;
    };
    if (const YAML::Node n = map_of("states")) {
      for (const auto& kv : n)
        m.states.push_back(Quantity(kv.first, kv.second));
    }
    if (const YAML::Node n = map_of("inputs")) {
      for (const auto& kv : n)
        m.inputs.push_back(Quantity(kv.first, kv.second));
    }
    if (const YAML::Node n = map_of("parameters")) {
      for (const auto& kv : n)
        m.parameters.push_back(Parameter(kv.first, kv.second));
    }
    if (const YAML::Node n = map_of("constants")) {
      for (const auto& kv : n) {
        ConstantDeclaration c;
        if (kv.second.IsMap()) {
          CheckKeys(kv.second, {"value", "unit"}, kv.first.as<std::string>());
          static_cast<DeclaredQuantity&>(c) =
              Declare(kv.first, kv.second["unit"]);
          if (!kv.second["value"])
            Fail(kv.first, "constant " + c.name + " needs a value");
          c.value =
              Number(kv.second["value"], "value of " + c.name) * c.unit.to_si;
        } else {
          static_cast<DeclaredQuantity&>(c) = Declare(kv.first, YAML::Node());
          c.value = Number(kv.second, "value of " + c.name);
        }
        m.constants.push_back(c);
      }
    }
    for (const char* key : {"definitions", "equations"}) {
      const YAML::Node n = root[key];
      if (!n || n.IsNull()) continue;
      if (!n.IsSequence())
        Fail(n, std::string(key) + " must be a list of '- name = expression'");
      for (const auto& item : n) {
        (std::string(key) == "equations" ? m.equations : m.definitions)
            .push_back(Equation(item, std::string(key) == "equations"
                                          ? "an equation"
                                          : "a definition"));
      }
    }
    if (const YAML::Node n = map_of("tables")) {
      for (const auto& kv : n) m.tables.push_back(Table(kv.first, kv.second));
    }
    if (const YAML::Node n = map_of("outputs")) {
      for (const auto& kv : n) {
        OutputDeclaration o;
        if (kv.second.IsMap()) {
          CheckKeys(kv.second, {"unit", "equation"},
                    "output " + kv.first.as<std::string>());
          if (!kv.second["unit"])
            Fail(kv.first,
                 "output " + kv.first.as<std::string>() + " needs a unit");
          static_cast<DeclaredQuantity&>(o) =
              Declare(kv.first, kv.second["unit"]);
        } else {
          static_cast<DeclaredQuantity&>(o) = Declare(kv.first, kv.second);
        }
        const YAML::Node eq =
            kv.second.IsMap() ? kv.second["equation"] : YAML::Node();
        o.equation.target = o.name;
        if (eq && !eq.IsNull()) {
          o.equation.expression = Scalar(eq, "equation of output " + o.name);
          o.equation.where = Where(eq, 0);
        } else {
          o.equation.expression = o.name;
          o.equation.where = Where(kv.first, 0);
        }
        m.outputs.push_back(o);
      }
    }
    return m;
  }

  // name: {breakpoints: [..] or [[..], [..]], breakpoint_unit: u or [u, v],
  //        values: [..] or [[..], ..] (a row per first breakpoint), unit: u}
  LookupTable Table(const YAML::Node& key, const YAML::Node& value) const {
    LookupTable t;
    t.name = Name(key);
    t.where = Where(key, 0);
    const std::string what = "table " + t.name;
    if (!value.IsMap())
      Fail(key, what + " is {breakpoints: [...], values: [...], unit: ...}");
    CheckKeys(value, {"breakpoints", "breakpoint_unit", "values", "unit"},
              what);
    const YAML::Node bp = value["breakpoints"], v = value["values"];
    if (!bp || !bp.IsSequence() || bp.size() == 0)
      Fail(key, what + " needs breakpoints: [x0, x1, ...] (or two lists)");
    if (!v || !v.IsSequence()) Fail(key, what + " needs values: [...]");
    const bool two = bp[0].IsSequence();
    if (two && bp.size() != 2)
      Fail(bp, what + ": a 2-D table has two breakpoint lists");
    const YAML::Node bu = value["breakpoint_unit"];
    if (bu && two != bu.IsSequence())
      Fail(bu, what + ": give one breakpoint unit per breakpoint list");
    auto unit_of = [&](const YAML::Node& u) {
      return u && !u.IsNull() ? ParseUnitAt(u, Scalar(u, "unit")).to_si : 1.0;
    };
    auto text_of = [&](const YAML::Node& u) {
      return u && !u.IsNull() ? Scalar(u, "unit") : std::string("-");
    };
    const double value_si = unit_of(value["unit"]);
    t.value_unit = text_of(value["unit"]);
    auto breakpoints = [&](const YAML::Node& list, double to_si) {
      if (!list.IsSequence() || list.size() < 2)
        Fail(list, what + ": a breakpoint list has at least two values");
      std::vector<double> out;
      for (const auto& x : list) {
        out.push_back(Number(x, "breakpoint") * to_si);
        if (out.size() > 1 && !(out.back() > out[out.size() - 2]))
          Fail(x, what + ": breakpoints must increase strictly");
      }
      return out;
    };
    auto row = [&](const YAML::Node& list, size_t n) {
      if (!list.IsSequence() || list.size() != n)
        Fail(list, what + ": expected " + std::to_string(n) +
                       " values, one per breakpoint");
      for (const auto& x : list)
        t.values.push_back(Number(x, "value") * value_si);
    };
    if (!two) {
      t.x = breakpoints(bp, unit_of(bu));
      t.x_unit = text_of(bu);
      row(v, t.x.size());
    } else {
      t.x = breakpoints(bp[0], bu ? unit_of(bu[0]) : 1.0);
      t.y = breakpoints(bp[1], bu ? unit_of(bu[1]) : 1.0);
      if (bu) {
        t.x_unit = text_of(bu[0]);
        t.y_unit = text_of(bu[1]);
      }
      if (v.size() != t.x.size())
        Fail(v, what + ": expected " + std::to_string(t.x.size()) +
                    " rows, one per first breakpoint");
      for (const auto& r : v) row(r, t.y.size());
    }
    return t;
  }

  ParameterDeclaration Parameter(const YAML::Node& key,
                                 const YAML::Node& value) const {
    ParameterDeclaration p;
    if (!value.IsMap()) {
      static_cast<DeclaredQuantity&>(p) = Declare(key, YAML::Node());
      p.value = Number(value, "start value of " + p.name);
      return p;
    }
    CheckKeys(value, {"value", "unit", "free", "bounds", "prior"},
              "parameter " + key.as<std::string>());
    static_cast<DeclaredQuantity&>(p) = Declare(key, value["unit"]);
    if (!value["value"])
      Fail(key, "parameter " + p.name + " needs a start value (value: ...)");
    const double f = p.unit.to_si;
    p.value = Number(value["value"], "value of " + p.name) * f;
    if (value["free"]) {
      const std::string s = Scalar(value["free"], "free");
      if (s != "true" && s != "false")
        Fail(value["free"], "free must be true or false");
      p.free = s == "true";
    }
    if (const YAML::Node b = value["bounds"]) {
      if (!b.IsSequence() || b.size() != 2)
        Fail(b, "bounds must be [lower, upper] (use null for none)");
      if (!b[0].IsNull() && b[0].Scalar() != "null")
        p.lower = Number(b[0], "lower bound") * f;
      if (!b[1].IsNull() && b[1].Scalar() != "null")
        p.upper = Number(b[1], "upper bound") * f;
      if (p.lower && p.upper && !(*p.lower < *p.upper))
        Fail(b, "lower bound must be below the upper bound");
      if ((p.lower && p.value < *p.lower) || (p.upper && p.value > *p.upper)) {
        Fail(value["value"],
             "start value of " + p.name + " is outside its bounds");
      }
    }
    if (const YAML::Node pr = value["prior"]) {
      if (!pr.IsMap() || !pr["value"] || !pr["sigma"])
        Fail(pr, "prior must be {value: ..., sigma: ...}");
      CheckKeys(pr, {"value", "sigma"}, "prior of " + p.name);
      p.prior_value = Number(pr["value"], "prior value") * f;
      p.prior_sigma = Number(pr["sigma"], "prior sigma") * f;
      if (!(*p.prior_sigma > 0))
        Fail(pr["sigma"], "prior sigma must be positive");
    }
    return p;
  }

 private:
  int depth_ = 0;
  ReadLimits limits_;
};

ModelDefinition ParseModelFileAt(const std::string& text,
                                 const std::string& path,
                                 int depth,
                                 const ReadLimits& limits) {
  const YAML::Node root = YamlReader::Load(text, path);
  try {
    return Reader(path, depth, limits).Read(root);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0, "not enough memory to read the model file");
  }
}

}  // namespace

ModelDefinition ParseModelFile(const std::string& text,
                               const std::string& path,
                               const ReadLimits& limits) {
  return ParseModelFileAt(text, path, 0, limits);
}

ModelDefinition ReadModelFile(const std::string& path,
                              const ReadLimits& limits) {
  return ParseModelFile(YamlReader::Slurp(path, "model file", limits), path,
                        limits);
}

}  // namespace flightid::io
