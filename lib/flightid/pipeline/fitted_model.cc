#include "flightid/pipeline/fitted_model.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "flightid/core/error.h"
#include "flightid/core/sha256.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/model_file.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

std::vector<double> ParameterValuesFor(const CompiledModel& model,
                                       const FitSummary& fit) {
  std::vector<double> values;
  for (const auto& p : model.definition().parameters) {
    const EstimatedParameter* e = fit.Find(p.name);
    values.push_back(e ? e->value : p.value);
  }
  return values;
}

FittedModel FittedModelOf(FitSummary fit,
                          std::shared_ptr<const CompiledModel> model,
                          const std::string& folder) {
  FittedModel f;
  f.folder = folder;
  f.model = std::move(model);
  f.values = ParameterValuesFor(*f.model, fit);
  for (const auto& e : fit.estimates) {
    if (e.kind == ParameterKind::kModel && e.free &&
        f.model->FindParameter(e.name) < 0) {
      throw InputError(fit.experiment.model_file, 0, 0,
                       "the model file has no parameter '" + e.name +
                           "', which the fit in " + folder +
                           " estimated: it changed since the fit; fit again");
    }
  }
  f.fit = std::move(fit);
  return f;
}

FittedModel LoadFittedModel(const std::string& folder) {
  FitSummary fit = io::ReadFitFolder(folder);
  const std::string model_file = fit.experiment.model_file;
  std::error_code ec;
  if (!std::filesystem::exists(model_file, ec)) {
    throw InputError(folder + "/fit.json", 0, 0,
                     "the model file of the fit, " + model_file +
                         ", is neither there nor where the fit was written: "
                         "put it back, or fit again");
  }
  auto model = LoadModelFile(model_file);
  std::vector<std::string> notes;
  for (const auto& f : fit.files) {
    if (f.role != "model" && f.role != "model include") continue;
    const std::string now = Sha256OfFile(f.path);
    if (now != f.sha256)
      notes.push_back(f.path + " changed since the fit (SHA-256 " +
                      f.sha256.substr(0, 12) + " then, " + now.substr(0, 12) +
                      " now)");
  }
  FittedModel fitted = FittedModelOf(std::move(fit), std::move(model), folder);
  fitted.notes = std::move(notes);
  return fitted;
}

ModelAtValues LoadModelAtValues(const std::string& model_file,
                                const std::string& fit_folder) {
  ModelAtValues m;
  m.description = model_file;
  if (fit_folder.empty()) {
    m.model = LoadModelFile(model_file);
    for (const auto& p : m.model->definition().parameters)
      m.values.push_back(p.value);
    return m;
  }
  m.fitted = LoadFittedModel(fit_folder);
  m.model = model_file.empty() ? m.fitted->model : LoadModelFile(model_file);
  m.values = ParameterValuesFor(*m.model, m.fitted->fit);
  if (model_file.empty()) m.description = m.fitted->fit.experiment.model_file;
  m.description += " with the estimates of " + fit_folder;
  return m;
}

OperatingPoint OperatingPointOf(const FittedModel& f) {
  const CompiledModel& model = *f.model;
  const int n = model.num_states(), m = model.num_inputs();
  if (model.is_affine()) return ZeroOperatingPoint(model);
  // The identified model flown through each segment from its initial state:
  // its states every `stride` samples (about 200 per segment), and the
  // inputs, give the mean flight condition and the spread about it.
  MeanFlightConditionSums sums(n, m);
  std::vector<double> workspace;
  for (const auto& s : f.fit.segments) {
    if (s.initial_state.size() != n || s.inputs.cols() != m ||
        s.time.size() < 2)
      continue;
    const int samples = static_cast<int>(s.inputs.rows());
    const int stride = std::max(1, samples / 200);
    std::vector<double> x(s.initial_state.data(), s.initial_state.data() + n),
        next(static_cast<size_t>(n));
    for (int k = 0; k < samples; k += stride) {
      Eigen::VectorXd z(n + m);
      for (int i = 0; i < n; ++i) z[i] = x[static_cast<size_t>(i)];
      z.tail(m) = s.inputs.row(k).transpose();
      if (!z.allFinite()) break;
      sums.Add(z);
      const int length = std::min(stride, samples - 1 - k);
      if (length <= 0) break;
      const int bad = SimulateModel(
          model, s.inputs.middleRows(k, length + 1), s.dt,
          f.fit.experiment.fit.interpolation, f.values.data(), x.data(), {},
          workspace, [](Eigen::Index, const double*) {}, next.data());
      if (bad >= 0) break;
      x = next;
    }
  }
  if (sums.count() == 0) {
    throw NumericalError(
        "the fit in " + f.folder +
        " has no time histories to take the mean flight condition from: give "
        "the operating point (--at)");
  }
  return TrimNearMeanCondition(model, f.values, sums.Condition());
}

FittedModes ModesOf(const FittedModel& f, const OperatingPoint& point) {
  FittedModes modes = ModesOfFit(f.fit, *f.model, point.x, point.u);
  modes.linear.description =
      f.model->definition().name + " at the estimates, " + point.description;
  return modes;
}

}  // namespace flightid
