#include "flightid/pipeline/reconstruct_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/output_set.h"
#include "flightid/io/fit_files.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

namespace {

// The estimate of a per-segment unknown, or null.
const EstimatedParameter* SegmentEstimate(const FitSummary& fit,
                                          ParameterKind kind,
                                          const std::string& segment,
                                          int index) {
  for (const auto& est : fit.estimates) {
    if (est.kind == kind && est.segment == segment && est.index == index)
      return &est;
  }
  return nullptr;
}

std::string WithSigma(const EstimatedParameter& est) {
  std::string text = est.name + " = " + FormatNumber("%.6g", est.value);
  if (est.free) {
    text += " +- " + FormatNumber("%.3g", est.standard_error);
    // The bound corrected for colored residuals (Morelli & Klein 1997), the
    // one to read when turbulence or model error colors the residuals.
    if (std::isfinite(est.corrected_standard_error))
      text += " (colored-residual sigma " +
              FormatNumber("%.3g", est.corrected_standard_error) + ")";
  } else {
    text += " (fixed)";
  }
  return text + " " + est.unit;
}

// A sensor-error unknown: a model parameter named <channel>_bias, _scale, a
// wind component, or a shift.
bool IsSensorError(const EstimatedParameter& est) {
  if (est.kind == ParameterKind::kShift || est.kind == ParameterKind::kBias)
    return true;
  if (est.kind != ParameterKind::kModel) return false;
  auto ends = [&](const std::string& tail) {
    return est.name.size() > tail.size() &&
           est.name.compare(est.name.size() - tail.size(), tail.size(), tail) ==
               0;
  };
  return ends("_bias") || ends("_scale") || est.name.rfind("wind_", 0) == 0;
}

}  // namespace

std::string ReconstructionSummary::Note() const {
  std::string text =
      "# Flight-path reconstruction: " + fit.BriefReport() +
      "\n# Sensor errors estimated (SI; +- the Cramer-Rao bound):\n";
  for (const auto& line : estimates) text += line + "\n";
  text += "# Applied to the channels of log.csv:\n";
  for (const auto& line : corrections) text += line + "\n";
  return text;
}

ReconstructionSummary ReconstructFlightPath(const Experiment& e,
                                            const FitPipelineOptions& options) {
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  // Which channels the model can correct.
  std::vector<int> input_true(static_cast<size_t>(model.num_inputs()), -1);
  std::vector<int> output_true(e.fit_outputs.size(), -1);
  int correctable = 0;
  for (int i = 0; i < model.num_inputs(); ++i) {
    input_true[static_cast<size_t>(i)] =
        model.FindOutput(def.inputs[static_cast<size_t>(i)].name + "_true");
    correctable += input_true[static_cast<size_t>(i)] >= 0;
  }
  for (size_t j = 0; j < e.fit_outputs.size(); ++j) {
    output_true[j] = model.FindOutput(
        def.outputs[static_cast<size_t>(e.fit_outputs[j])].name + "_true");
    correctable += output_true[j] >= 0;
  }
  if (correctable == 0) {
    throw InputError(e.spec.path, 0, 0,
                     "flight-path reconstruction needs a kinematic model "
                     "whose outputs <name>_true give each channel without "
                     "its sensor errors (datasets/models/"
                     "flight_path_reconstruction.yaml); " +
                         e.spec.model_file + " has none for the channels");
  }
  FitPipelineOptions fit_options = options;
  fit_options.fit.method = FitMethod::kFlightPathReconstruction;
  ReconstructionSummary r;
  r.fit = FitExperiment(e, fit_options);
  const FitSummary& fit = r.fit;
  for (const auto& est : fit.estimates) {
    if (IsSensorError(est) && (est.free || est.value != 0.0))
      r.estimates.push_back(WithSigma(est));
  }

  // The data as the fit saw them (estimated shifts applied).
  ParameterSet shift_values;
  for (const auto& est : fit.estimates) {
    if (est.kind == ParameterKind::kShift) shift_values.Add(est);
  }
  const Experiment shifted = WithShiftsApplied(
      e, ShiftValues(e, shift_values), ShiftedChannels::kInputsAndOutputs);
  std::vector<double> p = e.parameters.ModelValues();
  for (const auto& est : fit.estimates) {
    if (est.kind == ParameterKind::kModel && est.index >= 0)
      p[static_cast<size_t>(est.index)] = est.value;
  }
  std::vector<int> all_outputs;
  for (int j = 0; j < model.num_outputs(); ++j) all_outputs.push_back(j);
  const int ny = model.num_outputs();

  // The columns of the log: the time, then each data item's record columns.
  std::vector<DataRecord> records;
  for (const auto& d : e.spec.data)
    records.push_back(ReadDataRecord(e.spec, d));
  std::vector<std::string> columns;
  const std::string time_column = records.front().time_column;
  columns.push_back(time_column);
  for (const auto& record : records) {
    for (const auto& c : record.log.columns) {
      if (c == record.time_column) continue;
      if (std::find(columns.begin(), columns.end(), c) == columns.end())
        columns.push_back(c);
    }
  }
  // Per column: the corrected channel (input i or fitted output j) if any.
  struct Corrected {
    bool input = true;
    int index = -1;
    double to_si = 1.0;
  };
  std::map<std::string, Corrected> corrected;
  for (const ChannelSpec& c : e.spec.channels) {
    if (c.column.empty()) {
      if (model.FindInput(c.model_name) >= 0 ||
          std::find(fit.output_names.begin(), fit.output_names.end(),
                    c.model_name) != fit.output_names.end()) {
        r.corrections.push_back(c.model_name + " (expression '" + c.expression +
                                "'): not written (no column to correct)");
      }
      continue;
    }
    Corrected k;
    k.to_si = c.to_si;
    const int input = model.FindInput(c.model_name);
    const auto out = std::find(fit.output_names.begin(), fit.output_names.end(),
                               c.model_name);
    if (input >= 0) {
      k.input = true;
      k.index = input;
    } else if (out != fit.output_names.end()) {
      k.input = false;
      k.index = static_cast<int>(out - fit.output_names.begin());
    } else {
      continue;  // a state's channel (start values): copied as recorded
    }
    corrected[c.column] = k;
    std::string line = c.model_name + " (column " + c.column + ", " +
                       (c.unit_text.empty() ? "SI" : c.unit_text) + "): ";
    if (c.estimate_shift) {
      const int q =
          shift_values.Find("shift_" + c.model_name, ParameterKind::kShift);
      line += "shifted " +
              FormatNumber("%+.4g", q >= 0 ? shift_values[q].value : 0.0) +
              " s (shift_" + c.model_name + "), ";
    } else if (c.shift != 0.0) {
      line += "shifted " + FormatNumber("%+.4g", c.shift) + " s (given), ";
    }
    const bool has_true = k.input
                              ? input_true[static_cast<size_t>(k.index)] >= 0
                              : output_true[static_cast<size_t>(k.index)] >= 0;
    if (has_true) {
      line += k.input ? "replaced by " + c.model_name +
                            "_true = the reading less its bias, over (1 + "
                            "scale)"
                      : "the sensor error " + c.model_name + " - " +
                            c.model_name + "_true of the fitted model removed";
    } else {
      line += "no " + c.model_name + "_true in the model: as recorded";
    }
    r.corrections.push_back(line);
  }
  if (e.spec.fit.resample_hz > 0.0) {
    r.corrections.push_back(
        "the log is on the fit's grid (resample_hz); the columns the "
        "experiment does not use are left empty where no recorded sample "
        "falls on it");
  }

  CsvWriter csv;
  for (const auto& c : columns) csv.Text(c);
  csv.EndRow();
  for (size_t s = 0; s < shifted.segments.size(); ++s) {
    const Segment& seg = shifted.segments[s];
    Eigen::VectorXd x0 = fit.segments[s].initial_state;
    std::vector<double> y(static_cast<size_t>(seg.samples()) *
                          static_cast<size_t>(ny)),
        workspace;
    const int bad =
        SimulateOutputs(model, seg.inputs, seg.dt, options.fit.interpolation,
                        p.data(), x0.data(), all_outputs, workspace, y.data());
    if (bad >= 0) {
      throw NumericalError(
          "the fitted kinematic model diverges in segment " + seg.name +
          " at t = " +
          FormatNumber("%.4g", seg.time[static_cast<size_t>(bad)]) + " s");
    }
    std::vector<double> bias(e.fit_outputs.size(), 0.0);
    for (size_t j = 0; j < bias.size(); ++j) {
      if (const EstimatedParameter* b = SegmentEstimate(
              fit, ParameterKind::kBias, seg.name, static_cast<int>(j)))
        bias[j] = b->value;
    }
    const DataRecord& record =
        records[static_cast<size_t>(std::max(seg.data_item, 0))];
    const std::vector<double>& t_rec =
        record.log
            .data[static_cast<size_t>(record.log.Find(record.time_column))];
    for (int k = 0; k < seg.samples(); ++k) {
      const double t = seg.time[static_cast<size_t>(k)];
      const double* yk = y.data() + static_cast<size_t>(k) * ny;
      // The recorded row at this time, if there is one.
      const auto it =
          std::lower_bound(t_rec.begin(), t_rec.end(), t - 1e-6 * seg.dt);
      const long row = it != t_rec.end() && std::abs(*it - t) <= 1e-6 * seg.dt
                           ? static_cast<long>(it - t_rec.begin())
                           : -1;
      csv.Number(t);
      for (size_t c = 1; c < columns.size(); ++c) {
        const auto hit = corrected.find(columns[c]);
        if (hit != corrected.end()) {
          const Corrected& q = hit->second;
          double si;
          if (q.input) {
            const int tr = input_true[static_cast<size_t>(q.index)];
            si = tr >= 0 ? yk[tr] : seg.inputs(k, q.index);
          } else {
            const int tr = output_true[static_cast<size_t>(q.index)];
            const double z = seg.measured(k, q.index);
            si = tr >= 0
                     ? z - (yk[e.fit_outputs[static_cast<size_t>(q.index)]] +
                            bias[static_cast<size_t>(q.index)] - yk[tr])
                     : z;
          }
          csv.Number(si / q.to_si);
          continue;
        }
        const int col = record.log.Find(columns[c]);
        if (row < 0 || col < 0) {
          csv.Empty();
          continue;
        }
        const double v =
            record.log.data[static_cast<size_t>(col)][static_cast<size_t>(row)];
        if (std::isfinite(v)) {
          csv.Number(v);
        } else {
          csv.Empty();
        }
      }
      csv.EndRow();
    }
  }
  r.corrected_log = csv.Release();
  return r;
}

std::vector<std::pair<std::string, std::string>> ReconstructionFiles(
    const ReconstructionSummary& r) {
  return {{"log.csv", r.corrected_log}, {"reconstruction.txt", r.Note()}};
}

FittedModel FitOrReconstruct(const Experiment& experiment,
                             const FitPipelineOptions& options,
                             const std::string& command_line,
                             const std::string& folder) {
  FitSummary fit;
  std::vector<std::pair<std::string, std::string>> files;
  if (options.fit.method == FitMethod::kFlightPathReconstruction) {
    ReconstructionSummary r = ReconstructFlightPath(experiment, options);
    files = ReconstructionFiles(r);
    fit = std::move(r.fit);
  } else {
    fit = FitExperiment(experiment, options);
  }
  fit.command_line = command_line;
  FittedModel fitted = FittedModelOf(std::move(fit), experiment.model, folder);
  fitted.method_files = std::move(files);
  return fitted;
}

void WriteReconstructionFolder(const ReconstructionSummary& r,
                               const std::string& dir,
                               const std::vector<std::string>& inputs) {
  OutputSetOptions options;
  options.command = "reconstruct";
  options.flag = "--out";
  options.inputs = inputs;
  options.earlier_names = {"log.csv", "reconstruction.txt", "fit.json",
                           "estimates.csv", "timehistories.csv"};
  OutputFolder folder(dir, options);
  for (const auto& [name, contents] : ReconstructionFiles(r))
    folder.Write(name, contents);
  folder.Write("fit.json", io::FitJson(r.fit, dir));
  folder.Write("estimates.csv", io::EstimatesCsv(r.fit));
  folder.Write("timehistories.csv", io::TimeHistoriesCsv(r.fit));
  folder.Commit();
}

}  // namespace flightid
