#include "flightid/simulate/synthetic_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/models/compiled_model.h"
#include "flightid/models/unit_check.h"
#include "flightid/simulate/adaptive_simulation.h"
#include "flightid/simulate/gaussian_noise.h"
#include "flightid/simulate/model_simulation.h"
#include "flightid/simulate/turbulence.h"

namespace flightid {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

// The specific force an accelerometer at r from the c.g. senses, from the one
// at the c.g.: a + w' x r + w x (w x r), component `axis` (Klein & Morelli
// 2006, eq. 10.19), as model-file expression text.
std::string OffsetAccelerometer(const std::string& at_cg,
                                int axis,
                                const double r[3]) {
  const std::string x = "(" + Num(r[0]) + ")", y = "(" + Num(r[1]) + ")",
                    z = "(" + Num(r[2]) + ")";
  const char* terms[3] = {"-(q^2 + r^2)*X + (p*q - r_dot)*Y + (p*r + q_dot)*Z",
                          "(p*q + r_dot)*X - (p^2 + r^2)*Y + (q*r - p_dot)*Z",
                          "(p*r - q_dot)*X + (q*r + p_dot)*Y - (p^2 + q^2)*Z"};
  std::string e = terms[axis];
  std::string out;
  for (char c : e) {
    out += c == 'X' ? x : c == 'Y' ? y : c == 'Z' ? z : std::string(1, c);
  }
  return "(" + at_cg + ") + " + out;
}

// Adds an output for each offset accelerometer to the model; returns the
// output each channel records.
std::vector<std::string> AddAccelerometers(const ManeuverSpec& m,
                                           ModelDefinition* def) {
  std::vector<std::string> recorded;
  for (const SensorSpec& s : m.channels) {
    recorded.push_back(s.model_name);
    if (!s.offset) continue;
    const OutputDeclaration* at_cg = nullptr;
    for (const auto& o : def->outputs) {
      if (o.name == s.model_name) at_cg = &o;
    }
    if (at_cg == nullptr || at_cg->unit.dimension != dim::kAcceleration) {
      throw InputError(m.path, s.line, 1,
                       "channel " + s.model_name +
                           ": an accelerometer at an offset (at:) records a "
                           "model output in m/s^2, the specific force at the "
                           "c.g.");
    }
    for (const char* rate : {"p", "q", "r"}) {
      bool found = false;
      for (const auto& x : def->states) found = found || x.name == rate;
      if (!found)
        throw InputError(m.path, s.line, 1,
                         "channel " + s.model_name +
                             ": an accelerometer at an offset needs the body "
                             "rates as states p, q, r; " +
                             def->name + " has no state " + rate);
    }
    OutputDeclaration o = *at_cg;
    o.name = s.model_name + "@" + s.column;
    o.equation.target = o.name;
    o.equation.expression = OffsetAccelerometer(
        at_cg->equation.expression.empty() ? at_cg->name
                                           : at_cg->equation.expression,
        s.axis, s.position);
    def->outputs.push_back(o);
    recorded.back() = o.name;
  }
  return recorded;
}

}  // namespace

SyntheticLog GenerateSyntheticLog(const ManeuverSpec& m,
                                  unsigned long long seed,
                                  const ParameterSet* given,
                                  const std::string& given_source) {
  ModelDefinition def = io::ReadModelFile(m.model_file);
  RequireConsistentUnits(def);
  // The values flown: the model file's, then the truth table's, then the
  // given ones.
  ParameterSet values = ParameterSet::FromDeclarations(def.parameters);
  std::string truth_note = "the model file's parameter values";
  if (given) {
    int taken = 0;
    for (const Parameter& p : *given) {
      if (p.kind == ParameterKind::kModel && values.SetValue(p.name, p.value))
        ++taken;
    }
    truth_note = std::to_string(taken) + " values from " + given_source;
  } else if (!m.truth_table.empty()) {
    const io::ParameterTable table = io::ReadParameterTable(m.truth_table);
    int taken = 0;
    for (const auto& p : def.parameters) {
      if (const io::TableEntry* e = table.Find(p.name)) {
        if (e->unit.dimension != p.unit.dimension) {
          throw InputError(m.truth_table, e->line, 3,
                           p.name + " has unit '" + e->unit_text +
                               "' but the model declares '" + p.unit_text +
                               "'");
        }
        values.SetValue(p.name, e->value);
        ++taken;
      }
    }
    truth_note = std::to_string(taken) + " values from " + m.truth_table;
  }
  const std::vector<std::string> recorded = AddAccelerometers(m, &def);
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
  if (m.turbulent) {
    // Its own stream: turbulence on or off leaves the sensor noise alone.
    const Eigen::MatrixXd gusts =
        SimulateDryden(m.turbulence, dt, n, seed ^ 0x5851f42d4c957f2dULL);
    for (const auto& [component, name] : m.gust_inputs) {
      const int i = model.FindInput(name);
      if (i < 0) {
        std::vector<std::string> names;
        for (const auto& q : def.inputs) names.push_back(q.name);
        throw InputError(m.path, 0, 0,
                         "turbulence: '" + name + "' is not an input of " +
                             def.name + DidYouMean(name, names));
      }
      inputs.col(i) += gusts.col(component);
    }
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
  const std::vector<double> p = values.ModelValues();
  std::vector<int> outputs;
  for (int i = 0; i < model.num_outputs(); ++i) outputs.push_back(i);
  std::vector<double> y(static_cast<size_t>(n * model.num_outputs())),
      workspace;
  const int ny = model.num_outputs();
  std::vector<double> reached(x0.size());
  const int bad = m.adaptive
                      ? SimulateModelAdaptive(
                            model, inputs, dt, m.interpolation, p.data(),
                            x0.data(), outputs, m.tolerances, workspace,
                            [&](Eigen::Index k, const double* yk) {
                              std::copy(yk, yk + ny, y.data() + k * ny);
                            },
                            nullptr, reached.data())
                      : SimulateOutputs(model, inputs, dt, m.interpolation,
                                        p.data(), x0.data(), outputs, workspace,
                                        y.data(), reached.data());
  if (bad >= 0) {
    // Name the state that blew up: the first non-finite one, else (a step
    // size that collapsed, or an output) the largest.
    size_t worst = 0;
    for (size_t i = 0; i < reached.size(); ++i) {
      if (!std::isfinite(reached[i])) {
        worst = i;
        break;
      }
      if (std::abs(reached[i]) > std::abs(reached[worst])) worst = i;
    }
    const bool finite = std::isfinite(reached[worst]);
    throw NumericalError(
        "the simulation of " + def.name + " diverges at t = " + Num(bad * dt) +
        " s: " +
        (finite
             ? "the largest state, " + def.states[worst].name + ", is " +
                   Num(reached[worst]) + " " + def.states[worst].DisplayUnit() +
                   " (an output is not finite, or the adaptive step "
                   "collapsed)"
             : "state " + def.states[worst].name + " is not finite") +
        "; check the model's parameters and the input amplitudes");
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
  for (size_t c = 0; c < m.channels.size(); ++c) {
    const SensorSpec& s = m.channels[c];
    const int in = model.FindInput(recorded[c]),
              out = model.FindOutput(recorded[c]);
    if (in < 0 && out < 0) {
      throw InputError(m.path, 0, 0,
                       "channel '" + s.model_name +
                           "' is neither an input nor an output of " +
                           def.name);
    }
    columns.push_back({&s, in >= 0, in >= 0 ? in : out});
  }
  GaussianNoise noise(seed);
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
  SyntheticLog out;
  out.log.path = m.path + " (simulated, seed " + std::to_string(seed) + ")";
  out.log.columns.push_back("time_s");
  for (const auto& c : columns) out.log.columns.push_back(c.sensor->column);
  out.log.data.assign(out.log.columns.size(),
                      std::vector<double>(static_cast<size_t>(n)));
  out.log.line_of_row.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const size_t row = static_cast<size_t>(k);
    out.log.line_of_row[row] = k + 2;  // the header is line 1
    out.log.data[0][row] = k * dt;
    for (size_t col = 0; col < columns.size(); ++col) {
      const Column& c = columns[col];
      const SensorSpec& s = *c.sensor;
      const double si =
          s.delay > 0 ? delayed(c, k * dt - s.delay) : sample(c, k);
      double v = (1 + s.scale) * si / s.to_si + s.bias + s.noise * noise();
      if (s.resolution > 0) v = s.resolution * std::round(v / s.resolution);
      const bool dropped =
          s.dropout > 0 &&
          static_cast<double>(dropouts() >> 11) * 0x1.0p-53 < s.dropout;
      out.log.data[col + 1][row] =
          dropped ? std::numeric_limits<double>::quiet_NaN() : v;
    }
  }
  std::ostringstream truth;
  truth << "name,value,unit,note\n";
  truth << "# Truth of a synthetic flight: " << def.name << " flown by "
        << m.path << "\n";
  truth << "# parameters: " << truth_note << "; seed " << seed << "; " << n
        << " samples at " << Num(m.sample_rate) << " Hz\n";
  truth << "# " << m.Describe() << "\n";
  truth << "# regenerate: flightid simulate --maneuver=" << m.path
        << (m.aircraft_override.empty() ? ""
                                        : " --aircraft=" + m.aircraft_override)
        << (given ? " --parameters=" + given_source : std::string())
        << " --seed=" << seed << " --log=<log.csv>\n";
  for (const auto& s : m.channels) {
    truth << "# channel " << s.model_name << " -> " << s.column << " ["
          << (s.unit_text.empty() ? "SI" : s.unit_text) << "] noise sigma "
          << Num(s.noise) << ", bias " << Num(s.bias);
    if (s.scale != 0) truth << ", scale " << Num(s.scale);
    if (s.delay != 0) truth << ", delay " << Num(s.delay) << " s";
    if (s.resolution != 0) truth << ", resolution " << Num(s.resolution);
    if (s.dropout != 0) truth << ", dropout " << Num(s.dropout);
    if (s.offset)
      truth << ", accelerometer axis "
            << "xyz"[s.axis] << " at [" << Num(s.position[0]) << ", "
            << Num(s.position[1]) << ", " << Num(s.position[2]) << "] m";
    truth << "\n";
  }
  for (const auto& q : def.parameters) {
    truth << q.name << "," << Num(values[values.Find(q.name)].value) << ","
          << q.unit.dimension.SiUnit() << ",simulated truth\n";
  }
  out.truth = values;
  out.truth_table = truth.str();
  return out;
}

std::string SyntheticLogCsv(const SyntheticLog& s) {
  CsvWriter csv;
  for (const auto& c : s.log.columns) csv.Text(c);
  csv.EndRow();
  for (size_t row = 0; row < s.log.rows(); ++row) {
    csv.Number(s.log.data[0][row], "%.9g");
    for (size_t col = 1; col < s.log.columns.size(); ++col) {
      const double v = s.log.data[col][row];
      if (std::isnan(v)) {
        csv.Empty();
      } else {
        csv.Number(v, "%.9g");
      }
    }
    csv.EndRow();
  }
  return csv.Release();
}

}  // namespace flightid
