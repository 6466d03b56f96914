#include "flightid/io/experiment_file.h"

#include <new>

#include "flightid/core/error.h"
#include "flightid/io/yaml_reader.h"

namespace flightid::io {

std::string ResolvePath(const std::string& base_file,
                        const std::string& relative) {
  if (relative.empty() || relative[0] == '/') return relative;
  const size_t slash = base_file.find_last_of('/');
  return slash == std::string::npos ? relative
                                    : base_file.substr(0, slash + 1) + relative;
}

namespace {

class ExperimentReader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  ExperimentSpec Read(const YAML::Node& root) const {
    if (root.IsNull()) throw InputError(path(), 0, 0, "empty experiment file");
    if (!root.IsMap())
      Fail(root,
           "an experiment file is a YAML mapping (model:, data:, channels:, "
           "fit:)");
    CheckKeys(root, {"model", "time", "data", "channels", "fit"},
              "the experiment file");
    ExperimentSpec e;
    e.path = path();
    if (!root["model"])
      throw InputError(path(), 1, 1,
                       "the experiment names no model (model: file.yaml)");
    e.model_file = ResolvePath(path(), Scalar(root["model"], "model"));
    if (root["time"]) e.time_column = Scalar(root["time"], "time");
    const YAML::Node data = root["data"];
    if (!data || !data.IsSequence() || data.size() == 0) {
      if (data) Fail(data, "data must be a list of {name:, file:, ...}");
      throw InputError(path(), 1, 1,
                       "the experiment has no data (data: - {file: log.csv})");
    }
    for (const auto& item : data) e.data.push_back(Data(item, e.data.size()));
    const YAML::Node channels = root["channels"];
    if (channels && !channels.IsMap())
      Fail(channels, "channels must map model names to columns");
    if (channels) {
      for (const auto& kv : channels)
        e.channels.push_back(Channel(kv.first, kv.second));
    }
    if (const YAML::Node fit = root["fit"]) e.fit = Fit(fit);
    return e;
  }

 private:
  DataSpec Data(const YAML::Node& item, size_t index) const {
    DataSpec d;
    d.line = item.Mark().line + 1;
    if (item.IsScalar()) {
      d.file = ResolvePath(path(), item.Scalar());
      d.name = "segment" + std::to_string(index + 1);
      return d;
    }
    if (!item.IsMap())
      Fail(item,
           "a data item is a file name or {name:, file:, window:, "
           "initial_state:}");
    CheckKeys(item, {"name", "file", "window", "initial_state"}, "a data item");
    if (!item["file"]) Fail(item, "a data item needs a file");
    d.file = ResolvePath(path(), Scalar(item["file"], "file"));
    d.name = item["name"] ? Scalar(item["name"], "name")
                          : "segment" + std::to_string(index + 1);
    if (const YAML::Node w = item["window"]) {
      if (!w.IsSequence() || w.size() != 2)
        Fail(w, "window must be [begin, end] in seconds");
      d.window_begin = Number(w[0], "window begin");
      d.window_end = Number(w[1], "window end");
      if (!(*d.window_begin < *d.window_end))
        Fail(w, "window begin must be before its end");
    }
    if (const YAML::Node x0 = item["initial_state"]) {
      if (!x0.IsMap())
        Fail(x0, "initial_state must map state names to values (SI)");
      for (const auto& kv : x0)
        d.initial_state[kv.first.as<std::string>()] =
            Number(kv.second, "initial state");
    }
    return d;
  }

  ChannelSpec Channel(const YAML::Node& key, const YAML::Node& value) const {
    ChannelSpec c;
    c.model_name = key.as<std::string>();
    c.line = key.Mark().line + 1;
    if (value.IsScalar()) {
      c.column = value.Scalar();
      return c;
    }
    if (!value.IsMap())
      Fail(value,
           "a channel is a column name or {column:, unit:, shift:, "
           "expression:}");
    CheckKeys(value, {"column", "expression", "unit", "shift"},
              "channel " + c.model_name);
    if (value["column"]) c.column = Scalar(value["column"], "column");
    if (value["expression"]) {
      c.expression = Scalar(value["expression"], "expression");
      c.expression_where = Where(value["expression"], 0);
    }
    if (c.column.empty() == c.expression.empty()) {
      Fail(key, "channel " + c.model_name +
                    " needs exactly one of column: or expression:");
    }
    if (value["unit"]) {
      c.unit_text = Scalar(value["unit"], "unit");
      c.to_si = ParseUnitAt(value["unit"], c.unit_text).to_si;
    }
    if (value["shift"]) c.shift = Number(value["shift"], "shift");
    return c;
  }

  // An enumerated option: its name must be one of the enum's.
  template <typename E>
  void Enum(const YAML::Node& fit, const char* key, E* value) const {
    if (!fit[key]) return;
    const std::string text = Scalar(fit[key], key);
    if (!FromString(text, value))
      Fail(fit[key], std::string(key) + " must be " + ValidNames(E{}));
  }

  FitOptions Fit(const YAML::Node& fit) const {
    FitOptions f;
    f.source_line = fit.Mark().line + 1;
    if (!fit.IsMap()) Fail(fit, "fit must be a mapping of options");
    CheckKeys(fit,
              {"method", "outputs", "initial_state", "noise", "biases",
               "interpolation", "max_iterations", "convergence", "resample_hz",
               "start_values", "robust_loss", "robust_scale", "f_in", "f_out",
               "multiple_shooting", "shooting_interval"},
              "fit");
    Enum(fit, "method", &f.method);
    for (const char* key : {"f_in", "f_out"}) {
      if (!fit[key]) continue;
      const double v = Number(fit[key], key);
      if (!(v > 0))
        Fail(fit[key], std::string(key) + " is a partial F threshold: > 0");
      (std::string(key) == "f_in" ? f.f_in : f.f_out) = v;
    }
    if (f.f_out > f.f_in)
      Fail(fit["f_out"] ? fit["f_out"] : fit,
           "f_out must not exceed f_in, or a term could enter and leave "
           "forever");
    f.outputs = StringList(fit["outputs"], "outputs");
    Enum(fit, "start_values", &f.start_values);
    if (fit["initial_state"] &&
        !FromString(Scalar(fit["initial_state"], "initial_state"),
                    &f.initial_state)) {
      Fail(fit["initial_state"], "initial_state must be " +
                                     ValidNames(InitialStateMode{}) +
                                     " (or give values per data item)");
    }
    if (const YAML::Node n = fit["noise"]) {
      if (n.IsScalar()) {
        if (n.Scalar() != "estimate")
          Fail(n, "noise must be 'estimate' or {output: variance, ...}");
      } else if (n.IsMap()) {
        f.estimate_noise = false;
        for (const auto& kv : n) {
          const double v = Number(kv.second, "noise variance");
          if (!(v > 0)) Fail(kv.second, "a noise variance must be positive");
          f.noise_variance[kv.first.as<std::string>()] = v;
        }
      } else {
        Fail(n, "noise must be 'estimate' or {output: variance, ...}");
      }
    }
    f.biases = StringList(fit["biases"], "biases");
    Enum(fit, "interpolation", &f.interpolation);
    if (fit["max_iterations"]) {
      const double v = Number(fit["max_iterations"], "max_iterations");
      if (!(v >= 1 && v <= 1e6 && v == static_cast<int>(v)))
        Fail(fit["max_iterations"],
             "max_iterations must be a positive integer");
      f.max_iterations = static_cast<int>(v);
    }
    if (fit["convergence"]) {
      f.convergence = Number(fit["convergence"], "convergence");
      if (!(f.convergence > 0 && f.convergence < 1))
        Fail(fit["convergence"], "convergence must be in (0, 1)");
    }
    Enum(fit, "robust_loss", &f.robust_loss);
    if (fit["robust_scale"]) {
      f.robust_scale = Number(fit["robust_scale"], "robust_scale");
      if (!(f.robust_scale > 0))
        Fail(fit["robust_scale"],
             "robust_scale must be positive (noise standard deviations)");
    }
    if (fit["resample_hz"]) {
      f.resample_hz = Number(fit["resample_hz"], "resample_hz");
      if (f.resample_hz < 0)
        Fail(fit["resample_hz"], "resample_hz must be positive (0 = off)");
    }
    Enum(fit, "multiple_shooting", &f.multiple_shooting);
    if (fit["shooting_interval"]) {
      f.shooting_interval_s =
          Number(fit["shooting_interval"], "shooting_interval");
      if (!(f.shooting_interval_s > 0))
        Fail(fit["shooting_interval"],
             "shooting_interval must be positive (s)");
    }
    std::string why;
    if (!f.IsValid(&why)) Fail(fit, why);
    return f;
  }
};

}  // namespace

ExperimentSpec ReadExperimentFile(const std::string& path,
                                  const ReadLimits& limits) {
  const YAML::Node root = YamlReader::Load(
      YamlReader::Slurp(path, "experiment file", limits), path);
  try {
    return ExperimentReader(path).Read(root);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0,
                     "not enough memory to read the experiment file");
  }
}

}  // namespace flightid::io
