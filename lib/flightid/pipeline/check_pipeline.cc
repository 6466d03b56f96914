#include "flightid/pipeline/check_pipeline.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/identify/experiment.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/io/state_space_file.h"
#include "flightid/io/ulog.h"
#include "flightid/io/yaml_reader.h"
#include "flightid/models/compiled_model.h"
#include "flightid/models/unit_check.h"
#include "flightid/modes/modal_analysis.h"
#include "flightid/simulate/maneuver_file.h"
#include "flightid/simulate/synthetic_log.h"

namespace flightid {

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string DescribeModel(const CompiledModel& model) {
  const ModelDefinition& m = model.definition();
  std::ostringstream o;
  o << "model: " << m.name << " (" << m.file << ")\n";
  auto list = [&](const char* what, const auto& q) {
    o << "  " << what << " (" << q.size() << "):";
    for (const auto& x : q)
      o << " " << x.name << " (" << x.DisplayUnit() << ")";
    o << "\n";
  };
  list("states", m.states);
  list("inputs", m.inputs);
  list("outputs", m.outputs);
  o << "  parameters (" << m.parameters.size() << "):";
  for (const auto& p : m.parameters)
    o << " " << p.name << (p.free ? "" : " (fixed)");
  o << "\n  "
    << (model.is_affine() ? "linear (affine in states and inputs)"
                          : "nonlinear")
    << ", " << model.num_instructions() << " tape instructions\n";
  return o.str();
}

}  // namespace

FileKind DetectFileKind(const std::string& path) {
  if (EndsWith(path, ".csv"))
    return io::LooksLikeStateSpaceFile(path) ? FileKind::kStateSpace
                                             : FileKind::kTable;
  if (EndsWith(path, ".ulg")) return FileKind::kULog;
  const YAML::Node root =
      io::YamlReader::Load(io::YamlReader::Slurp(path, "file"), path);
  if (!root.IsMap()) {
    throw InputError(path, 1, 1,
                     "not an experiment, model or maneuver file (a YAML "
                     "mapping)");
  }
  if (root["data"] || root["fit"]) return FileKind::kExperiment;
  if (root["duration"] || root["sample_rate"] || root["turbulence"])
    return FileKind::kManeuver;
  for (const char* key : {"states", "equations", "parameters", "include",
                          "outputs", "definitions"}) {
    if (root[key]) return FileKind::kModel;
  }
  throw InputError(path, 1, 1,
                   "neither an experiment (data:), a maneuver (duration:, "
                   "sample_rate:) nor a model file (states:, equations:)");
}

std::string CheckFile(const std::string& path) {
  switch (DetectFileKind(path)) {
    case FileKind::kExperiment:
      return DescribeExperiment(LoadExperiment(path)) +
             "ok: model, data and channel map are consistent\n"
             "next: flightid fit " +
             path + " --out=DIR\n";
    case FileKind::kModel: {
      ModelDefinition definition = io::ReadModelFile(path);
      // Every unit problem, not only the first (the model still compiles).
      const std::vector<UnitProblem> problems = CheckModelUnits(definition);
      if (!problems.empty()) {
        std::string all;
        for (size_t i = 1; i < problems.size(); ++i)
          all += "\n" + problems[i].ToString();
        const UnitProblem& p = problems.front();
        throw InputError(p.where.file, p.where.line, p.where.column,
                         p.message + all);
      }
      const CompiledModel model(std::move(definition));
      return DescribeModel(model) +
             "ok: the model file compiles and its units agree\n"
             "next: an experiment for your log: flightid init "
             "--log=flight.csv --model=" +
             path + "\n";
    }
    case FileKind::kManeuver: {
      const ManeuverSpec m = ReadManeuverFile(path);
      const SyntheticLog log = GenerateSyntheticLog(m, 1);
      std::ostringstream o;
      o << "maneuver: " << path << "\n  " << m.inputs.size() << " input"
        << (m.inputs.size() == 1 ? "" : "s") << ", " << m.channels.size()
        << " recorded channels, " << log.samples() << " samples at "
        << m.sample_rate << " Hz; " << m.Describe() << "\n";
      return o.str() + "ok: the maneuver flies its model (" + m.model_file +
             ")\nnext: flightid simulate --maneuver=" + path +
             " --log=flight.csv\n";
    }
    case FileKind::kStateSpace: {
      const StateSpaceModel ss = io::ReadStateSpaceFile(path);
      std::ostringstream o;
      o << "state-space model: " << path << "\n  " << ss.num_states()
        << " states:";
      for (const auto& x : ss.states)
        o << " " << x.name << " (" << x.unit << ")";
      o << "\n  " << ss.num_inputs() << " inputs:";
      for (const auto& u : ss.inputs)
        o << " " << u.name << " (" << u.unit << ")";
      o << "\n  modes:";
      for (const auto& m : AnalyzeModes(ss).modes)
        o << " " << DisplayName(m.kind) << " ("
          << FormatNumber("%.4g", m.characteristics.eigenvalue.real())
          << (m.characteristics.oscillatory
                  ? " +- " +
                        FormatNumber("%.4g",
                                     m.characteristics.eigenvalue.imag()) +
                        "j"
                  : "")
          << ")";
      return o.str() +
             "\nok: the state-space file reads\nnext: flightid modes "
             "--model=" +
             path + "\n";
    }
    case FileKind::kTable: {
      const io::ParameterTable t = io::ReadParameterTable(path);
      return "table: " + path + ", " + std::to_string(t.entries().size()) +
             " entries\nok: every value has a known unit\nnext: flightid "
             "modes --model=" +
             path +
             ", or flightid validate --estimates=DIR --reference=" + path +
             "\n";
    }
    case FileKind::kULog: {
      // The topics, multi ids, message sizes and data points; the fields
      // are read as channels "topic.field" (io::FlightLogFromULog).
      const io::ULogFile file = io::ReadULog(path);
      return "ulog: " + path + "\n" + io::FormatULogInfo(file) +
             "ok: the log reads (data: - {file: " + path +
             ", topics: {...}} in an experiment)\n";
    }
  }
  return "";
}

std::string CheckNextStep(const std::string& path, const InputError& error) {
  std::string where = error.file().empty() ? path : error.file();
  if (error.line() > 0) {
    where += " line " + std::to_string(error.line());
    if (error.column() > 0)
      where += ", column " + std::to_string(error.column());
  }
  return "next: edit " + where + " as the message says, then flightid check " +
         path + " again\n";
}

}  // namespace flightid
