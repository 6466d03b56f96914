#include "flightid/identify/prediction.h"

#include <cstdio>

#include "flightid/core/error.h"

namespace flightid {

PredictionSummary Predict(const Experiment& experiment,
                          const ParameterSet& parameters,
                          InputInterpolation interpolation) {
  // Estimated shifts (shift: estimate) at the values given, else their starts.
  const Experiment shifted =
      experiment.shifts.empty()
          ? Experiment()
          : WithShiftsApplied(experiment, ShiftValues(experiment, parameters),
                              ShiftedChannels::kInputsAndOutputs);
  const Experiment& e = experiment.shifts.empty() ? experiment : shifted;
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  PredictionSummary p;
  std::vector<double> values = e.parameters.ModelValues();
  for (int i = 0; i < e.parameters.num_model(); ++i) {
    const int given = parameters.Find(e.parameters[i].name);
    if (given >= 0) {
      values[static_cast<size_t>(i)] = parameters[given].value;
    } else {
      p.parameters_not_given.push_back(e.parameters[i].name);
    }
  }
  for (int j : e.fit_outputs) {
    p.output_names.push_back(def.outputs[static_cast<size_t>(j)].name);
    p.output_units.push_back(def.outputs[static_cast<size_t>(j)].DisplayUnit());
  }
  const int ny = static_cast<int>(e.fit_outputs.size());
  for (const Segment& seg : e.segments) {
    std::vector<double> y(static_cast<size_t>(seg.samples() * ny)), workspace;
    const int bad = SimulateOutputs(model, seg.inputs, seg.dt, interpolation,
                                    values.data(), seg.initial_state.data(),
                                    e.fit_outputs, workspace, y.data());
    if (bad >= 0) {
      throw NumericalError(
          "prediction of segment " + seg.name + " diverges at t = " +
          FormatNumber("%.4g", seg.time[static_cast<size_t>(bad)]) + " s");
    }
    Eigen::MatrixXd out(seg.samples(), ny);
    for (int k = 0; k < seg.samples(); ++k) {
      for (int j = 0; j < ny; ++j)
        out(k, j) = y[static_cast<size_t>(k * ny + j)];
    }
    p.model_outputs.push_back(out);
  }
  p.fits =
      ComputeFitMetrics(e, p.model_outputs, p.output_names, p.output_units);
  return p;
}

std::string FormatPrediction(const PredictionSummary& p) {
  std::string text;
  char b[200];
  std::snprintf(b, sizeof(b), "  %-12s %-8s %8s %12s %-7s %8s %8s %10s %14s\n",
                "segment", "output", "samples", "rms", "unit", "Theil", "R^2",
                "white (%)", "max |r(v,u)|");
  text += b;
  for (const auto& f : p.fits) {
    std::snprintf(b, sizeof(b),
                  "  %-12s %-8s %8d %12.4g %-7s %8.4f %8.4f %10.0f %8.3f %s\n",
                  f.segment.c_str(), f.output.c_str(), f.samples, f.rms,
                  f.unit.c_str(), f.theil, f.r_squared,
                  100 * f.whiteness_outside, f.max_input_correlation,
                  f.most_correlated_input.c_str());
    text += b;
  }
  if (!p.parameters_not_given.empty()) {
    text += "  kept at the model file's values (not in the fit):";
    for (const auto& n : p.parameters_not_given) text += " " + n;
    text += "\n";
  }
  return text;
}

}  // namespace flightid
