#include "flightid/io/fit_files.h"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/core/json_writer.h"
#include "flightid/core/output_set.h"
#include "flightid/io/flight_log.h"

namespace flightid::io {

namespace fs = std::filesystem;

std::string PathRelativeTo(const std::string& path, const std::string& folder) {
  if (path.empty()) return path;
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec).lexically_normal();
  const fs::path f =
      fs::absolute(folder.empty() ? "." : folder, ec).lexically_normal();
  const fs::path relative = p.lexically_relative(f);
  return relative.empty() ? p.string() : relative.string();
}

std::string AbsoluteFolder(const std::string& folder) {
  std::error_code ec;
  return fs::absolute(folder.empty() ? "." : folder, ec)
      .lexically_normal()
      .string();
}

std::string ResolveInFolder(const std::string& path,
                            const std::string& folder,
                            const std::string& written_in) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  // Absolute, so what a report prints names the file from anywhere.
  std::error_code ec;
  const std::string here =
      (fs::path(AbsoluteFolder(folder)) / path).lexically_normal().string();
  if (written_in.empty() || fs::exists(here, ec)) return here;
  const std::string there =
      (fs::path(written_in) / path).lexically_normal().string();
  return fs::exists(there, ec) ? there : here;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kFormat = "flightid fit 2";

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

void WriteMatrix(JsonWriter& j,
                 const std::string& key,
                 const std::vector<std::string>& names,
                 const Eigen::MatrixXd& m) {
  j.Key(key).BeginObject();
  j.Key("names").BeginArray();
  for (const auto& n : names) j.String(n);
  j.EndArray();
  j.Key("matrix").BeginArray();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    j.BeginArray();
    for (Eigen::Index c = 0; c < m.cols(); ++c) j.Number(m(r, c));
    j.EndArray();
  }
  j.EndArray().EndObject();
}

void WriteOptions(JsonWriter& j, const FitOptions& o) {
  j.Key("options").BeginObject();
  j.Field("method", ToString(o.method))
      .Field("start_values", ToString(o.start_values));
  j.Key("outputs").BeginArray();
  for (const auto& s : o.outputs) j.String(s);
  j.EndArray();
  j.Field("initial_state", ToString(o.initial_state))
      .Field("estimate_noise", o.estimate_noise);
  j.Key("noise_variance").BeginObject();
  for (const auto& [name, v] : o.noise_variance) j.Field(name, v);
  j.EndObject();
  j.Key("biases").BeginArray();
  for (const auto& s : o.biases) j.String(s);
  j.EndArray();
  j.Field("interpolation", ToString(o.interpolation))
      .Field("max_iterations", o.max_iterations)
      .Field("convergence", o.convergence)
      .Field("resample_hz", o.resample_hz)
      .Field("robust_loss", ToString(o.robust_loss))
      .Field("robust_scale", o.robust_scale)
      .Field("f_in", o.f_in)
      .Field("f_out", o.f_out)
      .Field("multiple_shooting", ToString(o.multiple_shooting))
      .Field("shooting_interval_s", o.shooting_interval_s)
      .Field("cross_check", o.cross_check);
  // Frequency-domain analysis.
  j.Field("band_min_hz", o.band_min_hz)
      .Field("band_max_hz", o.band_max_hz)
      .Field("frequency_spacing_hz", o.frequency_spacing_hz);
  // Filter error.
  j.Key("process_noise").BeginArray();
  for (const auto& s : o.process_noise) j.String(s);
  j.EndArray();
  j.Key("process_noise_start").BeginObject();
  for (const auto& [name, v] : o.process_noise_start) j.Field(name, v);
  j.EndObject();
  j.Field("process_noise_fixed", o.process_noise_fixed);
  j.EndObject();
}

// Reading: the values of a JSON document parsed by yaml-cpp (JSON is YAML
// flow style).
double D(const YAML::Node& n) {
  if (!n || n.IsNull() || n.Scalar() == "null") return kNaN;
  return n.as<double>();
}
std::string S(const YAML::Node& n) {
  return n && !n.IsNull() ? n.as<std::string>() : "";
}
std::vector<std::string> Strings(const YAML::Node& n) {
  std::vector<std::string> v;
  for (const auto& x : n) v.push_back(x.as<std::string>());
  return v;
}
template <typename E>
E Enum(const YAML::Node& n, E fallback) {
  E v = fallback;
  if (n && !FromString(S(n), &v)) v = fallback;
  return v;
}

YAML::Node LoadJsonFile(const std::string& path, const std::string& folder) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(
        path, 0, 0,
        "cannot read the fit result (run 'flightid fit ... --out=" + folder +
            "' first)");
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1,
                     "malformed fit result: " + e.msg);
  }
}

FitOptions ReadOptions(const YAML::Node& n) {
  FitOptions o;
  if (!n || !n.IsMap()) return o;
  o.method = Enum(n["method"], o.method);
  o.start_values = Enum(n["start_values"], o.start_values);
  o.outputs = Strings(n["outputs"]);
  o.initial_state = Enum(n["initial_state"], o.initial_state);
  o.estimate_noise = n["estimate_noise"].as<bool>();
  for (const auto& kv : n["noise_variance"])
    o.noise_variance[kv.first.as<std::string>()] = D(kv.second);
  o.biases = Strings(n["biases"]);
  o.interpolation = Enum(n["interpolation"], o.interpolation);
  o.max_iterations = n["max_iterations"].as<int>();
  o.convergence = D(n["convergence"]);
  o.resample_hz = D(n["resample_hz"]);
  o.robust_loss = Enum(n["robust_loss"], o.robust_loss);
  o.robust_scale = D(n["robust_scale"]);
  o.f_in = D(n["f_in"]);
  o.f_out = D(n["f_out"]);
  o.multiple_shooting = Enum(n["multiple_shooting"], o.multiple_shooting);
  o.shooting_interval_s = D(n["shooting_interval_s"]);
  if (n["cross_check"]) o.cross_check = n["cross_check"].as<bool>();
  // Frequency-domain analysis (absent in fits of earlier versions: none).
  for (auto [key, value] :
       {std::pair{"band_min_hz", &o.band_min_hz},
        std::pair{"band_max_hz", &o.band_max_hz},
        std::pair{"frequency_spacing_hz", &o.frequency_spacing_hz}}) {
    if (n[key]) *value = D(n[key]);
  }
  // Filter error (absent from the fits of other methods' versions).
  if (n["process_noise"]) o.process_noise = Strings(n["process_noise"]);
  for (const auto& kv : n["process_noise_start"])
    o.process_noise_start[kv.first.as<std::string>()] = D(kv.second);
  if (n["process_noise_fixed"])
    o.process_noise_fixed = n["process_noise_fixed"].as<bool>();
  return o;
}

FitSummary ParseFitJson(const YAML::Node& root, const std::string& folder) {
  FitSummary s;
  // The folder's files are named relative to it; a folder moved away from
  // them finds them where the fit wrote it ("written_in").
  const std::string written_in = S(root["written_in"]);
  auto resolve = [&](const YAML::Node& n) {
    return ResolveInFolder(S(n), folder, written_in);
  };
  const std::string format = S(root["format"]);
  if (format != kFormat) {
    throw InputError(folder + "/fit.json", 0, 0,
                     "written by another version of flightid (format '" +
                         format + "', this one reads '" + kFormat +
                         "'): run the fit again");
  }
  s.version = S(root["version"]);
  s.date = S(root["date"]);  // "" in the fit.json of earlier versions
  s.command_line = S(root["command_line"]);
  s.model_name = S(root["model"]);
  s.method = Enum(root["method"], s.method);
  s.termination = Enum(root["termination"], s.termination);
  s.message = S(root["message"]);
  s.relaxations = root["relaxations"].as<int>();
  s.solver_iterations = root["solver_iterations"].as<int>();
  s.wall_time_s = D(root["wall_time_s"]);
  s.robust_loss = Enum(root["robust_loss"], s.robust_loss);
  s.downweighted_fraction = D(root["downweighted_fraction"]);
  for (const auto& e : root["estimates"]) {
    EstimatedParameter p;
    p.name = S(e["name"]);
    p.kind = Enum(e["kind"], ParameterKind::kModel);
    p.segment = S(e["segment"]);
    p.index = e["index"] ? e["index"].as<int>() : -1;
    p.value = D(e["value"]);
    p.unit = S(e["unit"]);
    p.standard_error = D(e["standard_error"]);
    p.corrected_standard_error = D(e["corrected_standard_error"]);
    p.start = D(e["start"]);
    p.free = e["free"].as<bool>();
    p.identifiable = e["identifiable"].as<bool>();
    p.at_bound = e["at_bound"].as<bool>();
    if (e["lower"]) p.lower = D(e["lower"]);
    if (e["upper"]) p.upper = D(e["upper"]);
    if (e["prior_mean"]) {
      p.prior_mean = D(e["prior_mean"]);
      p.prior_sigma = D(e["prior_sigma"]);
    }
    s.estimates.push_back(p);
  }
  const std::vector<std::string> names = Strings(root["covariance"]["names"]);
  for (const auto& name : names) {
    int index = -1;
    for (size_t i = 0; i < s.estimates.size(); ++i) {
      if (s.estimates[i].Label() == name) index = static_cast<int>(i);
    }
    if (index < 0) {
      throw InputError(folder + "/fit.json", 0, 0,
                       "the covariance names '" + name +
                           "', which is not an estimate: the file is damaged; "
                           "run the fit again");
    }
    s.free_indices.push_back(index);
  }
  const Eigen::Index k = static_cast<Eigen::Index>(names.size());
  s.covariance = Eigen::MatrixXd::Constant(k, k, kNaN);
  Eigen::Index r = 0;
  for (const auto& row : root["covariance"]["matrix"]) {
    Eigen::Index c = 0;
    for (const auto& v : row) {
      if (r < k && c < k) s.covariance(r, c) = D(v);
      ++c;
    }
    ++r;
  }
  for (const auto& o : root["outputs"]) {
    s.output_names.push_back(S(o["name"]));
    s.output_units.push_back(S(o["unit"]));
  }
  for (const auto& o : root["inputs"]) {
    s.input_names.push_back(S(o["name"]));
    s.input_units.push_back(S(o["unit"]));
  }
  s.noise_variance.resize(static_cast<Eigen::Index>(s.output_names.size()));
  Eigen::Index j = 0;
  for (const auto& n : root["noise_covariance"]) {
    if (j < s.noise_variance.size()) s.noise_variance[j++] = D(n["variance"]);
  }
  for (const auto& h : root["history"]) {
    RelaxationStep step;
    step.solver_iterations = h["solver_iterations"].as<int>();
    step.rejected_steps = h["rejected_steps"].as<int>();
    step.cost = D(h["cost"]);
    step.det_r = D(h["det_R"]);
    s.history.push_back(step);
  }
  for (const auto& f : root["fits"]) {
    OutputFit m;
    m.segment = S(f["segment"]);
    m.output = S(f["output"]);
    m.unit = S(f["unit"]);
    m.samples = f["samples"].as<int>();
    m.rms = D(f["rms"]);
    m.theil = D(f["theil"]);
    m.r_squared = D(f["r_squared"]);
    m.whiteness_outside = D(f["whiteness_lags_outside"]);
    m.lags = f["lags"].as<int>();
    m.max_input_correlation = D(f["max_input_correlation"]);
    m.most_correlated_input = S(f["most_correlated_input"]);
    m.correlation_bound = D(f["correlation_bound"]);
    s.fits.push_back(m);
  }
  for (const auto& seg : root["segments"]) {
    SegmentTimeHistory t;
    t.name = S(seg["name"]);
    t.file = resolve(seg["file"]);
    t.dt = D(seg["dt_s"]);
    std::vector<double> x0;
    for (const auto& v : seg["initial_state"]) x0.push_back(D(v));
    t.initial_state = Eigen::Map<const Eigen::VectorXd>(
        x0.data(), static_cast<Eigen::Index>(x0.size()));
    s.segments.push_back(t);
  }
  s.notes = Strings(root["notes"]);
  s.warnings = Strings(root["warnings"]);
  // The experiment as used.
  ExperimentSpec& x = s.experiment;
  x.path = resolve(root["experiment"]);
  x.model_file = resolve(root["model_file"]);
  x.time_column = S(root["time_column"]);
  for (const auto& c : root["channels"]) {
    ChannelSpec ch;
    ch.model_name = S(c["model_name"]);
    ch.column = S(c["column"]);
    ch.expression = S(c["expression"]);
    ch.unit_text = S(c["unit"]) == "SI" ? "" : S(c["unit"]);
    ch.to_si = c["to_si"] ? D(c["to_si"]) : 1.0;
    ch.shift = D(c["shift_s"]);
    ch.estimate_shift = c["shift_estimated"] && c["shift_estimated"].as<bool>();
    x.channels.push_back(ch);
  }
  for (const auto& d : root["data"]) {
    DataSpec item;
    item.name = S(d["name"]);
    item.file = resolve(d["file"]);
    if (d["window"] && d["window"].IsSequence() && d["window"].size() == 2) {
      item.window_begin = D(d["window"][0]);
      item.window_end = D(d["window"][1]);
    }
    for (const auto& kv : d["initial_state"])
      item.initial_state[kv.first.as<std::string>()] = D(kv.second);
    x.data.push_back(item);
  }
  x.fit = ReadOptions(root["options"]);
  for (const auto& f : root["files"]) {
    s.files.push_back({S(f["role"]), resolve(f["path"]), S(f["sha256"])});
  }
  return s;
}

}  // namespace

std::string EstimatesCsv(const FitSummary& s) {
  CsvWriter csv;
  for (const char* h : {"name", "kind", "segment", "value", "unit",
                        "standard_error", "corrected_standard_error", "start",
                        "status", "identifiable", "at_bound"})
    csv.Text(h);
  csv.EndRow();
  for (const auto& e : s.estimates) {
    csv.Text(e.name)
        .Text(ToString(e.kind))
        .Text(e.segment)
        .Number(e.value)
        .Text(e.unit)
        .Number(e.standard_error)
        .Number(e.corrected_standard_error)
        .Number(e.start)
        .Text(e.free ? "free" : "fixed")
        .Text(e.identifiable ? "yes" : "no")
        .Text(e.at_bound ? "yes" : "no")
        .EndRow();
  }
  return csv.Release();
}

std::string FitJson(const FitSummary& s, const std::string& folder) {
  auto rel = [&](const std::string& p) { return PathRelativeTo(p, folder); };
  JsonWriter j;
  j.BeginObject();
  j.Field("format", kFormat)
      .Field("version", s.version)
      .Field("date", s.date)
      .Field("command_line", s.command_line)
      .Field("written_in", AbsoluteFolder(folder))
      .Field("experiment", rel(s.experiment.path))
      .Field("model_file", rel(s.experiment.model_file))
      .Field("model", s.model_name)
      .Field("method", ToString(s.method));
  j.Field("converged", s.converged())
      .Field("termination", ToString(s.termination))
      .Field("message", s.message)
      .Field("relaxations", s.relaxations)
      .Field("solver_iterations", s.solver_iterations)
      .Field("wall_time_s", s.wall_time_s)
      .Field("usable", s.IsSolutionUsable())
      .Field("robust_loss", ToString(s.robust_loss))
      .Field("downweighted_fraction", s.downweighted_fraction);
  j.Key("estimates").BeginArray();
  for (const auto& p : s.estimates) {
    j.BeginObject()
        .Field("name", p.name)
        .Field("kind", ToString(p.kind))
        .Field("segment", p.segment)
        .Field("index", p.index)
        .Field("value", p.value)
        .Field("unit", p.unit)
        .Field("standard_error", p.standard_error)
        .Field("corrected_standard_error", p.corrected_standard_error)
        .Field("start", p.start)
        .Field("free", p.free)
        .Field("identifiable", p.identifiable)
        .Field("at_bound", p.at_bound);
    if (p.lower) j.Field("lower", *p.lower);
    if (p.upper) j.Field("upper", *p.upper);
    if (p.prior_mean)
      j.Field("prior_mean", *p.prior_mean).Field("prior_sigma", *p.prior_sigma);
    j.EndObject();
  }
  j.EndArray();
  std::vector<std::string> names;
  for (int i : s.free_indices)
    names.push_back(s.estimates[static_cast<size_t>(i)].Label());
  WriteMatrix(j, "covariance", names, s.covariance);
  WriteMatrix(j, "correlation", names, s.Correlation());
  j.Key("outputs").BeginArray();
  for (size_t k = 0; k < s.output_names.size(); ++k)
    j.BeginObject()
        .Field("name", s.output_names[k])
        .Field("unit", s.output_units[k])
        .EndObject();
  j.EndArray();
  j.Key("inputs").BeginArray();
  for (size_t k = 0; k < s.input_names.size(); ++k)
    j.BeginObject()
        .Field("name", s.input_names[k])
        .Field("unit", s.input_units[k])
        .EndObject();
  j.EndArray();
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
  j.Field("time_column", s.experiment.time_column);
  j.Key("channels").BeginArray();
  for (const auto& c : s.experiment.channels) {
    j.BeginObject()
        .Field("model_name", c.model_name)
        .Field("column", c.column)
        .Field("expression", c.expression)
        .Field("unit", c.unit_text.empty() ? std::string("SI") : c.unit_text)
        .Field("to_si", c.to_si)
        .Field("shift_s", c.shift);
    // An estimated shift: shift_s is its start, the estimate is with the
    // other estimates (kind "shift").
    if (c.estimate_shift) j.Field("shift_estimated", true);
    j.EndObject();
  }
  j.EndArray();
  j.Key("data").BeginArray();
  for (const auto& d : s.experiment.data) {
    j.BeginObject().Field("name", d.name).Field("file", rel(d.file));
    if (d.window_begin && d.window_end) {
      j.Key("window").BeginArray();
      j.Number(*d.window_begin).Number(*d.window_end);
      j.EndArray();
    }
    j.Key("initial_state").BeginObject();
    for (const auto& [name, v] : d.initial_state) j.Field(name, v);
    j.EndObject().EndObject();
  }
  j.EndArray();
  WriteOptions(j, s.experiment.fit);
  j.Key("segments").BeginArray();
  for (const auto& seg : s.segments) {
    j.BeginObject()
        .Field("name", seg.name)
        .Field("file", rel(seg.file))
        .Field("samples", seg.samples())
        .Field("dt_s", seg.dt)
        .Field("t_begin_s", seg.time.empty() ? kNaN : seg.time.front())
        .Field("t_end_s", seg.time.empty() ? kNaN : seg.time.back());
    j.Key("initial_state").BeginArray();
    for (Eigen::Index i = 0; i < seg.initial_state.size(); ++i)
      j.Number(seg.initial_state[i]);
    j.EndArray().EndObject();
  }
  j.EndArray();
  j.Key("files").BeginArray();
  for (const auto& f : s.files) {
    j.BeginObject()
        .Field("role", f.role)
        .Field("path", rel(f.path))
        .Field("sha256", f.sha256)
        .EndObject();
  }
  j.EndArray();
  j.Key("notes").BeginArray();
  for (const auto& n : s.notes) j.String(n);
  j.EndArray();
  j.Key("warnings").BeginArray();
  for (const auto& w : s.warnings) j.String(w);
  j.EndArray().EndObject();
  return j.str();
}

std::string TimeHistoriesCsv(const FitSummary& s) {
  CsvWriter csv;
  csv.Text("segment").Text("time_s");
  for (size_t i = 0; i < s.input_names.size(); ++i)
    csv.Text(s.input_names[i] + " [" + s.input_units[i] + "]");
  for (size_t j = 0; j < s.output_names.size(); ++j) {
    const std::string suffix =
        "_" + s.output_names[j] + " [" + s.output_units[j] + "]";
    csv.Text("measured" + suffix)
        .Text("model" + suffix)
        .Text("residual" + suffix);
  }
  csv.EndRow();
  for (size_t seg = 0; seg < s.segments.size(); ++seg) {
    const SegmentTimeHistory& g = s.segments[seg];
    for (int k = 0; k < g.samples(); ++k) {
      csv.Int(static_cast<long long>(seg + 1))
          .Number(g.time[static_cast<size_t>(k)]);
      for (Eigen::Index i = 0; i < g.inputs.cols(); ++i)
        csv.Number(g.inputs(k, i));
      for (Eigen::Index j = 0; j < g.measured.cols(); ++j) {
        const double z = g.measured(k, j), y = g.model(k, j);
        csv.Number(z).Number(y).Number(z - y);
      }
      csv.EndRow();
    }
  }
  return csv.Release();
}

FitSummary ReadFitJson(const std::string& folder) {
  const std::string path = folder + "/fit.json";
  const YAML::Node root = LoadJsonFile(path, folder);
  try {
    FitSummary fit = ParseFitJson(root, folder);
    // The files the fit was made from are inputs of whatever is made from
    // it: no output of validate, predict, report, batch, simulate
    // --parameters, ... may replace them (flightid/core/inputs_read.h).
    for (const auto& f : fit.files) NoteInputRead(f.path);
    return fit;
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1,
                     "malformed fit result: " + e.msg);
  }
}

FitSummary ReadFitFolder(const std::string& folder) {
  // A folder with the record of its set (flightid/core/output_set.h) must
  // match it: no file missing or of another size (a folder of a flightid
  // that wrote no record is read as it is).
  struct stat st;
  if (::stat((folder + "/" + kOutputSetRecordName).c_str(), &st) == 0)
    OpenOutputFolder(folder, {"fit.json", "timehistories.csv"});
  FitSummary s = ReadFitJson(folder);
  const std::string path = folder + "/timehistories.csv";
  const FlightLog th = ReadFlightLog(path);
  auto column = [&](const std::string& name) {
    const int c = th.Find(name);
    if (c < 0)
      throw InputError(path, 1, 0,
                       "no column '" + name +
                           "': the time histories do not belong to fit.json; "
                           "run the fit again");
    return static_cast<size_t>(c);
  };
  const size_t seg_col = column("segment"), time_col = column("time_s");
  std::vector<size_t> inputs, measured, model;
  for (size_t i = 0; i < s.input_names.size(); ++i)
    inputs.push_back(column(s.input_names[i] + " [" + s.input_units[i] + "]"));
  for (size_t j = 0; j < s.output_names.size(); ++j) {
    const std::string suffix =
        "_" + s.output_names[j] + " [" + s.output_units[j] + "]";
    measured.push_back(column("measured" + suffix));
    model.push_back(column("model" + suffix));
  }
  std::vector<std::vector<size_t>> rows(s.segments.size());
  for (size_t r = 0; r < th.rows(); ++r) {
    const double g = th.data[seg_col][r];
    if (!(g >= 1 && g <= static_cast<double>(s.segments.size())) ||
        g != std::floor(g)) {
      throw InputError(path, th.line_of_row[r], 1,
                       "segment number " + FormatNumber("%g", g) +
                           " is not one of fit.json's " +
                           std::to_string(s.segments.size()) + " segments");
    }
    rows[static_cast<size_t>(g) - 1].push_back(r);
  }
  for (size_t seg = 0; seg < s.segments.size(); ++seg) {
    SegmentTimeHistory& t = s.segments[seg];
    const auto& rs = rows[seg];
    const Eigen::Index n = static_cast<Eigen::Index>(rs.size());
    t.inputs.resize(n, static_cast<Eigen::Index>(inputs.size()));
    t.measured.resize(n, static_cast<Eigen::Index>(measured.size()));
    t.model.resize(n, static_cast<Eigen::Index>(model.size()));
    t.time.clear();
    for (Eigen::Index k = 0; k < n; ++k) {
      const size_t r = rs[static_cast<size_t>(k)];
      t.time.push_back(th.data[time_col][r]);
      for (size_t i = 0; i < inputs.size(); ++i)
        t.inputs(k, static_cast<Eigen::Index>(i)) = th.data[inputs[i]][r];
      for (size_t j = 0; j < measured.size(); ++j) {
        t.measured(k, static_cast<Eigen::Index>(j)) = th.data[measured[j]][r];
        t.model(k, static_cast<Eigen::Index>(j)) = th.data[model[j]][r];
      }
    }
  }
  return s;
}

std::optional<ValidationRequest> ReadValidationRequest(
    const std::string& folder) {
  const std::string path = folder + "/validation.json";
  if (!fs::exists(path)) return std::nullopt;
  const YAML::Node root = LoadJsonFile(path, folder);
  try {
    ValidationRequest r;
    r.reference =
        ResolveInFolder(S(root["reference"]), folder, S(root["written_in"]));
    r.sigma_limit = D(root["sigma_limit"]);
    return r;
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1,
                     "malformed validation result: " + e.msg);
  }
}

std::optional<std::string> ReadPredictionRequest(const std::string& folder) {
  const std::string path = folder + "/prediction.json";
  if (!fs::exists(path)) return std::nullopt;
  const YAML::Node root = LoadJsonFile(path, folder);
  try {
    return ResolveInFolder(S(root["experiment"]), folder,
                           S(root["written_in"]));
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1,
                     "malformed prediction result: " + e.msg);
  }
}

std::string PredictionJson(const std::string& experiment,
                           const std::vector<std::string>& not_given,
                           const std::vector<OutputFit>& fits,
                           const std::string& folder) {
  JsonWriter j;
  j.BeginObject()
      .Field("written_in", AbsoluteFolder(folder))
      .Field("experiment", PathRelativeTo(experiment, folder))
      .Field("parameters_from", ".");
  j.Key("parameters_not_given").BeginArray();
  for (const auto& n : not_given) j.String(n);
  j.EndArray();
  j.Key("fits").BeginArray();
  for (const auto& f : fits) WriteFitMetrics(j, f);
  j.EndArray().EndObject();
  return j.str();
}

}  // namespace flightid::io
