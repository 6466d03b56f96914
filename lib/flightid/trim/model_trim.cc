#include "flightid/trim/model_trim.h"

#include <ceres/ceres.h>

#include <cmath>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/names.h"

namespace flightid {

namespace {

struct Conditions {
  const CompiledModel* model;
  const std::vector<double>* parameters;
  std::vector<double> x, u;                // given values
  std::vector<std::pair<bool, int>> free;  // (is_state, index)
  std::vector<int> zero;                   // state indices
  std::vector<std::pair<int, double>> hold;

  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    const T* z = blocks[0];
    const CompiledModel& m = *model;
    std::vector<T> xs, us, p;
    for (double v : x) xs.push_back(T(v));
    for (double v : u) us.push_back(T(v));
    for (double v : *parameters) p.push_back(T(v));
    std::vector<T> w(static_cast<size_t>(m.workspace_size())),
        y(static_cast<size_t>(m.num_outputs())),
        xdot(static_cast<size_t>(m.num_states()));
    for (size_t i = 0; i < free.size(); ++i)
      (free[i].first ? xs : us)[static_cast<size_t>(free[i].second)] = z[i];
    m.InitializeWorkspace(w.data());
    m.Outputs(xs.data(), us.data(), p.data(), w.data(), y.data());
    m.ReadDerivatives(w.data(), xdot.data());
    size_t r = 0;
    for (int i : zero) residual[r++] = xdot[static_cast<size_t>(i)];
    for (const auto& [j, target] : hold)
      residual[r++] = y[static_cast<size_t>(j)] - T(target);
    return true;
  }
};

}  // namespace

TrimOptions::TrimOptions() {
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.function_tolerance = 1e-16;
  solver.gradient_tolerance = 1e-16;
  solver.parameter_tolerance = 1e-14;
  solver.max_num_iterations = 200;
}

bool TrimOptions::IsValid(std::string* why) const {
  if (!(residual_tolerance > 0)) {
    if (why) *why = "residual_tolerance must be positive";
    return false;
  }
  return solver.IsValid(why);
}

TrimSummary TrimModel(const CompiledModel& model,
                      const std::vector<double>& parameters,
                      const TrimOptions& spec) {
  std::string why;
  if (!spec.IsValid(&why)) throw InputError("trim options: " + why);
  const ModelDefinition& d = model.definition();
  std::vector<std::string> names;
  for (const auto& s : d.states) names.push_back(s.name);
  for (const auto& s : d.inputs) names.push_back(s.name);
  auto locate = [&](const std::string& name) -> std::pair<bool, int> {
    if (const int i = model.FindState(name); i >= 0) return {true, i};
    if (const int i = model.FindInput(name); i >= 0) return {false, i};
    throw InputError("trim: '" + name + "' is not a state or input of " +
                     d.name + DidYouMean(name, names));
  };
  Conditions c;
  c.model = &model;
  c.parameters = &parameters;
  c.x.assign(static_cast<size_t>(model.num_states()), 0.0);
  c.u.assign(static_cast<size_t>(model.num_inputs()), 0.0);
  for (const auto& [name, value] : spec.given) {
    const auto [is_state, i] = locate(name);
    (is_state ? c.x : c.u)[static_cast<size_t>(i)] = value;
  }
  for (const auto& name : spec.free) c.free.push_back(locate(name));
  std::vector<std::string> derivatives;
  for (const auto& s : d.states) derivatives.push_back(s.name + "_dot");
  for (const auto& name : spec.zero) {
    int index = -1;
    for (size_t i = 0; i < derivatives.size(); ++i) {
      if (derivatives[i] == name) index = static_cast<int>(i);
    }
    if (index < 0) {
      throw InputError("trim: '" + name + "' is not a state derivative of " +
                       d.name + DidYouMean(name, derivatives));
    }
    c.zero.push_back(index);
  }
  std::vector<std::string> outputs;
  for (const auto& o : d.outputs) outputs.push_back(o.name);
  for (const auto& [name, value] : spec.hold) {
    const int j = model.FindOutput(name);
    if (j < 0) {
      throw InputError("trim: '" + name + "' is not an output of " + d.name +
                       DidYouMean(name, outputs));
    }
    c.hold.push_back({j, value});
  }
  const int conditions = static_cast<int>(c.zero.size() + c.hold.size());
  if (c.free.empty() || conditions == 0) {
    throw InputError(
        "trim: give the free states/inputs and the conditions (derivatives "
        "that vanish, outputs to hold)");
  }
  std::vector<double> z;
  for (const auto& [is_state, i] : c.free)
    z.push_back((is_state ? c.x : c.u)[static_cast<size_t>(i)]);

  ceres::Problem problem;
  auto* cost =
      new ceres::DynamicAutoDiffCostFunction<Conditions, 4>(new Conditions(c));
  cost->AddParameterBlock(static_cast<int>(z.size()));
  cost->SetNumResiduals(conditions);
  problem.AddResidualBlock(cost, nullptr, z.data());
  ceres::Solver::Summary summary;
  ceres::Solve(spec.solver, &problem, &summary);

  TrimSummary result;
  result.state_solved.assign(static_cast<size_t>(model.num_states()), false);
  result.input_solved.assign(static_cast<size_t>(model.num_inputs()), false);
  for (const auto& [is_state, i] : c.free)
    (is_state ? result.state_solved
              : result.input_solved)[static_cast<size_t>(i)] = true;
  result.x = c.x, result.u = c.u;
  for (size_t i = 0; i < c.free.size(); ++i) {
    (c.free[i].first ? result.x
                     : result.u)[static_cast<size_t>(c.free[i].second)] = z[i];
  }
  std::vector<double> w(static_cast<size_t>(model.workspace_size()));
  result.xdot.resize(static_cast<size_t>(model.num_states()));
  result.y.resize(static_cast<size_t>(model.num_outputs()));
  model.InitializeWorkspace(w.data());
  model.Outputs(result.x.data(), result.u.data(), parameters.data(), w.data(),
                result.y.data());
  model.ReadDerivatives(w.data(), result.xdot.data());
  double sum = 0;
  for (int i : c.zero) sum += std::pow(result.xdot[static_cast<size_t>(i)], 2);
  for (const auto& [j, target] : c.hold)
    sum += std::pow(result.y[static_cast<size_t>(j)] - target, 2);
  result.residual_norm = std::sqrt(sum);
  result.iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable() || !std::isfinite(sum)) {
    result.termination = TrimTermination::kFailure;
    result.message = "the solver failed: " + summary.message;
  } else if (result.residual_norm > spec.residual_tolerance) {
    result.termination = TrimTermination::kNotTrimmed;
    result.message = "no trim found (residual " +
                     FormatNumber("%.3g", result.residual_norm) + " > " +
                     FormatNumber("%.1g", spec.residual_tolerance) +
                     "): change the start values (given) or the free "
                     "variables";
  } else {
    result.termination = TrimTermination::kTrimmed;
    result.message = "trimmed (residual " +
                     FormatNumber("%.3g", result.residual_norm) + " SI)";
  }
  return result;
}

std::string FormatTrim(const CompiledModel& model, const TrimSummary& t) {
  const ModelDefinition& d = model.definition();
  std::string text;
  char b[160];
  auto row = [&](const DeclaredQuantity& q, double v, const char* kind,
                 bool solved) {
    std::snprintf(b, sizeof(b), "  %-8s %-10s %16.9g  %-8s %s\n", kind,
                  q.name.c_str(), v, q.DisplayUnit().c_str(),
                  solved ? "(solved)" : "");
    text += b;
  };
  for (size_t i = 0; i < d.states.size(); ++i)
    row(d.states[i], t.x[i], "state", t.state_solved[i]);
  for (size_t i = 0; i < d.inputs.size(); ++i)
    row(d.inputs[i], t.u[i], "input", t.input_solved[i]);
  for (size_t i = 0; i < d.outputs.size(); ++i)
    row(d.outputs[i], t.y[i], "output", false);
  return text;
}

std::string OperatingPointTable(const CompiledModel& model,
                                const TrimSummary& t,
                                const std::string& source) {
  const ModelDefinition& d = model.definition();
  CsvWriter csv;
  csv.Text("name").Text("value").Text("unit").Text("note").EndRow();
  csv.Comment("trim of " + source + " (flightid trim), residual " +
              FormatNumber("%.3g", t.residual_norm) + " SI");
  for (size_t i = 0; i < d.states.size(); ++i)
    csv.Text(d.states[i].name)
        .Number(t.x[i], "%.17g")
        .Text(d.states[i].DisplayUnit())
        .Text("state")
        .EndRow();
  for (size_t i = 0; i < d.inputs.size(); ++i)
    csv.Text(d.inputs[i].name)
        .Number(t.u[i], "%.17g")
        .Text(d.inputs[i].DisplayUnit())
        .Text("input")
        .EndRow();
  return csv.Release();
}

}  // namespace flightid
