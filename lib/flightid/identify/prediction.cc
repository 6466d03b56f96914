#include "flightid/identify/prediction.h"

#include <cstdio>

#include "flightid/core/error.h"

namespace flightid {

PredictionSummary Predict(const Experiment& e,
                          const std::map<std::string, double>& parameters,
                          InputInterpolation interpolation) {
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  PredictionSummary p;
  std::vector<double> values;
  for (const auto& q : def.parameters) {
    const auto it = parameters.find(q.name);
    values.push_back(it != parameters.end() ? it->second : q.value);
    if (it == parameters.end()) p.parameters_not_given.push_back(q.name);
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
      char t[32];
      std::snprintf(t, sizeof(t), "%.4g", seg.time[static_cast<size_t>(bad)]);
      throw NumericalError("prediction of segment " + seg.name +
                           " diverges at t = " + std::string(t) + " s");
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

}  // namespace flightid
