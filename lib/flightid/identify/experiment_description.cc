// What `flightid check` prints of an experiment
// (flightid/identify/experiment.h, DescribeExperiment): the model's states,
// inputs and fitted outputs with their units, the parameters with their start
// values and bounds, each channel's source, and each segment's sampling and
// initial state.
#include <cstdio>
#include <sstream>

#include "flightid/identify/experiment.h"

namespace flightid {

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
      if (c->estimate_shift) {
        o << ", shift estimated (start " << c->shift << " s)";
      } else if (c->shift != 0.0) {
        o << ", shifted " << c->shift << " s";
      }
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
