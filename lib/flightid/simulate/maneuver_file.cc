#include "flightid/simulate/maneuver_file.h"

#include "flightid/core/error.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/yaml_reader.h"

namespace flightid {

namespace {

class ManeuverReader : public io::YamlReader {
 public:
  using io::YamlReader::YamlReader;

  ManeuverSpec Read(const YAML::Node& root) const {
    if (root.IsNull()) throw InputError(path(), 0, 0, "empty maneuver file");
    if (!root.IsMap())
      Fail(root,
           "a maneuver file is a YAML mapping (model:, inputs:, channels:, "
           "...)");
    CheckKeys(root,
              {"model", "truth", "duration", "sample_rate", "initial_state",
               "inputs", "channels", "envelope"},
              "the maneuver file");
    ManeuverSpec m;
    m.path = path();
    if (!root["model"])
      throw InputError(path(), 1, 1,
                       "the maneuver names no model (model: file.yaml)");
    m.model_file = io::ResolvePath(path(), Scalar(root["model"], "model"));
    if (root["truth"])
      m.truth_table = io::ResolvePath(path(), Scalar(root["truth"], "truth"));
    if (root["duration"]) m.duration = Number(root["duration"], "duration");
    if (root["sample_rate"])
      m.sample_rate = Number(root["sample_rate"], "sample_rate");
    if (!(m.duration > 0))
      Fail(root["duration"], "duration must be positive (s)");
    if (!(m.sample_rate > 0))
      Fail(root["sample_rate"], "sample_rate must be positive (Hz)");
    if (const YAML::Node x0 = root["initial_state"]) {
      if (!x0.IsMap())
        Fail(x0, "initial_state maps state names to values (SI)");
      for (const auto& kv : x0)
        m.initial_state.push_back(
            {kv.first.as<std::string>(), Number(kv.second, "initial state")});
    }
    if (const YAML::Node env = root["envelope"]) {
      if (!env.IsMap())
        Fail(env, "envelope maps outputs to [lower, upper] (SI)");
      for (const auto& kv : env) {
        if (!kv.second.IsSequence() || kv.second.size() != 2)
          Fail(kv.second, "an envelope limit is [lower, upper] (SI)");
        EnvelopeLimit e;
        e.output = kv.first.as<std::string>();
        e.lower = Number(kv.second[0], "lower limit");
        e.upper = Number(kv.second[1], "upper limit");
        e.line = kv.first.Mark().line + 1;
        if (!(e.lower < e.upper))
          Fail(kv.second, "the lower limit must be below the upper one");
        m.envelope.push_back(e);
      }
    }
    if (const YAML::Node in = root["inputs"]) {
      if (!in.IsMap()) Fail(in, "inputs maps model inputs to signals");
      for (const auto& kv : in)
        m.inputs.push_back({kv.first.as<std::string>(), Signal(kv.second)});
    }
    const YAML::Node ch = root["channels"];
    if (!ch || !ch.IsMap())
      throw InputError(
          path(), 1, 1,
          "the maneuver records no channels (channels: name: {...})");
    for (const auto& kv : ch) {
      SensorSpec s;
      s.model_name = kv.first.as<std::string>();
      s.column = s.model_name;
      if (kv.second.IsMap()) {
        CheckKeys(kv.second,
                  {"column", "unit", "noise", "bias", "scale", "delay",
                   "resolution", "dropout"},
                  "channel " + s.model_name);
        if (kv.second["column"])
          s.column = Scalar(kv.second["column"], "column");
        if (kv.second["unit"]) {
          s.unit_text = Scalar(kv.second["unit"], "unit");
          s.to_si = ParseUnitAt(kv.second["unit"], s.unit_text).to_si;
        }
        if (kv.second["noise"]) s.noise = Number(kv.second["noise"], "noise");
        if (kv.second["bias"]) s.bias = Number(kv.second["bias"], "bias");
        if (s.noise < 0)
          Fail(kv.second["noise"],
               "noise is a standard deviation: it cannot be negative");
        if (kv.second["scale"]) s.scale = Number(kv.second["scale"], "scale");
        if (kv.second["delay"]) {
          s.delay = Number(kv.second["delay"], "delay");
          if (s.delay < 0)
            Fail(kv.second["delay"], "delay is a lag in seconds: not negative");
        }
        if (kv.second["resolution"]) {
          s.resolution = Number(kv.second["resolution"], "resolution");
          if (s.resolution < 0)
            Fail(kv.second["resolution"],
                 "resolution is a quantization step: not negative");
        }
        if (kv.second["dropout"]) {
          s.dropout = Number(kv.second["dropout"], "dropout");
          if (!(s.dropout >= 0 && s.dropout < 1))
            Fail(kv.second["dropout"],
                 "dropout is a probability per sample, in [0, 1)");
        }
      } else if (!kv.second.IsNull()) {
        s.column = Scalar(kv.second, "column");
      }
      m.channels.push_back(s);
    }
    return m;
  }

 private:
  SignalSpec Signal(const YAML::Node& n) const {
    if (!n.IsMap())
      Fail(n,
           "a signal is {signal: 3211, start:, time_unit:, amplitude:, unit:}");
    CheckKeys(n,
              {"signal", "start", "time_unit", "amplitude", "unit", "f0", "f1",
               "duration", "harmonic_offset", "harmonic_stride"},
              "a signal");
    SignalSpec s;
    if (n["signal"]) s.kind = Scalar(n["signal"], "signal");
    double to_si = 1.0;
    if (n["unit"])
      to_si = ParseUnitAt(n["unit"], Scalar(n["unit"], "unit")).to_si;
    if (n["start"]) s.start = Number(n["start"], "start");
    if (n["time_unit"]) s.time_unit = Number(n["time_unit"], "time_unit");
    if (n["amplitude"])
      s.amplitude = Number(n["amplitude"], "amplitude") * to_si;
    if (n["f0"]) s.f0 = Number(n["f0"], "f0");
    if (n["f1"]) s.f1 = Number(n["f1"], "f1");
    if (n["duration"]) s.duration = Number(n["duration"], "duration");
    if (n["harmonic_offset"])
      s.harmonic_offset =
          static_cast<int>(Number(n["harmonic_offset"], "harmonic_offset"));
    if (n["harmonic_stride"])
      s.harmonic_stride =
          static_cast<int>(Number(n["harmonic_stride"], "harmonic_stride"));
    std::string why;
    if (!s.Check(&why)) Fail(n, why);
    return s;
  }
};

}  // namespace

ManeuverSpec ReadManeuverFile(const std::string& path) {
  const YAML::Node root =
      io::YamlReader::Load(io::YamlReader::Slurp(path, "maneuver file"), path);
  try {
    return ManeuverReader(path).Read(root);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
}

}  // namespace flightid
