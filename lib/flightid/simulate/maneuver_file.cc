#include "flightid/simulate/maneuver_file.h"

#include <cmath>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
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
    CheckKeys(
        root,
        {"model", "truth", "duration", "sample_rate", "initial_state", "inputs",
         "channels", "envelope", "integrator", "turbulence", "interpolation"},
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
    // Refused before anything is sampled: the limit of `flightid design`
    // (pipeline/design_pipeline.cc), 10^7 samples (55 h at 50 Hz).
    constexpr double kMaxSamples = 1e7;
    const double samples = std::floor(m.duration * m.sample_rate + 1e-9) + 1;
    if (!(samples <= kMaxSamples)) {
      Fail(root["duration"] ? root["duration"] : root["sample_rate"],
           FormatNumber("%.3g", samples) + " samples (" +
               FormatNumber("%.6g", m.duration) + " s at " +
               FormatNumber("%.6g", m.sample_rate) +
               " Hz) are over the limit of 1e+07: shorten the duration or "
               "lower the sample_rate");
    }
    sample_rate_ = m.sample_rate;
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
    if (const YAML::Node in = root["interpolation"]) {
      const std::string how = Scalar(in, "interpolation");
      if (how == "zoh") {
        m.interpolation = InputInterpolation::kZeroOrderHold;
      } else if (how != "linear") {
        Fail(in,
             "interpolation is linear (between samples) or zoh (each "
             "sample held to the next)");
      }
    }
    if (const YAML::Node in = root["integrator"]) Integrator(in, &m);
    if (const YAML::Node t = root["turbulence"]) Turbulence(t, &m);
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
      s.line = kv.first.Mark().line + 1;
      s.column = s.model_name;
      if (kv.second.IsMap()) {
        CheckKeys(kv.second,
                  {"column", "unit", "noise", "bias", "scale", "delay",
                   "resolution", "dropout", "at", "axis"},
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
        if (const YAML::Node at = kv.second["at"]) {
          if (!at.IsSequence() || at.size() != 3)
            Fail(at,
                 "at is the accelerometer's position from the c.g., "
                 "[x, y, z] in m (body axes)");
          s.offset = true;
          for (int i = 0; i < 3; ++i)
            s.position[i] = Number(at[static_cast<size_t>(i)], "position");
          const std::string axis = kv.second["axis"]
                                       ? Scalar(kv.second["axis"], "axis")
                                       : std::string(1, s.model_name.back());
          if (axis != "x" && axis != "y" && axis != "z")
            Fail(kv.second["axis"] ? kv.second["axis"] : at,
                 "the accelerometer's axis is x, y or z (axis: x)");
          s.axis = axis[0] - 'x';
        } else if (kv.second["axis"]) {
          Fail(kv.second["axis"], "axis goes with at: [x, y, z] (m)");
        }
      } else if (!kv.second.IsNull()) {
        s.column = Scalar(kv.second, "column");
      }
      m.channels.push_back(s);
    }
    return m;
  }

 private:
  void Integrator(const YAML::Node& n, ManeuverSpec* m) const {
    std::string method;
    if (n.IsMap()) {
      CheckKeys(n, {"method", "relative_tolerance", "absolute_tolerance"},
                "the integrator");
      if (n["method"]) method = Scalar(n["method"], "method");
      auto tolerance = [&](const char* key, double* value) {
        if (!n[key]) return;
        *value = Number(n[key], key);
        if (!(*value > 0)) Fail(n[key], std::string(key) + " must be positive");
      };
      tolerance("relative_tolerance", &m->tolerances.relative_tolerance);
      tolerance("absolute_tolerance", &m->tolerances.absolute_tolerance);
    } else {
      method = Scalar(n, "integrator");
    }
    if (method == "rk45") {
      m->adaptive = true;
    } else if (method != "rk4") {
      Fail(n, "integrator: '" + method +
                  "' is not one: use rk4 (fixed step 1/sample_rate) or rk45 "
                  "(adaptive Dormand-Prince)");
    }
  }

  void Turbulence(const YAML::Node& n, ManeuverSpec* m) const {
    if (!n.IsMap())
      Fail(n,
           "turbulence is {intensity:, altitude:, airspeed:, span:, inputs:} "
           "or {sigma:, length:, airspeed:, inputs:}");
    CheckKeys(n,
              {"intensity", "altitude", "airspeed", "span", "sigma", "sigma_u",
               "sigma_v", "sigma_w", "length", "length_u", "length_v",
               "length_w", "inputs"},
              "turbulence");
    if (!n["airspeed"])
      Fail(n, "turbulence needs the mean airspeed (airspeed: m/s)");
    const double airspeed = Number(n["airspeed"], "airspeed");
    const double span = n["span"] ? Number(n["span"], "span") : 0.0;
    DrydenTurbulence& t = m->turbulence;
    if (n["intensity"]) {
      if (!n["altitude"])
        Fail(n["intensity"],
             "an intensity needs the altitude above ground (altitude: m)");
      try {
        t = DrydenLowAltitude(Scalar(n["intensity"], "intensity"),
                              Number(n["altitude"], "altitude"), airspeed,
                              span);
      } catch (const InputError& e) {
        Fail(n["intensity"], e.what());
      }
    } else {
      if (!n["sigma"] && !n["sigma_w"])
        Fail(n, "turbulence needs intensity and altitude, or sigma (m/s)");
      t.airspeed = airspeed;
      t.span = span;
      auto pick = [&](const char* key, const char* fallback) {
        if (n[key]) return Number(n[key], key);
        if (n[fallback]) return Number(n[fallback], fallback);
        Fail(n, std::string("turbulence needs ") + key + " or " + fallback);
      };
      t.sigma_u = pick("sigma_u", "sigma");
      t.sigma_v = pick("sigma_v", "sigma");
      t.sigma_w = pick("sigma_w", "sigma");
      t.length_u = pick("length_u", "length");
      t.length_v = pick("length_v", "length");
      t.length_w = pick("length_w", "length");
    }
    if (const std::string why = t.Problem(); !why.empty()) Fail(n, why);
    const YAML::Node in = n["inputs"];
    if (!in || !in.IsMap())
      Fail(n,
           "turbulence.inputs maps gust components (u v w p q r) to model "
           "inputs, e.g. {u: ug, v: vg, w: wg}");
    static const char* kComponents[] = {"u", "v", "w", "p", "q", "r"};
    for (const auto& kv : in) {
      const std::string c = kv.first.as<std::string>();
      int index = -1;
      for (int i = 0; i < 6; ++i) {
        if (c == kComponents[i]) index = i;
      }
      if (index < 0)
        Fail(kv.first, "'" + c + "' is not a gust component: u v w p q r");
      if (index >= 3 && !(span > 0))
        Fail(kv.first, "the rotary gust " + c + " needs the span (span: m)");
      m->gust_inputs.push_back({index, Scalar(kv.second, "model input")});
    }
    m->turbulent = true;
  }

  SignalSpec Signal(const YAML::Node& n) const {
    if (!n.IsMap())
      Fail(n,
           "a signal is {signal: 3211, start:, time_unit:, amplitude:, unit:}");
    CheckKeys(n,
              {"signal", "start", "time_unit", "natural_frequency", "amplitude",
               "limit", "offset", "unit", "f0", "f1", "duration",
               "harmonic_offset", "harmonic_stride", "phases"},
              "a signal");
    SignalSpec s;
    if (n["signal"]) s.kind = Scalar(n["signal"], "signal");
    double to_si = 1.0;
    if (n["unit"]) {
      s.unit = Scalar(n["unit"], "unit");
      to_si = ParseUnitAt(n["unit"], s.unit).to_si;
      s.to_si = to_si;
    }
    if (n["start"]) s.start = Number(n["start"], "start");
    if (n["time_unit"]) s.time_unit = Number(n["time_unit"], "time_unit");
    if (const YAML::Node wn = n["natural_frequency"]) {
      // The mode to excite (rad/s) sets the 3-2-1-1 time unit.
      if (n["time_unit"])
        Fail(wn, "give time_unit or natural_frequency, not both");
      const double value = Number(wn, "natural_frequency");
      if (!(value > 0)) Fail(wn, "natural_frequency must be positive (rad/s)");
      s.time_unit = TimeUnitFor3211(value);
    }
    if (n["amplitude"] && n["limit"])
      Fail(n["limit"],
           "give amplitude or limit (the peak the signal may reach), not "
           "both");
    if (n["amplitude"])
      s.amplitude = Number(n["amplitude"], "amplitude") * to_si;
    if (n["offset"]) s.offset = Number(n["offset"], "offset") * to_si;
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
    if (const YAML::Node ph = n["phases"]) {
      if (s.kind != "multisine") Fail(ph, "phases are for a multisine");
      const std::string kind = ph.IsScalar() ? ph.as<std::string>() : "";
      if (kind == "minimized") {
        s.phases = MinimizePeakFactor(s, 1.0 / sample_rate_);
      } else if (ph.IsSequence()) {
        for (const auto& v : ph) s.phases.push_back(Number(v, "phase"));
        if (!s.Check(&why)) Fail(ph, why);
      } else if (kind != "schroeder") {
        Fail(ph,
             "phases is schroeder, minimized (relative peak factor) or a "
             "list in rad");
      }
    }
    if (const YAML::Node limit = n["limit"]) {
      // Scale the signal so its largest excursion reaches the limit.
      const double peak = Number(limit, "limit") * to_si;
      if (!(peak > 0)) Fail(limit, "limit must be positive");
      s.amplitude = AmplitudeForPeak(s, peak, 0.1 / sample_rate_);
    }
    return s;
  }

 private:
  mutable double sample_rate_ = 50.0;  // for phases and limits
};

}  // namespace

std::string ManeuverSpec::Describe() const {
  std::string text =
      std::string(interpolation == InputInterpolation::kLinear
                      ? "inputs linear between samples; "
                      : "inputs held from sample to sample (zoh); ") +
      (adaptive ? "integrator rk45 (relative tolerance " +
                      FormatNumber("%.3g", tolerances.relative_tolerance) +
                      ", absolute " +
                      FormatNumber("%.3g", tolerances.absolute_tolerance) + ")"
                : "integrator rk4 (fixed step " +
                      FormatNumber("%.6g", 1.0 / sample_rate) + " s)");
  if (turbulent) {
    const DrydenTurbulence& t = turbulence;
    text += "; Dryden turbulence (MIL-F-8785C) at V " +
            FormatNumber("%.6g", t.airspeed) + " m/s: sigma u/v/w " +
            FormatNumber("%.4g", t.sigma_u) + "/" +
            FormatNumber("%.4g", t.sigma_v) + "/" +
            FormatNumber("%.4g", t.sigma_w) + " m/s, L u/v/w " +
            FormatNumber("%.5g", t.length_u) + "/" +
            FormatNumber("%.5g", t.length_v) + "/" +
            FormatNumber("%.5g", t.length_w) + " m, span " +
            FormatNumber("%.4g", t.span) + " m";
  }
  return text;
}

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
