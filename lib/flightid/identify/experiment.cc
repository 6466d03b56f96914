#include "flightid/identify/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/flight_log.h"
#include "flightid/io/model_file.h"

namespace flightid {

namespace {

// No aircraft signal in SI exceeds this; a larger value is a recorder fault or
// a unit error, and would overflow the noise covariance.
constexpr double kAbsurdMagnitude = 1e100;

// Value of a sampled signal at time t (linear, held at the ends).
double Interpolate(const std::vector<double>& t,
                   const std::vector<double>& v,
                   double at) {
  if (at <= t.front()) return v.front();
  if (at >= t.back()) return v.back();
  const size_t k =
      static_cast<size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin());
  const double f = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return v[k - 1] + f * (v[k] - v[k - 1]);
}

std::string Rows(const std::vector<int>& lines) {
  std::string s;
  for (size_t i = 0; i < lines.size() && i < 5; ++i)
    s += (i ? ", " : "") + std::to_string(lines[i]);
  if (lines.size() > 5)
    s += ", ... (" + std::to_string(lines.size()) + " in all)";
  return s;
}

// The channels of one log, mapped to model names, in SI.
class ChannelResolver {
 public:
  ChannelResolver(const ExperimentSpec& spec, const io::FlightLog& log)
      : spec_(spec), log_(log) {}

  const ChannelSpec* Spec(const std::string& model_name) const {
    return spec_.Channel(model_name);
  }

  // The raw (unshifted, SI) samples of a model name; nullopt when not mapped
  // and no column has that name.
  std::vector<double> Raw(const std::string& model_name) const {
    const ChannelSpec* c = Spec(model_name);
    if (!c) {
      const int col = log_.Find(model_name);
      if (col < 0) {
        throw InputError(spec_.path, 0, 0,
                         "model name '" + model_name +
                             "' has no channel: map it under channels: "
                             "(no column of " +
                             log_.path + " has that name" +
                             DidYouMean(model_name, log_.columns) + ")");
      }
      return log_.data[static_cast<size_t>(col)];
    }
    std::vector<double> v;
    if (!c->column.empty()) {
      const int col = log_.Find(c->column);
      if (col < 0) {
        throw InputError(spec_.path, c->line, 0,
                         "channel " + c->model_name + ": no column '" +
                             c->column + "' in " + log_.path +
                             DidYouMean(c->column, log_.columns));
      }
      v = log_.data[static_cast<size_t>(col)];
    } else {
      TapeBuilder builder(static_cast<int>(log_.columns.size()));
      const int out = builder.Compile(
          c->expression, c->expression_where,
          [&](const std::string& name) { return log_.Find(name); },
          log_.columns);
      const Tape tape = builder.Finish();
      std::vector<double> slots(static_cast<size_t>(tape.num_slots));
      LoadConstants(tape, slots.data());
      v.resize(log_.rows());
      for (size_t r = 0; r < log_.rows(); ++r) {
        for (size_t k = 0; k < log_.columns.size(); ++k)
          slots[k] = log_.data[k][r];
        Evaluate(tape, slots.data());
        v[r] = slots[static_cast<size_t>(out)];
      }
    }
    for (double& x : v) x *= c->to_si;
    return v;
  }

  double Shift(const std::string& model_name) const {
    const ChannelSpec* c = Spec(model_name);
    return c ? c->shift : 0.0;
  }

 private:
  const ExperimentSpec& spec_;
  const io::FlightLog& log_;
};

}  // namespace

Experiment LoadExperiment(const ExperimentSpec& spec) {
  return LoadExperiment(spec, {});
}

Experiment LoadExperiment(const ExperimentSpec& spec,
                          const std::map<std::string, io::FlightLog>& given) {
  Experiment e;
  e.spec = spec;
  e.model = LoadModelFile(spec.model_file);
  const CompiledModel& model = *e.model;
  e.parameters = ParameterSet::FromDeclarations(model.definition().parameters);
  std::vector<std::string> output_names;
  for (const auto& o : model.definition().outputs)
    output_names.push_back(o.name);
  std::vector<std::string> fitted =
      spec.fit.outputs.empty() ? output_names : spec.fit.outputs;
  for (const auto& name : fitted) {
    const int k = model.FindOutput(name);
    if (k < 0) {
      throw InputError(spec.path, spec.fit.source_line, 0,
                       "fit output '" + name +
                           "' is not an output of the model" +
                           DidYouMean(name, output_names));
    }
    e.fit_outputs.push_back(k);
  }
  std::vector<int> bias_outputs;
  for (const auto& name : spec.fit.biases) {
    const auto it = std::find(fitted.begin(), fitted.end(), name);
    if (it == fitted.end()) {
      throw InputError(spec.path, spec.fit.source_line, 0,
                       "bias for '" + name + "', which is not a fitted output");
    }
    bias_outputs.push_back(static_cast<int>(it - fitted.begin()));
  }
  for (const auto& c : spec.channels) {
    const bool known = model.FindState(c.model_name) >= 0 ||
                       model.FindInput(c.model_name) >= 0 ||
                       model.FindOutput(c.model_name) >= 0;
    if (!known) {
      std::vector<std::string> names = output_names;
      for (const auto& s : model.definition().states) names.push_back(s.name);
      for (const auto& s : model.definition().inputs) names.push_back(s.name);
      throw InputError(spec.path, c.line, 0,
                       "channel '" + c.model_name +
                           "' is not a state, input or output of the model" +
                           DidYouMean(c.model_name, names));
    }
  }

  std::map<std::string, io::FlightLog> logs = given;
  for (const auto& d : spec.data) {
    if (!logs.count(d.file)) logs.emplace(d.file, io::ReadFlightLog(d.file));
    const io::FlightLog& log = logs.at(d.file);
    const int tcol = log.Find(spec.time_column);
    if (tcol < 0) {
      throw InputError(spec.path, 0, 0,
                       "no time column '" + spec.time_column + "' in " +
                           d.file + DidYouMean(spec.time_column, log.columns) +
                           " (set time: in the experiment)");
    }
    const std::vector<double>& t_all = log.data[static_cast<size_t>(tcol)];
    // Rows inside the window.
    std::vector<size_t> rows;
    for (size_t r = 0; r < log.rows(); ++r) {
      const double t = t_all[r];
      if (d.window_begin && t < *d.window_begin - 1e-9) continue;
      if (d.window_end && t > *d.window_end + 1e-9) continue;
      rows.push_back(r);
    }
    if (rows.size() < 3) {
      throw InputError(spec.path, d.line, 0,
                       "segment " + d.name + " has " +
                           std::to_string(rows.size()) +
                           " samples in its window; the fit needs at least 3");
    }
    std::vector<double> t;
    std::vector<int> lines;
    for (size_t r : rows) {
      t.push_back(t_all[r]);
      lines.push_back(log.line_of_row[r]);
    }
    std::vector<int> bad;
    for (size_t k = 0; k < t.size(); ++k) {
      if (!std::isfinite(t[k])) bad.push_back(lines[k]);
    }
    if (!bad.empty())
      throw InputError(d.file, bad[0], 0,
                       "time is missing (NaN) on lines " + Rows(bad));
    for (size_t k = 1; k < t.size(); ++k) {
      if (!(t[k] > t[k - 1])) bad.push_back(lines[k]);
    }
    if (!bad.empty()) {
      throw InputError(
          d.file, bad[0], 0,
          "time does not increase (duplicate or decreasing stamps) on lines " +
              Rows(bad));
    }
    std::vector<double> steps;
    for (size_t k = 1; k < t.size(); ++k) steps.push_back(t[k] - t[k - 1]);
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    const double dt_median = sorted[sorted.size() / 2];
    std::vector<int> irregular, gaps;
    for (size_t k = 0; k < steps.size(); ++k) {
      if (steps[k] > 1.5 * dt_median) {
        gaps.push_back(lines[k + 1]);
      } else if (std::abs(steps[k] - dt_median) > 0.01 * dt_median) {
        irregular.push_back(lines[k + 1]);
      }
    }
    const bool resample = spec.fit.resample_hz > 0.0;
    if (!resample && !gaps.empty()) {
      throw InputError(d.file, gaps[0], 0,
                       "gap in the sampling (step over 1.5 x the median " +
                           std::to_string(dt_median) + " s) before lines " +
                           Rows(gaps) +
                           "; split the data into segments (window:) or set "
                           "fit: resample_hz:");
    }
    if (!resample && !irregular.empty()) {
      throw InputError(d.file, irregular[0], 0,
                       "irregular sampling (step differs from the median " +
                           std::to_string(dt_median) +
                           " s by over 1 %) before lines " + Rows(irregular) +
                           "; set fit: resample_hz: to resample");
    }
    std::vector<double> grid = t;
    double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    if (resample) {
      dt = 1.0 / spec.fit.resample_hz;
      grid.clear();
      for (double x = t.front(); x <= t.back() + 1e-9 * dt; x += dt)
        grid.push_back(x);
      e.notes.push_back(
          d.name + ": resampled to " + std::to_string(spec.fit.resample_hz) +
          " Hz by linear interpolation (" + std::to_string(t.size()) + " -> " +
          std::to_string(grid.size()) + " samples)");
    }
    const ChannelResolver channels(spec, log);
    auto signal = [&](const std::string& name) {
      const std::vector<double> raw = channels.Raw(name);
      std::vector<double> windowed;
      std::vector<int> nan_lines, absurd_lines;
      for (size_t k = 0; k < rows.size(); ++k) {
        windowed.push_back(raw[rows[k]]);
        if (!std::isfinite(raw[rows[k]])) nan_lines.push_back(lines[k]);
        if (std::abs(raw[rows[k]]) > kAbsurdMagnitude)
          absurd_lines.push_back(lines[k]);
      }
      if (!nan_lines.empty()) {
        throw InputError(d.file, nan_lines[0], 0,
                         "channel " + name +
                             " has missing or non-finite samples on lines " +
                             Rows(nan_lines));
      }
      if (!absurd_lines.empty()) {
        throw InputError(
            d.file, absurd_lines[0], 0,
            "channel " + name +
                " has absurd magnitudes (over 1e100 in SI) on lines " +
                Rows(absurd_lines) + ": check the column and its unit");
      }
      const double shift = channels.Shift(name);
      if (!resample && shift == 0.0) return windowed;
      std::vector<double> out;
      for (double x : grid) out.push_back(Interpolate(t, windowed, x - shift));
      return out;
    };
    Segment s;
    s.name = d.name;
    s.file = d.file;
    s.dt = dt;
    s.time = grid;
    s.first_row_line = lines.front();
    const Eigen::Index n = static_cast<Eigen::Index>(grid.size());
    s.inputs.resize(n, model.num_inputs());
    for (int i = 0; i < model.num_inputs(); ++i) {
      const auto v =
          signal(model.definition().inputs[static_cast<size_t>(i)].name);
      for (Eigen::Index k = 0; k < n; ++k)
        s.inputs(k, i) = v[static_cast<size_t>(k)];
    }
    s.measured.resize(n, static_cast<Eigen::Index>(fitted.size()));
    for (size_t j = 0; j < fitted.size(); ++j) {
      const auto v = signal(fitted[j]);
      for (Eigen::Index k = 0; k < n; ++k)
        s.measured(k, static_cast<Eigen::Index>(j)) = v[static_cast<size_t>(k)];
    }
    s.initial_state = Eigen::VectorXd::Zero(model.num_states());
    s.measured_states = Eigen::MatrixXd::Constant(
        n, model.num_states(), std::numeric_limits<double>::quiet_NaN());
    s.initial_state_free.assign(
        static_cast<size_t>(model.num_states()),
        spec.fit.initial_state == InitialStateMode::kEstimate);
    for (int i = 0; i < model.num_states(); ++i) {
      const std::string& name =
          model.definition().states[static_cast<size_t>(i)].name;
      const bool mapped = channels.Spec(name) != nullptr || log.Find(name) >= 0;
      if (mapped) {
        const std::vector<double> v = signal(name);
        for (Eigen::Index k = 0; k < n; ++k)
          s.measured_states(k, i) = v[static_cast<size_t>(k)];
        s.initial_state[i] = v.front();
      }
      if (const auto it = d.initial_state.find(name);
          it != d.initial_state.end()) {
        s.initial_state[i] = it->second;
        s.initial_state_free[static_cast<size_t>(i)] = false;
      } else if (!mapped &&
                 spec.fit.initial_state == InitialStateMode::kFirstSample) {
        throw InputError(spec.path, d.line, 0,
                         "state '" + name + "' of segment " + d.name +
                             " has no channel to take its initial value from: "
                             "map it under channels:, give "
                             "initial_state: in the data item, or set fit: "
                             "initial_state: estimate");
      }
    }
    s.bias_outputs = bias_outputs;
    e.segments.push_back(std::move(s));
  }
  for (const auto& c : spec.channels) {
    if (c.shift != 0.0) {
      e.notes.push_back("channel " + c.model_name + " shifted by " +
                        std::to_string(c.shift) + " s");
    }
  }
  return e;
}

Experiment LoadExperiment(const std::string& experiment_file) {
  return LoadExperiment(io::ReadExperimentFile(experiment_file));
}

std::string DescribeExperiment(const Experiment& e) {
  std::ostringstream o;
  const ModelDefinition& m = e.model->definition();
  char buf[256];
  o << "experiment: " << e.spec.path << "\nmodel: " << m.name << " ("
    << e.spec.model_file << ")\n";
  auto list = [&](const char* what, const std::vector<DeclaredQuantity>& q) {
    o << "  " << what << ":";
    for (const auto& x : q)
      o << " " << x.name << " (" << x.DisplayUnit() << ")";
    o << "\n";
  };
  list("states", m.states);
  list("inputs", m.inputs);
  o << "  outputs fitted:";
  for (int k : e.fit_outputs) {
    o << " " << m.outputs[static_cast<size_t>(k)].name << " ("
      << m.outputs[static_cast<size_t>(k)].DisplayUnit() << ")";
  }
  o << "\n  parameters (" << e.parameters.size() << "):\n";
  for (const Parameter& p : e.parameters) {
    std::snprintf(buf, sizeof(buf), "    %-10s %-6s start %-12.6g %s",
                  p.name.c_str(), p.free ? "free" : "fixed", p.value,
                  p.unit.c_str());
    o << buf;
    if (p.lower || p.upper) {
      o << "  bounds [" << (p.lower ? std::to_string(*p.lower) : "-inf") << ", "
        << (p.upper ? std::to_string(*p.upper) : "inf") << "]";
    }
    if (p.prior_mean)
      o << "  prior " << *p.prior_mean << " +- " << *p.prior_sigma;
    o << "\n";
  }
  o << "channels:\n";
  std::vector<std::string> names;
  for (const auto& s : m.inputs) names.push_back(s.name);
  for (int k : e.fit_outputs)
    names.push_back(m.outputs[static_cast<size_t>(k)].name);
  for (const auto& n : names) {
    const ChannelSpec* c = e.spec.Channel(n);
    o << "  " << n << " <- ";
    if (!c) {
      o << "column '" << n << "' (same name, SI)";
    } else {
      o << (c->column.empty() ? "expression '" + c->expression + "'"
                              : "column '" + c->column + "'");
      o << (c->unit_text.empty() ? " (SI)" : " (" + c->unit_text + " -> SI)");
      if (c->shift != 0.0) o << ", shifted " << c->shift << " s";
    }
    o << "\n";
  }
  o << "segments (" << e.segments.size() << "):\n";
  for (const auto& s : e.segments) {
    std::snprintf(
        buf, sizeof(buf),
        "  %-10s %5d samples  %.3f .. %.3f s  dt %.4g s (%.4g Hz)  %s\n",
        s.name.c_str(), s.samples(), s.time.front(), s.time.back(), s.dt,
        1.0 / s.dt, s.file.c_str());
    o << buf;
    o << "             initial state:";
    for (int i = 0; i < e.model->num_states(); ++i) {
      o << " " << m.states[static_cast<size_t>(i)].name << " = "
        << s.initial_state[i]
        << (s.initial_state_free[static_cast<size_t>(i)] ? " (estimated)"
                                                         : " (fixed)");
    }
    o << "\n";
  }
  for (const auto& n : e.notes) o << "note: " << n << "\n";
  return o.str();
}

}  // namespace flightid
