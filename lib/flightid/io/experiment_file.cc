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
    CheckKeys(root, {"model", "time", "data", "channels", "fit", "parameters"},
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
    if (const YAML::Node p = root["parameters"]) e.parameters = Parameters(p);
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
    CheckKeys(item,
              {"name", "file", "files", "window", "initial_state", "topics",
               "resample_hz"},
              "a data item");
    if (!item["file"] == !item["files"])
      Fail(item,
           "a data item needs a file (file: log.csv) or recordings to "
           "concatenate (files: [a.csv, b.csv]), not both");
    if (item["file"]) {
      d.file = ResolvePath(path(), Scalar(item["file"], "file"));
    } else {
      const std::vector<std::string> files = StringList(item["files"], "files");
      if (files.empty()) Fail(item["files"], "files: lists no file");
      d.file = ResolvePath(path(), files.front());
      for (size_t i = 1; i < files.size(); ++i)
        d.more_files.push_back(ResolvePath(path(), files[i]));
    }
    if (const YAML::Node topics = item["topics"]) Topics(topics, &d);
    if (const YAML::Node r = item["resample_hz"]) {
      d.resample_hz = Number(r, "resample_hz");
      if (!(d.resample_hz > 0)) Fail(r, "resample_hz must be positive (Hz)");
      if (d.topics.empty())
        Fail(r,
             "resample_hz: in a data item puts the topics of a ULog on one "
             "clock (topics:); for a CSV log use fit: resample_hz:");
    }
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
    if (const YAML::Node shift = value["shift"]) Shift(shift, &c);
    return c;
  }

  // shift: seconds, or `estimate`, or {start: s, bounds: [lo, hi]} (an
  // estimated shift).
  void Shift(const YAML::Node& shift, ChannelSpec* c) const {
    if (shift.IsScalar() && shift.Scalar() == "estimate") {
      c->estimate_shift = true;
    } else if (shift.IsMap()) {
      CheckKeys(shift, {"start", "bounds"}, "shift of " + c->model_name);
      c->estimate_shift = true;
      if (shift["start"]) c->shift = Number(shift["start"], "shift start");
      if (const YAML::Node b = shift["bounds"]) {
        if (!b.IsSequence() || b.size() != 2)
          Fail(b, "shift bounds are [lower, upper] in seconds");
        c->shift_lower = Number(b[0], "lower shift bound");
        c->shift_upper = Number(b[1], "upper shift bound");
        if (!(c->shift_lower < c->shift_upper))
          Fail(b, "the lower shift bound must be below the upper one");
      }
      if (!(c->shift >= c->shift_lower && c->shift <= c->shift_upper))
        Fail(shift, "the shift start is outside its bounds");
    } else {
      c->shift = Number(shift, "shift (s, or 'estimate')");
    }
  }

  // topics: {topic: [field, ...] | all, "topic@1": [...]}
  void Topics(const YAML::Node& topics, DataSpec* d) const {
    if (!topics.IsMap() || topics.size() == 0)
      Fail(topics,
           "topics must map ULog topics to their fields, e.g. topics: "
           "{vehicle_attitude: [phi, theta, psi], sensor_combined: "
           "[gyro_rad[0]]} (or a topic to 'all')");
    for (const auto& kv : topics) {
      const std::string topic = Scalar(kv.first, "topic");
      std::vector<std::string> fields;
      if (kv.second.IsScalar() && kv.second.Scalar() == "all") {
        // every field of the topic
      } else {
        if (!kv.second.IsSequence() || kv.second.size() == 0)
          Fail(kv.second, "topic " + topic +
                              ": list its fields ([q[0], q[1]]) or write all");
        fields = StringList(kv.second, "fields of " + topic);
      }
      d->topics.emplace_back(topic, std::move(fields));
    }
  }

  // parameters: {name: value | {value:, free:, bounds:}}: changes to the
  // model's parameters for this experiment.
  std::vector<ParameterOverride> Parameters(const YAML::Node& node) const {
    if (!node.IsMap())
      Fail(node,
           "parameters must map model parameters to a value or {value:, "
           "free:, bounds:}");
    std::vector<ParameterOverride> out;
    for (const auto& kv : node) {
      ParameterOverride o;
      o.name = Scalar(kv.first, "parameter name");
      o.line = kv.first.Mark().line + 1;
      const YAML::Node v = kv.second;
      if (v.IsScalar()) {
        o.value = Number(v, "value of " + o.name);
      } else if (v.IsMap()) {
        CheckKeys(v, {"value", "free", "bounds"}, "parameter " + o.name);
        if (v["value"]) o.value = Number(v["value"], "value of " + o.name);
        if (const YAML::Node f = v["free"]) {
          const std::string text = Scalar(f, "free");
          if (text != "true" && text != "false")
            Fail(f, "free must be true or false");
          o.free = text == "true";
        }
        if (const YAML::Node b = v["bounds"]) {
          if (!b.IsSequence() || b.size() != 2)
            Fail(b, "bounds are [lower, upper] (SI)");
          o.lower = Number(b[0], "lower bound");
          o.upper = Number(b[1], "upper bound");
          if (!(*o.lower < *o.upper))
            Fail(b, "the lower bound must be below the upper one");
        }
      } else {
        Fail(v,
             "parameter " + o.name + ": a value or {value:, free:, bounds:}");
      }
      out.push_back(std::move(o));
    }
    return out;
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
               "multiple_shooting", "shooting_interval", "cross_check",
               // frequency-domain analysis
               "band", "frequency_spacing",
               // filter error
               "process_noise", "process_noise_fixed"},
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
    if (const YAML::Node n = fit["cross_check"]) {
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, f.cross_check))
        Fail(n, "cross_check must be true or false");
    }
    // Frequency-domain analysis: the band in Hz and the spacing of the
    // analysis frequencies (flightid/core/fit_options.h).
    if (const YAML::Node b = fit["band"]) {
      if (!b.IsSequence() || b.size() != 2)
        Fail(b, "band must be [f0, f1] in Hz");
      f.band_min_hz = Number(b[0], "band f0");
      f.band_max_hz = Number(b[1], "band f1");
      if (!(f.band_min_hz >= 0)) Fail(b[0], "band f0 must be >= 0 Hz");
      if (!(f.band_max_hz > f.band_min_hz))
        Fail(b[1], "band f1 must be above f0 (Hz)");
    }
    if (const YAML::Node d = fit["frequency_spacing"]) {
      f.frequency_spacing_hz = Number(d, "frequency_spacing");
      if (!(f.frequency_spacing_hz >= 0))
        Fail(d,
             "frequency_spacing must be positive (Hz; 0 = the record "
             "resolution)");
    }
    if (IsFrequencyDomain(f.method) && !f.has_band())
      Fail(fit["method"], "method " + ToString(f.method) +
                              " needs the frequency band: band: [f0, f1] (Hz)");
    ProcessNoise(fit, &f);
    std::string why;
    if (!f.IsValid(&why)) Fail(fit, why);
    return f;
  }

  // Filter error: `process_noise: [q, alpha]` (the states, default starts) or
  // `process_noise: {q: 0.01, alpha: 0.001}` (start values, (state
  // unit)/sqrt(s)); `process_noise_fixed: true` keeps them. The names are
  // checked against the model's states when the experiment is fitted.
  void ProcessNoise(const YAML::Node& fit, FitOptions* f) const {
    const YAML::Node n = fit["process_noise"];
    if (n) {
      f->process_noise_line = n.Mark().line + 1;
      if (n.IsSequence()) {
        f->process_noise = StringList(n, "process_noise");
      } else if (n.IsMap()) {
        for (const auto& kv : n) {
          const std::string name = kv.first.as<std::string>();
          const double v = Number(kv.second, "process noise");
          if (!(v >= 0))
            Fail(kv.second,
                 "a process-noise value is >= 0 ((state unit)/sqrt(s))");
          f->process_noise.push_back(name);
          f->process_noise_start[name] = v;
        }
      } else {
        Fail(n,
             "process_noise must be a list of states or {state: start "
             "value, ...}");
      }
      for (size_t a = 0; a < f->process_noise.size(); ++a) {
        for (size_t b = a + 1; b < f->process_noise.size(); ++b) {
          if (f->process_noise[a] == f->process_noise[b])
            Fail(n, "process_noise names '" + f->process_noise[a] + "' twice");
        }
      }
    }
    if (const YAML::Node fixed = fit["process_noise_fixed"]) {
      const std::string text = Scalar(fixed, "process_noise_fixed");
      if (text != "true" && text != "false")
        Fail(fixed, "process_noise_fixed must be true or false");
      f->process_noise_fixed = text == "true";
    }
    if ((n || fit["process_noise_fixed"]) &&
        f->method != FitMethod::kFilterError)
      Fail(n ? n : fit["process_noise_fixed"],
           "process_noise is an option of method filter_error (method: "
           "filter_error)");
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
