#include "flightid/identify/parameter_layout.h"

#include "flightid/core/error.h"

namespace flightid {

ParameterLayout::ParameterLayout(const Experiment& e,
                                 const ParameterSet& parameters)
    : experiment_(&e), parameters_(parameters.ModelParameters()) {
  FLIGHTID_CHECK(parameters_.size() == e.model->num_parameters());
  for (int i = 0; i < parameters_.size(); ++i) {
    if (parameters_[i].free) shared_.push_back(i);
  }
  for (size_t i = 0; i < e.shifts.size(); ++i) {
    const ChannelShift& shift = e.shifts[i];
    Parameter p;
    p.name = shift.Name();
    p.unit = "s";
    p.kind = ParameterKind::kShift;
    p.index = static_cast<int>(i);
    const int given = parameters.Find(p.name, ParameterKind::kShift);
    p.value = given >= 0 ? parameters[given].value : shift.start;
    p.lower = shift.lower;
    p.upper = shift.upper;
    shifts_.push_back(std::move(p));
  }
  for (const Segment& seg : e.segments) {
    SegmentLayout layout;
    for (int i = 0; i < e.model->num_states(); ++i) {
      if (seg.initial_state_free[static_cast<size_t>(i)])
        layout.free_states.push_back(i);
    }
    layout.bias_outputs = seg.bias_outputs;
    segments_.push_back(std::move(layout));
  }
}

int ParameterLayout::num_local_total() const {
  int n = 0;
  for (const auto& s : segments_) n += s.size();
  return n;
}

std::vector<double> ParameterLayout::SharedStart() const {
  std::vector<double> theta;
  for (int i : shared_) theta.push_back(parameters_[i].value);
  for (const Parameter& p : shifts_) theta.push_back(p.value);
  return theta;
}

std::vector<std::vector<double>> ParameterLayout::LocalStart() const {
  std::vector<std::vector<double>> local(segments_.size());
  for (size_t s = 0; s < segments_.size(); ++s) {
    const Segment& seg = experiment_->segments[s];
    for (int i : segments_[s].free_states)
      local[s].push_back(seg.initial_state[i]);
    local[s].resize(static_cast<size_t>(segments_[s].size()), 0.0);
  }
  return local;
}

std::vector<double> ParameterLayout::ModelValues(const double* shared) const {
  std::vector<double> values = parameters_.ModelValues();
  for (size_t i = 0; i < shared_.size(); ++i)
    values[static_cast<size_t>(shared_[i])] = shared[i];
  return values;
}

std::vector<EstimatedParameter> ParameterLayout::Estimates(
    const double* shared,
    const std::vector<std::vector<double>>& local,
    std::vector<int>* free_indices) const {
  const Experiment& e = *experiment_;
  const ModelDefinition& def = e.model->definition();
  std::vector<EstimatedParameter> estimates;
  for (const Parameter& p : parameters_)
    estimates.push_back(EstimatedParameter::Declared(p));
  free_indices->clear();
  for (size_t i = 0; i < shared_.size(); ++i) {
    estimates[static_cast<size_t>(shared_[i])].value = shared[i];
    free_indices->push_back(shared_[i]);
  }
  for (size_t i = 0; i < shifts_.size(); ++i) {
    EstimatedParameter est = EstimatedParameter::Declared(shifts_[i]);
    est.value = shared[shared_.size() + i];
    free_indices->push_back(static_cast<int>(estimates.size()));
    estimates.push_back(std::move(est));
  }
  const std::vector<std::vector<double>> start = LocalStart();
  for (size_t s = 0; s < segments_.size(); ++s) {
    const SegmentLayout& layout = segments_[s];
    FLIGHTID_CHECK(local[s].size() == static_cast<size_t>(layout.size()));
    size_t c = 0;
    auto add = [&](Parameter p) {
      p.segment = e.segments[s].name;
      EstimatedParameter est = EstimatedParameter::Declared(p);
      est.start = start[s][c];
      est.value = local[s][c];
      ++c;
      free_indices->push_back(static_cast<int>(estimates.size()));
      estimates.push_back(std::move(est));
    };
    for (int i : layout.free_states) {
      Parameter p;
      p.kind = ParameterKind::kInitialState;
      p.name = def.states[static_cast<size_t>(i)].name + "0";
      p.unit = def.states[static_cast<size_t>(i)].DisplayUnit();
      p.index = i;
      add(std::move(p));
    }
    for (int j : layout.bias_outputs) {
      const OutputDeclaration& o = def.outputs[static_cast<size_t>(
          e.fit_outputs[static_cast<size_t>(j)])];
      Parameter p;
      p.kind = ParameterKind::kBias;
      p.name = "bias_" + o.name;
      p.unit = o.DisplayUnit();
      p.index = j;
      add(std::move(p));
    }
  }
  return estimates;
}

}  // namespace flightid
