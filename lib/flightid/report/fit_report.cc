#include "flightid/report/fit_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "flightid/core/json_writer.h"

namespace flightid {

namespace {
std::string Num(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.12g", v);
  return buf;
}
std::string Quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

void WriteFitMetrics(JsonWriter& j, const OutputFit& f) {
  j.BeginObject()
      .Field("segment", f.segment)
      .Field("output", f.output)
      .Field("unit", f.unit)
      .Field("samples", f.samples)
      .Field("rms", f.rms)
      .Field("theil", f.theil)
      .Field("r_squared", f.r_squared)
      .Field("whiteness_lags_outside", f.whiteness_outside)
      .Field("lags", f.lags)
      .Field("max_input_correlation", f.max_input_correlation)
      .Field("most_correlated_input", f.most_correlated_input)
      .Field("correlation_bound", f.correlation_bound)
      .EndObject();
}

std::string PredictionJson(const Experiment& e,
                           const std::string& fit_dir,
                           const PredictionSummary& p) {
  JsonWriter j;
  j.BeginObject()
      .Field("experiment", e.spec.path)
      .Field("parameters_from", fit_dir);
  j.Key("parameters_not_given").BeginArray();
  for (const auto& n : p.parameters_not_given) j.String(n);
  j.EndArray();
  j.Key("fits").BeginArray();
  for (const auto& f : p.fits) WriteFitMetrics(j, f);
  j.EndArray().EndObject();
  return j.str();
}

std::string EstimatesCsv(const OutputErrorSummary& s) {
  std::ostringstream o;
  o << "name,kind,segment,value,unit,standard_error,corrected_standard_error,"
       "start,status,identifiable,at_bound\n";
  for (const auto& e : s.estimates) {
    o << Quote(e.name) << "," << e.kind << "," << Quote(e.segment) << ","
      << Num(e.value) << "," << Quote(e.unit) << "," << Num(e.standard_error)
      << "," << Num(e.corrected_standard_error) << "," << Num(e.start) << ","
      << (e.free ? "free" : "fixed") << "," << (e.identifiable ? "yes" : "no")
      << "," << (e.at_bound ? "yes" : "no") << "\n";
  }
  return o.str();
}

std::string FitJson(const Experiment& e, const OutputErrorSummary& s) {
  JsonWriter j;
  j.BeginObject();
  j.Field("experiment", e.spec.path)
      .Field("model_file", e.spec.model_file)
      .Field("model", e.model->definition().name)
      .Field("method", s.method);
  j.Field("converged", s.converged)
      .Field("termination", s.termination)
      .Field("relaxations", s.relaxations)
      .Field("solver_iterations", s.solver_iterations)
      .Field("wall_time_s", s.wall_time_s)
      .Field("usable", s.IsSolutionUsable())
      .Field("robust_loss", s.robust_loss)
      .Field("downweighted_fraction", s.downweighted_fraction);
  j.Key("estimates").BeginArray();
  for (const auto& p : s.estimates) {
    j.BeginObject()
        .Field("name", p.name)
        .Field("kind", p.kind)
        .Field("segment", p.segment)
        .Field("value", p.value)
        .Field("unit", p.unit)
        .Field("standard_error", p.standard_error)
        .Field("corrected_standard_error", p.corrected_standard_error)
        .Field("start", p.start)
        .Field("free", p.free)
        .Field("identifiable", p.identifiable)
        .Field("at_bound", p.at_bound)
        .EndObject();
  }
  j.EndArray();
  j.Key("correlation").BeginObject();
  j.Key("names").BeginArray();
  for (int i : s.free_indices) {
    const auto& p = s.estimates[static_cast<size_t>(i)];
    j.String(p.segment.empty() ? p.name : p.name + "@" + p.segment);
  }
  j.EndArray();
  j.Key("matrix").BeginArray();
  for (Eigen::Index r = 0; r < s.correlation.rows(); ++r) {
    j.BeginArray();
    for (Eigen::Index c = 0; c < s.correlation.cols(); ++c)
      j.Number(s.correlation(r, c));
    j.EndArray();
  }
  j.EndArray().EndObject();
  j.Key("noise_covariance").BeginArray();
  for (Eigen::Index k = 0; k < s.noise_variance.size(); ++k) {
    j.BeginObject()
        .Field("output", s.output_names[static_cast<size_t>(k)])
        .Field("variance", s.noise_variance[k])
        .Field("unit", "(" + s.output_units[static_cast<size_t>(k)] + ")^2")
        .EndObject();
  }
  j.EndArray();
  j.Key("history").BeginArray();
  for (const auto& h : s.history) {
    j.BeginObject()
        .Field("solver_iterations", h.solver_iterations)
        .Field("rejected_steps", h.rejected_steps)
        .Field("cost", h.cost)
        .Field("det_R", h.det_r)
        .EndObject();
  }
  j.EndArray();
  j.Key("fits").BeginArray();
  for (const auto& f : s.fits) WriteFitMetrics(j, f);
  j.EndArray();
  j.Key("channels").BeginArray();
  for (const auto& c : e.spec.channels) {
    j.BeginObject()
        .Field("model_name", c.model_name)
        .Field("column", c.column)
        .Field("expression", c.expression)
        .Field("unit", c.unit_text.empty() ? std::string("SI") : c.unit_text)
        .Field("shift_s", c.shift)
        .EndObject();
  }
  j.EndArray();
  j.Key("segments").BeginArray();
  for (const auto& seg : e.segments) {
    j.BeginObject()
        .Field("name", seg.name)
        .Field("file", seg.file)
        .Field("samples", seg.samples())
        .Field("dt_s", seg.dt)
        .Field("t_begin_s", seg.time.front())
        .Field("t_end_s", seg.time.back())
        .EndObject();
  }
  j.EndArray();
  j.Key("notes").BeginArray();
  for (const auto& n : e.notes) j.String(n);
  j.EndArray();
  j.Key("warnings").BeginArray();
  for (const auto& w : s.warnings) j.String(w);
  j.EndArray().EndObject();
  return j.str();
}

std::string TimeHistoriesCsv(const Experiment& e, const OutputErrorSummary& s) {
  std::ostringstream o;
  const ModelDefinition& m = e.model->definition();
  o << "segment,time_s";
  for (const auto& u : m.inputs)
    o << "," << Quote(u.name + " [" + u.DisplayUnit() + "]");
  for (size_t j = 0; j < s.output_names.size(); ++j) {
    const std::string suffix =
        "_" + s.output_names[j] + " [" + s.output_units[j] + "]";
    o << "," << Quote("measured" + suffix) << "," << Quote("model" + suffix)
      << "," << Quote("residual" + suffix);
  }
  o << "\n";
  for (size_t seg = 0; seg < e.segments.size(); ++seg) {
    const Segment& g = e.segments[seg];
    for (int k = 0; k < g.samples(); ++k) {
      o << seg + 1 << "," << Num(g.time[static_cast<size_t>(k)]);
      for (int i = 0; i < g.inputs.cols(); ++i) o << "," << Num(g.inputs(k, i));
      for (Eigen::Index j = 0; j < g.measured.cols(); ++j) {
        const double z = g.measured(k, j), y = s.model_outputs[seg](k, j);
        o << "," << Num(z) << "," << Num(y) << "," << Num(z - y);
      }
      o << "\n";
    }
  }
  return o.str();
}

}  // namespace flightid
