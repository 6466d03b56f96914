#include "flightid/simulate/synthetic_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/models/compiled_model.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

namespace {

// Box-Muller on a std::mt19937_64 stream: N(0, 1) samples defined by the
// standard alone.
class Gaussian {
 public:
  explicit Gaussian(unsigned long long seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

}  // namespace

SyntheticLog GenerateSyntheticLog(const ManeuverSpec& m,
                                  unsigned long long seed) {
  ModelDefinition def = io::ReadModelFile(m.model_file);
  std::string truth_note = "the model file's parameter values";
  if (!m.truth_table.empty()) {
    const io::ParameterTable table = io::ReadParameterTable(m.truth_table);
    int taken = 0;
    for (auto& p : def.parameters) {
      if (const io::TableEntry* e = table.Find(p.name)) {
        if (e->unit.dimension != p.unit.dimension) {
          throw InputError(m.truth_table, e->line, 3,
                           p.name + " has unit '" + e->unit_text +
                               "' but the model declares '" + p.unit_text +
                               "'");
        }
        p.value = e->value;
        ++taken;
      }
    }
    truth_note = std::to_string(taken) + " values from " + m.truth_table;
  }
  const CompiledModel model(def);
  const double dt = 1.0 / m.sample_rate;
  const int n =
      static_cast<int>(std::floor(m.duration * m.sample_rate + 1e-9)) + 1;
  Eigen::MatrixXd inputs = Eigen::MatrixXd::Zero(n, model.num_inputs());
  for (const auto& [name, signal] : m.inputs) {
    const int i = model.FindInput(name);
    if (i < 0)
      throw InputError(
          m.path, 0, 0,
          "input '" + name + "' is not an input of the model " + def.name);
    for (int k = 0; k < n; ++k) inputs(k, i) = SignalValue(signal, k * dt);
  }
  std::vector<double> x0(static_cast<size_t>(model.num_states()), 0.0);
  for (const auto& [name, value] : m.initial_state) {
    const int i = model.FindState(name);
    if (i < 0)
      throw InputError(m.path, 0, 0,
                       "initial_state: '" + name +
                           "' is not a state of the model " + def.name);
    x0[static_cast<size_t>(i)] = value;
  }
  std::vector<double> p;
  for (const auto& q : def.parameters) p.push_back(q.value);
  std::vector<int> outputs;
  for (int i = 0; i < model.num_outputs(); ++i) outputs.push_back(i);
  std::vector<double> y(static_cast<size_t>(n * model.num_outputs())),
      workspace;
  const int bad =
      SimulateOutputs(model, inputs, dt, InputInterpolation::kLinear, p.data(),
                      x0.data(), outputs, workspace, y.data());
  if (bad >= 0) {
    throw NumericalError(
        "the simulation of " + def.name +
        " diverges (non-finite state) at t = " + Num(bad * dt) +
        " s: check the model's parameters and the input amplitudes");
  }
  // The envelope: the first sample where an output leaves its limits.
  for (const EnvelopeLimit& e : m.envelope) {
    const int j = model.FindOutput(e.output);
    if (j < 0) {
      std::vector<std::string> names;
      for (const auto& o : def.outputs) names.push_back(o.name);
      throw InputError(m.path, e.line, 1,
                       "envelope: '" + e.output + "' is not an output of " +
                           def.name + DidYouMean(e.output, names));
    }
    for (int k = 0; k < n; ++k) {
      const double v = y[static_cast<size_t>(k * model.num_outputs() + j)];
      if (v < e.lower || v > e.upper) {
        throw NumericalError(
            m.path + ":" + std::to_string(e.line) + ": the simulation leaves " +
            "the envelope at t = " + Num(k * dt) + " s: " + e.output + " = " +
            Num(v) + (v < e.lower ? " < " : " > ") +
            Num(v < e.lower ? e.lower : e.upper) +
            " (SI): reduce the input amplitudes or check the model");
      }
    }
  }
  // Each recorded channel: a model input or output, in its unit, plus bias and
  // noise.
  struct Column {
    const SensorSpec* sensor;
    bool is_input;
    int index;
  };
  std::vector<Column> columns;
  for (const auto& s : m.channels) {
    const int in = model.FindInput(s.model_name),
              out = model.FindOutput(s.model_name);
    if (in < 0 && out < 0) {
      throw InputError(m.path, 0, 0,
                       "channel '" + s.model_name +
                           "' is neither an input nor an output of " +
                           def.name);
    }
    columns.push_back({&s, in >= 0, in >= 0 ? in : out});
  }
  Gaussian noise(seed);
  // Dropouts draw from their own stream, so switching them on leaves the
  // noise of every other sample as it was.
  std::mt19937_64 dropouts(seed ^ 0x9e3779b97f4a7c15ULL);
  auto sample = [&](const Column& c, int k) {
    return c.is_input
               ? inputs(k, c.index)
               : y[static_cast<size_t>(k * model.num_outputs() + c.index)];
  };
  // The truth at t (linear between samples; the first value before t = 0).
  auto delayed = [&](const Column& c, double t) {
    if (t <= 0) return sample(c, 0);
    const int k = std::min(static_cast<int>(t / dt), n - 1);
    if (k + 1 >= n) return sample(c, n - 1);
    const double f = t / dt - k;
    return (1 - f) * sample(c, k) + f * sample(c, k + 1);
  };
  std::ostringstream csv;
  csv << "time_s";
  for (const auto& c : columns) csv << "," << c.sensor->column;
  csv << "\n";
  for (int k = 0; k < n; ++k) {
    csv << Num(k * dt);
    for (const auto& c : columns) {
      const SensorSpec& s = *c.sensor;
      const double si =
          s.delay > 0 ? delayed(c, k * dt - s.delay) : sample(c, k);
      double v = (1 + s.scale) * si / s.to_si + s.bias + s.noise * noise();
      if (s.resolution > 0) v = s.resolution * std::round(v / s.resolution);
      const bool dropped =
          s.dropout > 0 &&
          static_cast<double>(dropouts() >> 11) * 0x1.0p-53 < s.dropout;
      csv << ",";
      if (!dropped) csv << Num(v);
    }
    csv << "\n";
  }
  std::ostringstream truth;
  truth << "name,value,unit,note\n";
  truth << "# Truth of a synthetic flight: " << def.name << " flown by "
        << m.path << "\n";
  truth << "# parameters: " << truth_note << "; seed " << seed << "; " << n
        << " samples at " << Num(m.sample_rate) << " Hz\n";
  truth << "# regenerate: flightid simulate --maneuver=" << m.path
        << " --seed=" << seed << " --log=<log.csv>\n";
  for (const auto& s : m.channels) {
    truth << "# channel " << s.model_name << " -> " << s.column << " ["
          << (s.unit_text.empty() ? "SI" : s.unit_text) << "] noise sigma "
          << Num(s.noise) << ", bias " << Num(s.bias);
    if (s.scale != 0) truth << ", scale " << Num(s.scale);
    if (s.delay != 0) truth << ", delay " << Num(s.delay) << " s";
    if (s.resolution != 0) truth << ", resolution " << Num(s.resolution);
    if (s.dropout != 0) truth << ", dropout " << Num(s.dropout);
    truth << "\n";
  }
  for (const auto& q : def.parameters) {
    truth << q.name << "," << Num(q.value) << "," << q.unit.dimension.SiUnit()
          << ",simulated truth\n";
  }
  return {csv.str(), truth.str(), n};
}

}  // namespace flightid
