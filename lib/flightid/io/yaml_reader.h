// Shared helpers for the YAML files flightid reads (model and experiment
// files): every error names the file, line and column of the offending node.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "flightid/core/expression.h"
#include "flightid/core/units.h"
#include "flightid/io/input_file.h"

namespace flightid::io {

class YamlReader {
 public:
  explicit YamlReader(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }

  [[noreturn]] void Fail(const YAML::Node& node,
                         const std::string& message) const;
  // The location of character `offset` of a scalar node's text.
  SourceLocation Where(const YAML::Node& node, size_t offset) const;
  std::string Scalar(const YAML::Node& node, const std::string& what) const;
  double Number(const YAML::Node& node, const std::string& what) const;
  Unit ParseUnitAt(const YAML::Node& node, const std::string& text) const;
  // Unknown keys are errors with the closest allowed key.
  void CheckKeys(const YAML::Node& map,
                 const std::vector<std::string>& allowed,
                 const std::string& what) const;
  std::vector<std::string> StringList(const YAML::Node& node,
                                      const std::string& what) const;

  // Parses a whole document; YAML syntax errors, and a document too large
  // for the memory of the machine, become InputErrors.
  static YAML::Node Load(const std::string& text, const std::string& path);
  // The text of a YAML file, a regular file of at most
  // limits.max_yaml_bytes (io/input_file.h); `what` names it in messages.
  static std::string Slurp(
      const std::string& path,
      const std::string& what,
      const ReadLimits& limits = ReadLimits::FromEnvironment());

 private:
  std::string path_;
};

}  // namespace flightid::io
