#include "flightid/io/yaml_reader.h"

#include <cmath>
#include <cstdlib>
#include <new>

#include "flightid/core/error.h"
#include "flightid/core/names.h"

namespace flightid::io {

void YamlReader::Fail(const YAML::Node& node,
                      const std::string& message) const {
  const YAML::Mark m = node.Mark();
  throw InputError(path_, m.line + 1, m.column + 1, message);
}

SourceLocation YamlReader::Where(const YAML::Node& node, size_t offset) const {
  const YAML::Mark m = node.Mark();
  const int quoted = node.Tag() == "!" ? 1 : 0;
  return {path_, m.line + 1, m.column + 1 + quoted + static_cast<int>(offset)};
}

std::string YamlReader::Scalar(const YAML::Node& node,
                               const std::string& what) const {
  if (!node.IsScalar()) Fail(node, what + " must be a single value");
  return node.Scalar();
}

double YamlReader::Number(const YAML::Node& node,
                          const std::string& what) const {
  const std::string s = Scalar(node, what);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
    Fail(node, what + " '" + s + "' is not a number");
  }
  return v;
}

Unit YamlReader::ParseUnitAt(const YAML::Node& node,
                             const std::string& text) const {
  std::string why;
  const auto unit = ParseUnit(text, &why);
  if (!unit) Fail(node, why);
  return *unit;
}

void YamlReader::CheckKeys(const YAML::Node& map,
                           const std::vector<std::string>& allowed,
                           const std::string& what) const {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(kv.first, "unknown key '" + key + "' in " + what +
                         DidYouMean(key, allowed) + " (expected " + list + ")");
    }
  }
}

std::vector<std::string> YamlReader::StringList(const YAML::Node& node,
                                                const std::string& what) const {
  std::vector<std::string> out;
  if (!node || node.IsNull()) return out;
  if (node.IsScalar()) return {node.Scalar()};
  if (!node.IsSequence()) Fail(node, what + " must be a list [a, b, ...]");
  for (const auto& item : node) out.push_back(Scalar(item, what));
  return out;
}

YAML::Node YamlReader::Load(const std::string& text, const std::string& path) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1,
                     "YAML syntax: " + e.msg);
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0,
                     "not enough memory to parse the YAML document (" +
                         FormatBytes(text.size()) + ")");
  }
}

std::string YamlReader::Slurp(const std::string& path,
                              const std::string& what,
                              const ReadLimits& limits) {
  return ReadTextFile(path, what, limits);
}

}  // namespace flightid::io
