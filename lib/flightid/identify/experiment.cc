// An experiment assembled from its file (flightid/identify/experiment.h): the
// model and its parameter overrides, the fitted outputs and biases, the
// channels checked against the model (names, units, estimated shifts), and
// each data item's record (experiment_record.cc) cut to its window, checked
// (time, sampling, NaN and absurd samples), split at its gaps or resampled,
// and made into segments; the shifts applied to an experiment.
#include "flightid/identify/experiment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/names.h"
#include "flightid/identify/internal/experiment_record.h"
#include "flightid/io/experiment_file.h"
#include "flightid/io/flight_log.h"
#include "flightid/io/input_file.h"
#include "flightid/io/model_file.h"

namespace flightid {

using internal::ChannelResolver;
using internal::DataItemRecord;
using internal::PlaceOf;
using internal::ReadRecord;
using internal::RowPlace;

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

std::string Seconds(double t) { return FormatNumber("%.6g", t) + " s"; }

}  // namespace

std::vector<std::string> Experiment::FittedOutputNames() const {
  std::vector<std::string> names;
  for (int o : fit_outputs)
    names.push_back(model->definition().outputs[static_cast<size_t>(o)].name);
  return names;
}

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
  for (const ParameterOverride& o : spec.parameters) {
    const int i = e.parameters.Find(o.name);
    if (i < 0) {
      std::vector<std::string> names;
      for (const auto& p : e.parameters) names.push_back(p.name);
      throw InputError(spec.path, o.line, 0,
                       "parameters: '" + o.name +
                           "' is not a parameter of the model" +
                           DidYouMean(o.name, names));
    }
    Parameter& p = e.parameters[i];
    if (o.value) p.value = *o.value;
    if (o.free) p.free = *o.free;
    if (o.lower) p.lower = o.lower, p.upper = o.upper;
    if ((p.lower && p.value < *p.lower) || (p.upper && p.value > *p.upper)) {
      throw InputError(spec.path, o.line, 0,
                       "parameters: " + o.name + " = " +
                           FormatNumber("%g", p.value) +
                           " lies outside its bounds");
    }
  }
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
  // Each data item: initial states of states that exist, a name of its own,
  // data not listed twice (their samples would count twice and the sigmas
  // shrink by sqrt(2)).
  for (size_t k = 0; k < spec.data.size(); ++k) {
    const DataSpec& d = spec.data[k];
    for (const auto& [state, value] : d.initial_state) {
      if (model.FindState(state) >= 0) continue;
      std::vector<std::string> states;
      for (const auto& x : model.definition().states) states.push_back(x.name);
      throw InputError(spec.path, d.line, 0,
                       "initial_state: '" + state +
                           "' is not a state of the model" +
                           DidYouMean(state, states));
    }
    for (size_t j = 0; j < k; ++j) {
      const DataSpec& other = spec.data[j];
      if (other.name == d.name) {
        throw InputError(spec.path, d.line, 0,
                         "segment name '" + d.name +
                             "' is used twice (first on line " +
                             std::to_string(other.line) +
                             "): give each data item its own name");
      }
      if (other.file == d.file && other.window_begin == d.window_begin &&
          other.window_end == d.window_end && other.Files() == d.Files()) {
        throw InputError(spec.path, d.line, 0,
                         "the data of segment " + d.name +
                             " are those of segment " + other.name + " (line " +
                             std::to_string(other.line) +
                             "): the same samples would count twice; list "
                             "them once, or give another window");
      }
    }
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
    // The channel's unit converts to the model quantity's: it must have its
    // dimension (deg for a rad state converts; m/s for it is a mistake).
    // Angles are dimensionless (core/units.h), so deg/s and 1/s agree.
    if (!c.unit_text.empty()) {
      const DeclaredQuantity* q = nullptr;
      const ModelDefinition& def = model.definition();
      for (const auto* list : {&def.states, &def.inputs}) {
        for (const DeclaredQuantity& x : *list) {
          if (!q && x.name == c.model_name) q = &x;
        }
      }
      for (const OutputDeclaration& y : def.outputs) {
        if (!q && y.name == c.model_name) q = &y;
      }
      std::string why;
      const std::optional<Unit> unit = ParseUnit(c.unit_text, &why);
      if (q && unit && !(unit->dimension == q->unit.dimension)) {
        throw InputError(spec.path, c.line, 0,
                         "channel '" + c.model_name + "': unit " + c.unit_text +
                             " is not of the dimension of the "
                             "model's " +
                             q->unit_text +
                             " (give the column's unit in the model "
                             "quantity's dimension)");
      }
    }
    if (!c.estimate_shift) continue;
    ChannelShift shift;
    shift.channel = c.model_name;
    shift.start = c.shift;
    shift.lower = c.shift_lower;
    shift.upper = c.shift_upper;
    shift.line = c.line;
    const auto out = std::find(fitted.begin(), fitted.end(), c.model_name);
    if (model.FindInput(c.model_name) >= 0) {
      shift.input = true;
      shift.index = model.FindInput(c.model_name);
    } else if (out != fitted.end()) {
      shift.input = false;
      shift.index = static_cast<int>(out - fitted.begin());
    } else {
      throw InputError(spec.path, c.line, 0,
                       "channel " + c.model_name +
                           ": shift: estimate needs an input or a fitted "
                           "output (the shift moves its samples in the "
                           "simulation or in the residual)");
    }
    e.shifts.push_back(shift);
  }

  std::map<std::string, io::FlightLog> logs = given;
  internal::ReadLogsAhead(spec, &logs);
  const bool resample = spec.fit.resample_hz > 0.0;
  for (size_t item = 0; item < spec.data.size(); ++item) {
    const DataSpec& d = spec.data[item];
    const DataItemRecord record = ReadRecord(spec, d, &logs, &e.notes);
    const io::FlightLog& log = record.log();
    const int tcol = log.Find(record.time_column);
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
    std::vector<size_t> bad;
    for (size_t r : rows) {
      if (!std::isfinite(t_all[r])) bad.push_back(r);
    }
    if (!bad.empty()) {
      const RowPlace at = PlaceOf(record, bad);
      throw InputError(at.file, at.line, 0,
                       "time is missing (NaN) on " + at.text);
    }
    for (size_t k = 1; k < rows.size(); ++k) {
      if (!(t_all[rows[k]] > t_all[rows[k - 1]])) bad.push_back(rows[k]);
    }
    if (!bad.empty()) {
      const RowPlace at = PlaceOf(record, bad);
      throw InputError(
          at.file, at.line, 0,
          "time does not increase (duplicate or decreasing stamps) on " +
              at.text);
    }
    // A channel shifted by as much as the record is long takes none of its
    // samples from the data: Interpolate holds the end values beyond the
    // record, so the channel would be a constant (1e308 s, or ms given as s).
    const double record_s = t_all[rows.back()] - t_all[rows.front()];
    for (const ChannelSpec& c : spec.channels) {
      // An estimated shift starts at c.shift; its bounds only limit the
      // search.
      if (!(std::abs(c.shift) < record_s)) {
        throw InputError(
            spec.path, c.line, 0,
            "channel " + c.model_name + ": a time shift of " +
                Seconds(c.shift) + (c.estimate_shift ? " (the start)" : "") +
                " is not shorter than the record of segment " + d.name + " (" +
                Seconds(record_s) +
                "), so no sample would come from the data; give the shift "
                "in s, shorter than the record");
      }
    }
    std::vector<double> steps;
    for (size_t k = 1; k < rows.size(); ++k)
      steps.push_back(t_all[rows[k]] - t_all[rows[k - 1]]);
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    const double dt_median = sorted[sorted.size() / 2];
    // Resampling is checked before the grid is allocated: a rate far above
    // the record's only interpolates (linear interpolation adds no
    // information between two samples), and the grid is a log's rows.
    if (resample) {
      const double rate_hz = 1.0 / dt_median;
      constexpr double kMaxUpsampling = 10;
      if (!(spec.fit.resample_hz <= kMaxUpsampling * rate_hz)) {
        throw InputError(
            spec.path, d.line, 0,
            "segment " + d.name + ": fit: resample_hz: " +
                FormatNumber("%g", spec.fit.resample_hz) + " Hz is " +
                FormatNumber("%.3g", spec.fit.resample_hz / rate_hz) +
                " times the rate of its record (" +
                FormatNumber("%.6g", rate_hz) +
                " Hz), where interpolation adds no information; resample at "
                "most at 10 times the record's rate (" +
                FormatNumber("%.6g", kMaxUpsampling * rate_hz) + " Hz)");
      }
      const io::ReadLimits limits = io::ReadLimits::FromEnvironment();
      const double samples = std::floor(record_s * spec.fit.resample_hz) + 1;
      if (!(samples <= static_cast<double>(limits.max_rows))) {
        throw InputError(
            spec.path, d.line, 0,
            "segment " + d.name + ": resampled at " +
                FormatNumber("%g", spec.fit.resample_hz) + " Hz its " +
                Seconds(record_s) + " are " + FormatNumber("%.3g", samples) +
                " samples, over the limit of " +
                std::to_string(limits.max_rows) + " rows of a log; " +
                io::HowToRaise("FLIGHTID_MAX_ROWS", "max_rows",
                               FormatNumber("%.0f", samples)));
      }
    }
    // Gaps end the runs of rows that become segments; irregular steps
    // inside a run need resampling.
    std::vector<size_t> irregular;
    std::vector<std::vector<size_t>> runs(1, {rows.front()});
    std::vector<std::string> gap_texts;
    for (size_t k = 0; k < steps.size(); ++k) {
      if (steps[k] > 1.5 * dt_median && !resample) {
        gap_texts.push_back(Seconds(steps[k]) +
                            " after t = " + Seconds(t_all[rows[k]]));
        runs.emplace_back();
      } else if (steps[k] <= 1.5 * dt_median &&
                 std::abs(steps[k] - dt_median) > 0.01 * dt_median) {
        irregular.push_back(rows[k + 1]);
      }
      runs.back().push_back(rows[k + 1]);
    }
    if (!resample && !irregular.empty()) {
      const RowPlace at = PlaceOf(record, irregular);
      throw InputError(at.file, at.line, 0,
                       "irregular sampling (step differs from the median " +
                           std::to_string(dt_median) +
                           " s by over 1 %) before " + at.text +
                           "; set fit: resample_hz: to resample");
    }
    std::vector<std::vector<size_t>> kept;
    for (auto& run : runs) {
      if (run.size() >= 3) {
        kept.push_back(std::move(run));
      } else {
        e.notes.push_back(d.name + ": the " + std::to_string(run.size()) +
                          " sample" + (run.size() == 1 ? "" : "s") +
                          " from t = " + Seconds(t_all[run.front()]) +
                          " between gaps left out (a segment needs 3)");
      }
    }
    if (kept.empty()) {
      throw InputError(spec.path, d.line, 0,
                       "segment " + d.name +
                           ": no stretch of 3 samples between the gaps of its "
                           "record (" +
                           std::to_string(gap_texts.size()) + " gaps)");
    }
    const ChannelResolver channels(spec, log);
    // The raw (SI, unshifted) samples of each model name, over the record.
    std::map<std::string, std::vector<double>> raw_cache;
    auto raw = [&](const std::string& name) -> const std::vector<double>& {
      auto it = raw_cache.find(name);
      if (it == raw_cache.end())
        it = raw_cache.emplace(name, channels.Raw(name)).first;
      return it->second;
    };
    for (size_t piece = 0; piece < kept.size(); ++piece) {
      const std::vector<size_t>& run = kept[piece];
      std::vector<double> t;
      for (size_t r : run) t.push_back(t_all[r]);
      std::vector<double> grid = t;
      double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
      if (resample) {
        dt = 1.0 / spec.fit.resample_hz;
        grid.clear();
        for (double x = t.front(); x <= t.back() + 1e-9 * dt; x += dt)
          grid.push_back(x);
        e.notes.push_back(
            d.name + ": resampled to " + std::to_string(spec.fit.resample_hz) +
            " Hz by linear interpolation (" + std::to_string(t.size()) +
            " -> " + std::to_string(grid.size()) + " samples)");
      }
      auto signal = [&](const std::string& name) {
        const std::vector<double>& all = raw(name);
        std::vector<double> windowed;
        std::vector<size_t> nan_rows, absurd_rows;
        for (size_t r : run) {
          windowed.push_back(all[r]);
          if (!std::isfinite(all[r])) nan_rows.push_back(r);
          if (std::abs(all[r]) > kAbsurdMagnitude) absurd_rows.push_back(r);
        }
        if (!nan_rows.empty()) {
          const RowPlace at = PlaceOf(record, nan_rows);
          throw InputError(at.file, at.line, 0,
                           "channel " + name +
                               " has missing or non-finite samples on " +
                               at.text);
        }
        if (!absurd_rows.empty()) {
          const RowPlace at = PlaceOf(record, absurd_rows);
          throw InputError(at.file, at.line, 0,
                           "channel " + name +
                               " has absurd magnitudes (over 1e100 in SI) on " +
                               at.text + ": check the column and its unit");
        }
        const ChannelSpec* c = channels.Spec(name);
        const double shift = c && !c->estimate_shift ? c->shift : 0.0;
        if (!resample && shift == 0.0) return windowed;
        std::vector<double> out;
        for (double x : grid)
          out.push_back(Interpolate(t, windowed, x - shift));
        return out;
      };
      Segment s;
      s.name =
          kept.size() == 1 ? d.name : d.name + "." + std::to_string(piece + 1);
      s.file =
          record.files[static_cast<size_t>(record.file_of_row[run.front()])];
      s.dt = dt;
      s.time = grid;
      s.first_row_line = log.line_of_row[run.front()];
      s.data_item = static_cast<int>(item);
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
          s.measured(k, static_cast<Eigen::Index>(j)) =
              v[static_cast<size_t>(k)];
      }
      s.initial_state = Eigen::VectorXd::Zero(model.num_states());
      s.measured_states = Eigen::MatrixXd::Constant(
          n, model.num_states(), std::numeric_limits<double>::quiet_NaN());
      s.initial_state_free.assign(
          static_cast<size_t>(model.num_states()),
          spec.fit.initial_state == InitialStateMode::kEstimate);
      std::vector<std::string> estimated_here;
      for (int i = 0; i < model.num_states(); ++i) {
        const std::string& name =
            model.definition().states[static_cast<size_t>(i)].name;
        const bool mapped =
            channels.Spec(name) != nullptr || log.Find(name) >= 0;
        if (mapped) {
          const std::vector<double> v = signal(name);
          for (Eigen::Index k = 0; k < n; ++k)
            s.measured_states(k, i) = v[static_cast<size_t>(k)];
          s.initial_state[i] = v.front();
        }
        const auto given_x0 = d.initial_state.find(name);
        if (given_x0 != d.initial_state.end() && piece == 0) {
          s.initial_state[i] = given_x0->second;
          s.initial_state_free[static_cast<size_t>(i)] = false;
        } else if (!mapped && given_x0 != d.initial_state.end()) {
          // A later segment of the item: the given value is where the
          // estimate starts.
          s.initial_state[i] = given_x0->second;
          s.initial_state_free[static_cast<size_t>(i)] = true;
          estimated_here.push_back(name);
        } else if (!mapped &&
                   spec.fit.initial_state == InitialStateMode::kFirstSample) {
          throw InputError(
              spec.path, d.line, 0,
              "state '" + name + "' of segment " + d.name +
                  " has no channel to take its initial value from: "
                  "map it under channels:, give "
                  "initial_state: in the data item, or set fit: "
                  "initial_state: estimate");
        }
      }
      if (!estimated_here.empty()) {
        std::string list;
        for (const auto& x : estimated_here)
          list += (list.empty() ? "" : ", ") + x;
        e.notes.push_back(s.name + ": initial " + list +
                          " estimated (no channel; the given value is "
                          "that of the first segment of " +
                          d.name + ")");
      }
      s.bias_outputs = bias_outputs;
      for (const ChannelShift& shift : e.shifts) {
        ShiftSource source;
        source.samples = std::make_shared<const Eigen::VectorXd>(
            shift.input ? Eigen::VectorXd(s.inputs.col(shift.index))
                        : Eigen::VectorXd(s.measured.col(shift.index)));
        s.shift_sources.push_back(std::move(source));
      }
      e.segments.push_back(std::move(s));
    }
    if (kept.size() > 1 || !gap_texts.empty()) {
      std::string list, gaps;
      for (size_t q = e.segments.size() - kept.size(); q < e.segments.size();
           ++q) {
        const Segment& s = e.segments[q];
        list += (list.empty() ? "" : ", ") + s.name + " (" +
                FormatNumber("%.6g", s.time.front()) + " .. " +
                FormatNumber("%.6g", s.time.back()) + " s)";
      }
      for (const auto& g : gap_texts) gaps += (gaps.empty() ? "" : "; ") + g;
      e.notes.push_back(d.name + ": " + std::to_string(gap_texts.size()) +
                        (gap_texts.size() == 1 ? " gap" : " gaps") +
                        " in the sampling (" + gaps + "), split into " +
                        std::to_string(kept.size()) +
                        " segments, each with "
                        "its own initial state: " +
                        list);
    }
  }
  for (const auto& c : spec.channels) {
    if (c.estimate_shift) {
      e.notes.push_back("channel " + c.model_name +
                        ": time shift estimated (start " + Seconds(c.shift) +
                        ", bounds [" + FormatNumber("%g", c.shift_lower) +
                        ", " + FormatNumber("%g", c.shift_upper) +
                        "] s; cubic interpolation of its samples)");
    } else if (c.shift != 0.0) {
      e.notes.push_back("channel " + c.model_name + " shifted by " +
                        std::to_string(c.shift) + " s");
    }
  }
  return e;
}

Experiment LoadExperiment(const std::string& experiment_file) {
  return LoadExperiment(io::ReadExperimentFile(experiment_file));
}

Experiment WithShiftsApplied(const Experiment& e,
                             const std::vector<double>& values,
                             ShiftedChannels which) {
  FLIGHTID_CHECK(values.size() == e.shifts.size());
  Experiment out = e;
  for (Segment& s : out.segments) {
    for (size_t i = 0; i < e.shifts.size(); ++i) {
      const ChannelShift& shift = e.shifts[i];
      if (!shift.input && which == ShiftedChannels::kInputs) continue;
      Eigen::MatrixXd& m = shift.input ? s.inputs : s.measured;
      for (int k = 0; k < s.samples(); ++k) {
        m(k, shift.index) =
            ShiftedSample(s.shift_sources[i], k, s.dt, values[i]);
      }
    }
    s.shift_sources.clear();
  }
  out.shifts.clear();
  return out;
}

std::vector<double> ShiftValues(const Experiment& e,
                                const ParameterSet& parameters) {
  std::vector<double> values;
  for (const ChannelShift& shift : e.shifts) {
    const int i = parameters.Find(shift.Name(), ParameterKind::kShift);
    values.push_back(i >= 0 ? parameters[i].value : shift.start);
  }
  return values;
}

}  // namespace flightid
