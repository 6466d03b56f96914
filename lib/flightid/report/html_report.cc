#include "flightid/report/html_report.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/io/flight_log.h"
#include "flightid/io/model_file.h"
#include "flightid/report/svg_plot.h"

namespace flightid {

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                         "#9467bd", "#ff7f0e", "#8c564b"};

std::string Num(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "&ndash;";
  char b[48];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

double D(const YAML::Node& n) {
  if (!n || n.IsNull() || n.Scalar() == "null") return std::nan("");
  return n.as<double>();
}
std::string S(const YAML::Node& n) {
  return n && !n.IsNull() ? n.as<std::string>() : "";
}

YAML::Node LoadJson(const std::string& path, bool required) {
  if (!std::filesystem::exists(path)) {
    if (required)
      throw InputError(
          path, 0, 0,
          "missing: run 'flightid fit <experiment> --out=DIR' first");
    return YAML::Node();
  }
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1,
                     "malformed: " + e.msg);
  }
}

// Normalized autocorrelation r(tau) / r(0), tau = 0..lags.
std::vector<double> Autocorrelation(const std::vector<double>& v, int lags) {
  const size_t n = v.size();
  double mean = 0;
  for (double x : v) mean += x / static_cast<double>(n);
  std::vector<double> r;
  double r0 = 0;
  for (double x : v) r0 += (x - mean) * (x - mean);
  for (int tau = 0; tau <= lags && static_cast<size_t>(tau) < n; ++tau) {
    double s = 0;
    for (size_t k = 0; k + static_cast<size_t>(tau) < n; ++k)
      s += (v[k] - mean) * (v[k + static_cast<size_t>(tau)] - mean);
    r.push_back(r0 > 0 ? s / r0 : 0);
  }
  return r;
}

std::string CorrelationColor(double r) {
  // Blue for negative, red for positive, white at 0.
  if (!std::isfinite(r)) return "#ddd";
  const int a = static_cast<int>(255 * (1 - std::min(1.0, std::abs(r))));
  char b[16];
  if (r >= 0) {
    std::snprintf(b, sizeof(b), "#ff%02x%02x", a, a);
  } else {
    std::snprintf(b, sizeof(b), "#%02x%02xff", a, a);
  }
  return b;
}

const char* kStyle =
    R"(body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:2em auto;max-width:1100px;color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.25em .5em;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}.pass{color:#176c17;font-weight:600}.fail{color:#b00;font-weight:600}
.warn{background:#fff4e0;border-left:4px solid #e69500;padding:.4em .8em;margin:.3em 0}
svg.plot{display:block;margin:.4em 0}svg .title{font-size:12px;font-weight:600}svg .tick{font-size:10px;fill:#555}
svg .label{font-size:11px}svg .legend{font-size:10px}code,pre{background:#f6f6f6;padding:.1em .3em}pre{padding:.6em}
td.corr{width:2.6em;text-align:center;font-size:.75em}.small{color:#666;font-size:.85em})";

}  // namespace

namespace {
IdentificationReport Build(const std::string& dir) {
  const YAML::Node fit = LoadJson(dir + "/fit.json", true);
  const YAML::Node validation_file = LoadJson(dir + "/validation.json", false);
  // A default YAML::Node converts to true: test for the mapping itself.
  const bool validation = validation_file.IsMap();
  const io::FlightLog th = io::ReadFlightLog(dir + "/timehistories.csv");
  std::ostringstream h, md;
  const std::string model_file = S(fit["model_file"]);
  h << "<!DOCTYPE html><html lang=\"en\"><head><meta "
       "charset=\"utf-8\"><title>flightid report: "
    << HtmlEscape(S(fit["model"])) << "</title><style>" << kStyle
    << "</style></head><body>";
  h << "<h1>Identification report: " << HtmlEscape(S(fit["model"])) << "</h1>";
  h << "<p class=\"small\">experiment <code>"
    << HtmlEscape(S(fit["experiment"])) << "</code>, model <code>"
    << HtmlEscape(model_file)
    << "</code>; method output error (maximum likelihood, exact autodiff "
    << "sensitivities, noise covariance relaxed); produced by flightid from "
       "<code>"
    << HtmlEscape(dir) << "</code></p>";
  const bool converged = fit["converged"].as<bool>();
  h << "<p><b class=\"" << (converged ? "pass" : "fail") << "\">"
    << (converged ? "Converged" : "NOT converged") << "</b> after "
    << S(fit["relaxations"]) << " noise relaxations and "
    << S(fit["solver_iterations"]) << " solver iterations ("
    << Num(D(fit["wall_time_s"]) * 1000, "%.3g")
    << " ms): " << HtmlEscape(S(fit["termination"])) << "</p>";
  md << "# Identification report: " << S(fit["model"]) << "\n\n"
     << "- experiment: `" << S(fit["experiment"]) << "`\n"
     << "- " << (converged ? "converged" : "NOT converged") << ": "
     << S(fit["termination"]) << "\n";

  // Warnings first: a reviewer must not miss them.
  std::vector<std::string> warnings;
  for (const auto& w : fit["warnings"]) warnings.push_back(w.as<std::string>());
  for (const auto& n : fit["notes"])
    warnings.push_back("data: " + n.as<std::string>());
  if (!warnings.empty()) {
    h << "<h2>Warnings</h2>";
    md << "\n## Warnings\n\n";
    for (const auto& w : warnings) {
      h << "<div class=\"warn\">" << HtmlEscape(w) << "</div>";
      md << "- " << w << "\n";
    }
  }

  // Data.
  h << "<h2>Data</h2><table><tr><th class=\"l\">segment</th><th "
       "class=\"l\">file</th><th>samples</th><th>t begin (s)</th>"
    << "<th>t end (s)</th><th>dt (s)</th><th>rate (Hz)</th></tr>";
  for (const auto& s : fit["segments"]) {
    h << "<tr><td class=\"l\">" << HtmlEscape(S(s["name"]))
      << "</td><td class=\"l\"><code>" << HtmlEscape(S(s["file"]))
      << "</code></td><td>" << S(s["samples"]) << "</td><td>"
      << Num(D(s["t_begin_s"])) << "</td><td>" << Num(D(s["t_end_s"]))
      << "</td><td>" << Num(D(s["dt_s"])) << "</td><td>"
      << Num(1 / D(s["dt_s"])) << "</td></tr>";
  }
  h << "</table>";
  if (fit["channels"] && fit["channels"].size() > 0) {
    h << "<table><tr><th class=\"l\">model name</th><th "
         "class=\"l\">from</th><th class=\"l\">unit in the log</th>"
      << "<th>time shift (s)</th></tr>";
    for (const auto& c : fit["channels"]) {
      const std::string from =
          S(c["column"]).empty()
              ? "expression <code>" + HtmlEscape(S(c["expression"])) + "</code>"
              : "column <code>" + HtmlEscape(S(c["column"])) + "</code>";
      h << "<tr><td class=\"l\"><code>" << HtmlEscape(S(c["model_name"]))
        << "</code></td><td class=\"l\">" << from << "</td><td class=\"l\">"
        << HtmlEscape(S(c["unit"])) << "</td><td>" << Num(D(c["shift_s"]))
        << "</td></tr>";
    }
    h << "</table>";
  }
  // Columns of the time histories by segment.
  const int seg_col = th.Find("segment");
  (void)seg_col;
  std::vector<std::string> segment_names;
  for (const auto& s : fit["segments"]) segment_names.push_back(S(s["name"]));
  // timehistories.csv: segment is a text column; rows are in segment order with
  // the sample counts of fit.json.
  std::vector<std::pair<size_t, size_t>> ranges;
  size_t row = 0;
  for (const auto& s : fit["segments"]) {
    const size_t n = s["samples"].as<size_t>();
    ranges.push_back({row, row + n});
    row += n;
  }
  auto column = [&](const std::string& name, size_t b, size_t e) {
    const int c = th.Find(name);
    std::vector<double> v;
    if (c < 0) return v;
    v.assign(th.data[static_cast<size_t>(c)].begin() + static_cast<long>(b),
             th.data[static_cast<size_t>(c)].begin() + static_cast<long>(e));
    return v;
  };
  std::vector<std::string> input_columns, outputs, output_units;
  for (const auto& c : th.columns) {
    if (c == "segment" || c == "time_s") continue;
    if (c.rfind("measured_", 0) == 0) {
      const size_t br = c.find(" [");
      outputs.push_back(c.substr(9, br - 9));
      output_units.push_back(c.substr(br + 2, c.size() - br - 3));
    } else if (c.rfind("model_", 0) != 0 && c.rfind("residual_", 0) != 0) {
      input_columns.push_back(c);
    }
  }
  for (size_t s = 0; s < ranges.size(); ++s) {
    LinePlot p;
    p.title = "inputs, segment " + segment_names[s];
    p.x_label = "time (s)";
    p.y_label = "input (SI)";
    const auto t = column("time_s", ranges[s].first, ranges[s].second);
    for (size_t i = 0; i < input_columns.size(); ++i) {
      p.series.push_back(
          {input_columns[i], kColors[i % 6], t,
           column(input_columns[i], ranges[s].first, ranges[s].second)});
    }
    h << RenderSvg(p);
  }

  // Model.
  h << "<h2>Model</h2>";
  try {
    const ModelDefinition m = io::ReadModelFile(model_file);
    h << "<p>" << HtmlEscape(m.description) << "</p><p>states:";
    for (const auto& s : m.states)
      h << " <code>" << HtmlEscape(s.name) << "</code> ("
        << HtmlEscape(s.DisplayUnit()) << ")";
    h << "; inputs:";
    for (const auto& s : m.inputs)
      h << " <code>" << HtmlEscape(s.name) << "</code> ("
        << HtmlEscape(s.DisplayUnit()) << ")";
    h << "</p><pre>";
    for (const auto& d : m.definitions)
      h << HtmlEscape(d.target + " = " + d.expression) << "\n";
    for (const auto& e : m.equations)
      h << HtmlEscape(e.target + " = " + e.expression) << "\n";
    for (const auto& o : m.outputs)
      h << HtmlEscape(o.name + " = " + o.equation.expression) << "   ["
        << HtmlEscape(o.DisplayUnit()) << "]\n";
    h << "</pre>";
  } catch (const InputError& e) {
    h << "<div class=\"warn\">model file not readable: " << HtmlEscape(e.what())
      << "</div>";
  }

  // Estimates with the reference comparison.
  std::map<std::string, YAML::Node> checks;
  if (validation) {
    for (const auto& c : validation_file["derivatives"])
      checks[S(c["name"])] = static_cast<const YAML::Node&>(c);
  }
  h << "<h2>Estimates</h2><table><tr><th class=\"l\">parameter</th><th "
       "class=\"l\">segment</th><th>estimate</th>"
    << "<th>&sigma; (Cram&eacute;r-Rao)</th><th>&sigma; corrected</th><th>% "
       "&sigma;</th><th>start</th>"
    << "<th class=\"l\">unit</th><th>reference</th><th>difference "
       "(&sigma;)</th><th>result</th></tr>";
  md << "\n## Estimates\n\n| parameter | estimate | sigma | corrected sigma | "
        "unit | reference | in sigma | result |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : fit["estimates"]) {
    const bool free = e["free"].as<bool>();
    const double v = D(e["value"]), sd = D(e["standard_error"]);
    h << "<tr><td class=\"l\">" << HtmlEscape(S(e["name"]))
      << "</td><td class=\"l\">" << HtmlEscape(S(e["segment"])) << "</td><td>"
      << Num(v, "%.6g") << "</td>";
    if (!free) {
      h << "<td colspan=\"3\">fixed</td>";
    } else if (!e["identifiable"].as<bool>()) {
      h << "<td colspan=\"3\" class=\"fail\">not identifiable</td>";
    } else {
      h << "<td>" << Num(sd, "%.3g") << "</td><td>"
        << Num(D(e["corrected_standard_error"]), "%.3g") << "</td><td>"
        << Num(100 * sd / std::abs(v), "%.2f") << "</td>";
    }
    h << "<td>" << Num(D(e["start"]), "%.6g") << "</td><td class=\"l\">"
      << HtmlEscape(S(e["unit"])) << "</td>";
    const auto it = checks.find(S(e["name"]));
    if (it != checks.end() && S(e["kind"]) == "parameter") {
      const bool pass = it->second["pass"].as<bool>();
      h << "<td>" << Num(D(it->second["reference"]), "%.6g") << "</td><td>"
        << Num(D(it->second["sigmas"]), "%.2f") << "</td><td class=\""
        << (pass ? "pass\">pass" : "fail\">FAIL") << "</td>";
      md << "| " << S(e["name"]) << " | " << Num(v, "%.6g") << " | "
         << Num(sd, "%.3g") << " | "
         << Num(D(e["corrected_standard_error"]), "%.3g") << " | "
         << S(e["unit"]) << " | " << Num(D(it->second["reference"]), "%.6g")
         << " | " << Num(D(it->second["sigmas"]), "%.2f") << " | "
         << (pass ? "pass" : "FAIL") << " |\n";
    } else {
      h << "<td></td><td></td><td></td>";
      if (free) {
        md << "| " << S(e["name"]) << " | " << Num(v, "%.6g") << " | "
           << Num(sd, "%.3g") << " | "
           << Num(D(e["corrected_standard_error"]), "%.3g") << " | "
           << S(e["unit"]) << " | | | |\n";
      }
    }
    h << "</tr>";
  }
  h << "</table>";
  if (validation) {
    h << "<p>Reference: <code>" << HtmlEscape(S(validation_file["reference"]))
      << "</code>; rule |estimate &minus; reference| &lt; "
      << Num(D(validation_file["sigma_limit"]))
      << " combined &sigma; or the table's tolerance: "
      << S(validation_file["passed"]) << " pass, "
      << S(validation_file["failed"]) << " fail.</p>";
  }
  h << "<h3>Noise covariance R</h3><table><tr><th "
       "class=\"l\">output</th><th>variance</th><th>&sigma;</th><th "
       "class=\"l\">unit</th></tr>";
  for (const auto& r : fit["noise_covariance"]) {
    h << "<tr><td class=\"l\">" << HtmlEscape(S(r["output"])) << "</td><td>"
      << Num(D(r["variance"])) << "</td><td>"
      << Num(std::sqrt(D(r["variance"]))) << "</td><td class=\"l\">"
      << HtmlEscape(S(r["unit"])) << "</td></tr>";
  }
  h << "</table>";

  // Correlation grid.
  h << "<h2>Correlation matrix</h2><table class=\"corr\"><tr><th></th>";
  std::vector<std::string> names;
  for (const auto& n : fit["correlation"]["names"])
    names.push_back(n.as<std::string>());
  for (const auto& n : names) h << "<th>" << HtmlEscape(n) << "</th>";
  h << "</tr>";
  size_t i = 0;
  for (const auto& r : fit["correlation"]["matrix"]) {
    h << "<tr><th class=\"l\">" << HtmlEscape(i < names.size() ? names[i] : "")
      << "</th>";
    for (const auto& v : r) {
      const double x = D(v);
      h << "<td class=\"corr\" style=\"background:" << CorrelationColor(x)
        << "\">" << Num(x, "%.2f") << "</td>";
    }
    h << "</tr>";
    ++i;
  }
  h << "</table><p class=\"small\">red: positive, blue: negative correlation; "
       "|&rho;| &gt; 0.95 is listed under warnings.</p>";

  // Time histories and residuals.
  h << "<h2>Measured and model outputs</h2><table><tr><th "
       "class=\"l\">segment</th><th class=\"l\">output</th><th>rms</th>"
    << "<th class=\"l\">unit</th><th>Theil</th><th>R&sup2;</th><th>whiteness: "
       "lags outside &plusmn;2/&radic;N</th><th>max |r(residual, "
       "input)|</th></tr>";
  std::ostringstream plots;
  for (size_t s = 0; s < ranges.size(); ++s) {
    const auto t = column("time_s", ranges[s].first, ranges[s].second);
    for (size_t j = 0; j < outputs.size(); ++j) {
      const std::string suffix =
          "_" + outputs[j] + " [" + output_units[j] + "]";
      const auto z =
          column("measured" + suffix, ranges[s].first, ranges[s].second);
      const auto y =
          column("model" + suffix, ranges[s].first, ranges[s].second);
      const auto v =
          column("residual" + suffix, ranges[s].first, ranges[s].second);
      LinePlot p;
      p.title = outputs[j] + ", segment " + segment_names[s];
      p.x_label = "time (s)";
      p.y_label = outputs[j] + " (" + output_units[j] + ")";
      p.series = {{"measured", "#777", t, z}, {"model", "#d62728", t, y}};
      plots << RenderSvg(p);
      LinePlot r;
      r.title = "residual " + outputs[j] + ", segment " + segment_names[s];
      r.x_label = "time (s)";
      r.y_label = "residual (" + output_units[j] + ")";
      r.series = {{"measured - model", "#1f77b4", t, v}};
      r.height = 160;
      plots << RenderSvg(r);
      const int lags = std::min<int>(100, static_cast<int>(v.size()) / 4);
      const auto ac = Autocorrelation(v, lags);
      std::vector<double> lag;
      for (int k = 0; k < static_cast<int>(ac.size()); ++k) lag.push_back(k);
      const double band = 2.0 / std::sqrt(static_cast<double>(v.size()));
      int outside = 0;
      for (size_t k = 1; k < ac.size(); ++k) outside += std::abs(ac[k]) > band;
      LinePlot a;
      a.title = "residual autocorrelation " + outputs[j] + ", segment " +
                segment_names[s];
      a.x_label = "lag (samples)";
      a.y_label = "autocorrelation (-)";
      PlotSeries stems{"r(k)/r(0)", "#2ca02c", lag, ac};
      stems.stems = true;
      a.series = {stems};
      a.horizontal_lines = {band, -band};
      a.height = 160;
      plots << RenderSvg(a);
      // Fit metrics from fit.json.
      for (const auto& f : fit["fits"]) {
        if (S(f["segment"]) == segment_names[s] &&
            S(f["output"]) == outputs[j]) {
          h << "<tr><td class=\"l\">" << HtmlEscape(segment_names[s])
            << "</td><td class=\"l\">" << HtmlEscape(outputs[j]) << "</td><td>"
            << Num(D(f["rms"])) << "</td><td class=\"l\">"
            << HtmlEscape(output_units[j]) << "</td><td>"
            << Num(D(f["theil"]), "%.4f") << "</td><td>"
            << Num(D(f["r_squared"]), "%.4f") << "</td><td>" << outside
            << " of " << (ac.size() - 1) << " ("
            << Num(100.0 * outside / std::max<size_t>(1, ac.size() - 1), "%.0f")
            << " %)</td><td>" << Num(D(f["max_input_correlation"]), "%.3f")
            << " (" << HtmlEscape(S(f["most_correlated_input"])) << "; bound "
            << Num(D(f["correlation_bound"]), "%.3f") << ")</td></tr>";
        }
      }
    }
  }
  h << "</table><p class=\"small\">White residuals leave about 5 % of the lags "
       "outside the band; many more mean "
       "colored residuals (unmodeled dynamics or turbulence), for which the "
       "corrected &sigma; applies.</p>"
    << plots.str();

  // Modes.
  if (validation && validation_file["modes"].size() > 0) {
    h << "<h2>Modes of the identified model</h2><table><tr><th "
         "class=\"l\">mode</th><th>eigenvalue (1/s)</th>"
      << "<th>&omega;<sub>n</sub> (rad/s)</th><th>&zeta; (-)</th><th>1/&tau; "
         "(1/s)</th></tr>";
    md << "\n## Modes (1 sigma)\n\n| mode | wn (rad/s) | zeta | 1/tau (1/s) "
          "|\n|---|---|---|---|\n";
    for (const auto& m : validation_file["modes"]) {
      const bool osc = D(m["eigenvalue_imag_per_s"]) != 0;
      h << "<tr><td class=\"l\">" << HtmlEscape(S(m["kind"])) << "</td><td>"
        << Num(D(m["eigenvalue_real_per_s"]))
        << (osc ? " &plusmn; " + Num(D(m["eigenvalue_imag_per_s"])) + "j" : "")
        << "</td><td>"
        << (osc ? Num(D(m["natural_frequency_rad_per_s"])) + " &plusmn; " +
                      Num(D(m["natural_frequency_sigma"]), "%.2g")
                : "&ndash;")
        << "</td><td>"
        << (osc ? Num(D(m["damping_ratio"])) + " &plusmn; " +
                      Num(D(m["damping_ratio_sigma"]), "%.2g")
                : "&ndash;")
        << "</td><td>" << Num(D(m["inverse_time_constant_per_s"]))
        << " &plusmn; " << Num(D(m["inverse_time_constant_sigma"]), "%.2g")
        << "</td></tr>";
      md << "| " << S(m["kind"]) << " | "
         << (osc ? Num(D(m["natural_frequency_rad_per_s"])) : "-") << " | "
         << (osc ? Num(D(m["damping_ratio"])) : "-") << " | "
         << Num(D(m["inverse_time_constant_per_s"])) << " |\n";
    }
    h << "</table><p class=\"small\">Confidence intervals: first order from "
         "the parameter covariance (eigenvalue "
         "sensitivities).</p>";
    if (validation_file["mode_checks"].size() > 0) {
      h << "<table><tr><th class=\"l\">published "
           "value</th><th>identified</th><th>&sigma;</th><th>published</th>"
        << "<th>relative</th><th>in &sigma;</th><th "
           "class=\"l\">source</th></tr>";
      for (const auto& c : validation_file["mode_checks"]) {
        h << "<tr><td class=\"l\">"
          << HtmlEscape(S(c["mode"]) + " " + S(c["quantity"]) + " (" +
                        S(c["unit"]) + ")")
          << "</td><td>" << Num(D(c["identified"])) << "</td><td>"
          << Num(D(c["sigma"]), "%.2g") << "</td><td>" << Num(D(c["published"]))
          << "</td><td>" << Num(100 * D(c["relative"]), "%+.2f")
          << " %</td><td>" << Num(D(c["sigmas"]), "%.2f")
          << "</td><td class=\"l\">" << HtmlEscape(S(c["source"]))
          << "</td></tr>";
      }
      h << "</table>";
    }
  }

  // Convergence.
  const YAML::Node prediction = LoadJson(dir + "/prediction.json", false);
  if (prediction.IsMap()) {
    h << "<h2>Prediction</h2><p>The identified model flown through <code>"
      << HtmlEscape(S(prediction["experiment"]))
      << "</code>, which the fit did not use.</p><table><tr><th "
         "class=\"l\">segment</th><th class=\"l\">output</th>"
      << "<th>rms</th><th "
         "class=\"l\">unit</th><th>Theil</th><th>R&sup2;</th><th>whiteness</th>"
      << "<th>max |r(residual, input)|</th></tr>";
    md << "\n## Prediction (" << S(prediction["experiment"])
       << ")\n\n| segment | output | rms | unit | Theil | R^2 "
          "|\n|---|---|---|---|---|---|\n";
    for (const auto& f : prediction["fits"]) {
      h << "<tr><td class=\"l\">" << HtmlEscape(S(f["segment"]))
        << "</td><td class=\"l\">" << HtmlEscape(S(f["output"])) << "</td><td>"
        << Num(D(f["rms"])) << "</td><td class=\"l\">"
        << HtmlEscape(S(f["unit"])) << "</td><td>" << Num(D(f["theil"]), "%.4f")
        << "</td><td>" << Num(D(f["r_squared"]), "%.4f") << "</td><td>"
        << Num(100 * D(f["whiteness_lags_outside"]), "%.0f") << " %</td><td>"
        << Num(D(f["max_input_correlation"]), "%.3f") << "</td></tr>";
      md << "| " << S(f["segment"]) << " | " << S(f["output"]) << " | "
         << Num(D(f["rms"])) << " | " << S(f["unit"]) << " | "
         << Num(D(f["theil"]), "%.4f") << " | "
         << Num(D(f["r_squared"]), "%.4f") << " |\n";
    }
    h << "</table>";
  }

  h << "<h2>Convergence</h2><table><tr><th>relaxation</th><th>solver "
       "iterations</th><th>cost</th><th>det R</th></tr>";
  int k = 0;
  for (const auto& s : fit["history"]) {
    h << "<tr><td>" << ++k << "</td><td>" << S(s["solver_iterations"])
      << "</td><td>" << Num(D(s["cost"]), "%.6g") << "</td><td>"
      << Num(D(s["det_R"]), "%.6g") << "</td></tr>";
  }
  h << "</table></body></html>\n";
  return {h.str(), md.str()};
}
}  // namespace

IdentificationReport BuildIdentificationReport(const std::string& dir) {
  try {
    return Build(dir);
  } catch (const YAML::Exception& e) {
    throw InputError(
        dir, 0, 0,
        "the fit results are incomplete or from another version (" + e.msg +
            "): run 'flightid fit ... --out=" + dir + "' again");
  }
}

}  // namespace flightid
