#include "flightid/report/html_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/fit_metrics.h"
#include "flightid/report/svg_plot.h"

namespace flightid {

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                         "#9467bd", "#ff7f0e", "#8c564b"};

// A number in a table cell: "&ndash;" where there is none.
std::string Num(double v, const char* f = "%.4g") {
  return std::isfinite(v) ? FormatNumber(f, v) : "&ndash;";
}

// A mode's natural frequency, damping ratio and inverse time constant, each
// as "value <plus_minus> sigma"; `none` for the first two of a real mode.
std::array<std::string, 3> ModeCells(const ModeWithUncertainty& m,
                                     const std::string& plus_minus,
                                     const std::string& none) {
  const ModeCharacteristics& c = m.mode.characteristics;
  auto with_sigma = [&](double value, double sigma) {
    return Num(value) + plus_minus + Num(sigma, "%.2g");
  };
  return {
      c.oscillatory ? with_sigma(c.natural_frequency, m.natural_frequency_sigma)
                    : none,
      c.oscillatory ? with_sigma(c.damping_ratio, m.damping_ratio_sigma) : none,
      with_sigma(c.inverse_time_constant, m.inverse_time_constant_sigma)};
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

// Markdown cells: a pipe or a line break would end the cell or the row, and
// HTML in a cell would be rendered by most viewers.
std::string MdEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '|':
        out += "\\|";
        break;
      case '\n':
      case '\r':
        out += ' ';
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* kStyle =
    R"(body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:2em auto;max-width:1100px;color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.25em .5em;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}.pass{color:#176c17;font-weight:600}.fail{color:#b00;font-weight:600}
.warn{background:#fff4e0;border-left:4px solid #e69500;padding:.4em .8em;margin:.3em 0}
svg.plot{display:block;margin:.4em 0}svg .title{font-size:12px;font-weight:600}svg .tick{font-size:10px;fill:#555}
svg .label{font-size:11px}svg .legend{font-size:10px}code,pre{background:#f6f6f6;padding:.1em .3em}pre{padding:.6em}
td.corr{width:2.6em;text-align:center;font-size:.75em}.small{color:#666;font-size:.85em}
svg.plot.wide{width:100%;height:auto}svg.plot.wide .tick{font-size:12px}svg.plot.wide .label{font-size:13px}
.summary{border:1px solid #bbb;padding:.2em 1em .6em;margin-bottom:1em}.summary h2{margin-top:.8em}
.sign td{text-align:left;border:none;padding:.8em 2em .2em 0}.sign span{display:inline-block;width:16em;border-bottom:1px solid #444}
code.sha{font-size:.75em;word-break:break-all}
@page{size:A4;margin:12mm}
@media print{body{margin:0;max-width:none;font-size:8.5pt}body>:not(.summary){display:none!important}
.summary{border:none;padding:0;margin:0}.summary h1{font-size:1.3em;margin:0 0 .3em}.summary h2{font-size:1.05em;margin:.6em 0 .2em}
.summary table{font-size:.95em;margin:.2em 0}.summary th,.summary td{padding:.1em .35em}.summary p{margin:.25em 0}})";

class ReportWriter {
 public:
  explicit ReportWriter(const ReportInputs& in) : in_(in), fit_(*in.fit) {}

  IdentificationReport Write() {
    h_ << "<!DOCTYPE html><html lang=\"en\"><head><meta "
          "charset=\"utf-8\"><title>flightid report: "
       << HtmlEscape(fit_.model_name) << "</title><style>" << kStyle
       << "</style></head><body>";
    // The one-page summary a reviewer signs; the print style sheet prints
    // only this block.
    h_ << "<div class=\"summary\">";
    Header();
    Summary();
    h_ << "</div>";
    Warnings();
    Data();
    Model();
    Estimates();
    ProcessNoise();
    Correlation();
    TimeHistories();
    FrequencyResponses();
    Modes();
    Prediction();
    Convergence();
    Provenance();
    h_ << "</body></html>\n";
    return {h_.str(), md_.str()};
  }

 private:
  void Header() {
    const std::string& name = fit_.model_name;
    h_ << "<h1>Identification report: " << HtmlEscape(name) << "</h1>";
    h_ << "<p class=\"small\">experiment <code>"
       << HtmlEscape(fit_.experiment.path) << "</code>, model <code>"
       << HtmlEscape(fit_.experiment.model_file) << "</code>; method "
       << HtmlEscape(MethodText()) << "; produced by flightid "
       << HtmlEscape(fit_.version) << " from <code>" << HtmlEscape(in_.folder)
       << "</code></p>";
    const bool converged = fit_.converged();
    h_ << "<p><b class=\"" << (converged ? "pass" : "fail") << "\">"
       << (converged ? "Converged" : "NOT converged") << "</b> after "
       << fit_.relaxations << " noise relaxations and "
       << fit_.solver_iterations << " solver iterations ("
       << Num(fit_.wall_time_s * 1000, "%.3g")
       << " ms): " << HtmlEscape(fit_.message) << "</p>";
    md_ << "# Identification report: " << MdEscape(name) << "\n\n"
        << "- experiment: `" << MdEscape(fit_.experiment.path) << "`\n"
        << "- " << (converged ? "converged" : "NOT converged") << ": "
        << MdEscape(fit_.message) << "\n";
  }

  // The page a reviewer signs: the free model parameters with their
  // standard errors (and the reference's verdict), the identified modes, the
  // warnings counted, and where the numbers came from.
  void Summary() {
    std::map<std::string, const DerivativeCheck*> checks;
    if (in_.validation) {
      for (const auto& c : in_.validation->derivatives) checks[c.name] = &c;
    }
    h_ << "<h2>Summary for review</h2><table><tr><th class=\"l\">parameter"
          "</th><th>estimate</th><th>&sigma;</th><th>&sigma; corrected</th>"
          "<th class=\"l\">unit</th>"
       << (in_.validation ? "<th>reference</th><th>result</th>" : "")
       << "</tr>";
    for (const auto& e : fit_.estimates) {
      if (e.kind != ParameterKind::kModel || !e.free) continue;
      h_ << "<tr><td class=\"l\">" << HtmlEscape(e.name) << "</td><td>"
         << Num(e.value, "%.6g") << "</td>"
         << (e.identifiable
                 ? "<td>" + Num(e.standard_error, "%.3g") + "</td><td>" +
                       Num(e.corrected_standard_error, "%.3g") + "</td>"
                 : "<td colspan=\"2\" class=\"fail\">not "
                   "identifiable</td>")
         << "<td class=\"l\">" << HtmlEscape(e.unit) << "</td>";
      if (in_.validation) {
        const auto it = checks.find(e.name);
        if (it == checks.end()) {
          h_ << "<td></td><td></td>";
        } else {
          h_ << "<td>" << Num(it->second->reference, "%.6g")
             << "</td><td class=\""
             << (it->second->pass ? "pass\">pass" : "fail\">FAIL") << "</td>";
        }
      }
      h_ << "</tr>";
    }
    h_ << "</table>";
    if (in_.modes && !in_.modes->modes.empty()) {
      h_ << "<table><tr><th class=\"l\">mode of the identified model</th>"
            "<th>&omega;<sub>n</sub> (rad/s)</th><th>&zeta; (-)</th><th>1/"
            "&tau; (1/s)</th></tr>";
      for (const auto& m : in_.modes->modes) {
        const auto cells = ModeCells(m, " &plusmn; ", "&ndash;");
        h_ << "<tr><td class=\"l\">" << HtmlEscape(DisplayName(m.mode.kind))
           << "</td><td>" << cells[0] << "</td><td>" << cells[1] << "</td><td>"
           << cells[2] << "</td></tr>";
      }
      h_ << "</table>";
    }
    const size_t warnings = fit_.warnings.size() + fit_.notes.size();
    h_ << "<p>" << warnings << " warning" << (warnings == 1 ? "" : "s")
       << (warnings ? " (listed below the summary)" : "")
       << "; fitted outputs:";
    for (size_t j = 0; j < fit_.output_names.size(); ++j)
      h_ << " " << HtmlEscape(fit_.output_names[j]);
    h_ << "; " << fit_.segments.size() << " segment"
       << (fit_.segments.size() == 1 ? "" : "s") << ".</p>";
    h_ << "<p class=\"small\">flightid " << HtmlEscape(fit_.version)
       << (fit_.date.empty() ? "" : ", fit made " + HtmlEscape(fit_.date))
       << (fit_.command_line.empty()
               ? ""
               : " by <code>" + HtmlEscape(fit_.command_line) + "</code>")
       << ".</p>";
    if (!fit_.files.empty()) {
      h_ << "<table><tr><th class=\"l\">input</th><th class=\"l\">file</th>"
            "<th class=\"l\">SHA-256</th></tr>";
      for (const auto& f : fit_.files) {
        h_ << "<tr><td class=\"l\">" << HtmlEscape(f.role)
           << "</td><td class=\"l\"><code>" << HtmlEscape(f.path)
           << "</code></td><td class=\"l\"><code class=\"sha\">"
           << HtmlEscape(f.sha256) << "</code></td></tr>";
      }
      h_ << "</table>";
    }
    h_ << "<table class=\"sign\"><tr><td>Reviewed by <span></span></td><td>"
          "Date <span></span></td></tr></table>";
  }

  std::string MethodText() const {
    switch (fit_.method) {
      case FitMethod::kOutputError:
        return "output error (maximum likelihood, exact autodiff "
               "sensitivities, noise covariance relaxed)";
      case FitMethod::kEquationError:
        return "equation error (linear regression on the measured states)";
      case FitMethod::kStepwiseRegression:
        return "stepwise regression, then equation error";
      case FitMethod::kFilterError:
        return "filter error (maximum likelihood with a steady-state Kalman "
               "filter, process noise estimated, exact autodiff "
               "sensitivities)";
      case FitMethod::kStabilizedOutputError:
        return "stabilized output error (measured states fed back, the gain "
               "removed by continuation), then output error";
      case FitMethod::kFrequencyEquationError:
        return "frequency-domain equation error (complex regression of the "
               "transformed state equations)";
      case FitMethod::kFrequencyOutputError:
        return "frequency-domain output error (transfer functions of the "
               "linearized model, noise covariance relaxed)";
      case FitMethod::kFlightPathReconstruction:
        return "flight-path reconstruction: output error on the kinematic "
               "model, the IMU as inputs; sensor biases, scale factors and "
               "time shifts estimated";
    }
    return ToString(fit_.method);
  }

  // Warnings first: a reviewer must not miss them.
  void Warnings() {
    std::vector<std::string> warnings = fit_.warnings;
    for (const auto& n : fit_.notes) warnings.push_back("data: " + n);
    if (warnings.empty()) return;
    h_ << "<h2>Warnings</h2>";
    md_ << "\n## Warnings\n\n";
    for (const auto& w : warnings) {
      h_ << "<div class=\"warn\">" << HtmlEscape(w) << "</div>";
      md_ << "- " << MdEscape(w) << "\n";
    }
  }

  void Data() {
    h_ << "<h2>Data</h2><table><tr><th class=\"l\">segment</th><th "
          "class=\"l\">file</th><th>samples</th><th>t begin (s)</th>"
       << "<th>t end (s)</th><th>dt (s)</th><th>rate (Hz)</th></tr>";
    for (const auto& s : fit_.segments) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(s.name)
         << "</td><td class=\"l\"><code>" << HtmlEscape(s.file)
         << "</code></td><td>" << s.samples() << "</td><td>"
         << Num(s.time.empty() ? NAN : s.time.front()) << "</td><td>"
         << Num(s.time.empty() ? NAN : s.time.back()) << "</td><td>"
         << Num(s.dt) << "</td><td>" << Num(1 / s.dt) << "</td></tr>";
    }
    h_ << "</table>";
    if (!fit_.experiment.channels.empty()) {
      h_ << "<table><tr><th class=\"l\">model name</th><th "
            "class=\"l\">from</th><th class=\"l\">unit in the log</th>"
         << "<th>time shift (s)</th></tr>";
      for (const auto& c : fit_.experiment.channels) {
        const std::string from =
            c.column.empty()
                ? "expression <code>" + HtmlEscape(c.expression) + "</code>"
                : "column <code>" + HtmlEscape(c.column) + "</code>";
        h_ << "<tr><td class=\"l\"><code>" << HtmlEscape(c.model_name)
           << "</code></td><td class=\"l\">" << from << "</td><td class=\"l\">"
           << HtmlEscape(c.unit_text.empty() ? "SI" : c.unit_text)
           << "</td><td>" << Num(c.shift) << "</td></tr>";
      }
      h_ << "</table>";
    }
    for (const auto& s : fit_.segments) {
      LinePlot p;
      p.title = "inputs, segment " + s.name;
      p.x_label = "time (s)";
      p.y_label = "input (SI)";
      for (size_t i = 0; i < fit_.input_names.size(); ++i) {
        const Eigen::Index c = static_cast<Eigen::Index>(i);
        if (c >= s.inputs.cols()) break;
        p.series.push_back(
            {fit_.input_names[i] + " [" + fit_.input_units[i] + "]",
             kColors[i % 6], s.time,
             std::vector<double>(s.inputs.col(c).data(),
                                 s.inputs.col(c).data() + s.inputs.rows())});
      }
      h_ << RenderSvg(p);
    }
  }

  void Model() {
    h_ << "<h2>Model</h2>";
    if (!in_.model) {
      h_ << "<p class=\"small\">the model file was not given</p>";
      return;
    }
    const ModelDefinition& m = *in_.model;
    h_ << "<p>" << HtmlEscape(m.description) << "</p><p>states:";
    for (const auto& s : m.states)
      h_ << " <code>" << HtmlEscape(s.name) << "</code> ("
         << HtmlEscape(s.DisplayUnit()) << ")";
    h_ << "; inputs:";
    for (const auto& s : m.inputs)
      h_ << " <code>" << HtmlEscape(s.name) << "</code> ("
         << HtmlEscape(s.DisplayUnit()) << ")";
    h_ << "</p><pre>";
    for (const auto& d : m.definitions)
      h_ << HtmlEscape(d.target + " = " + d.expression) << "\n";
    for (const auto& e : m.equations)
      h_ << HtmlEscape(e.target + " = " + e.expression) << "\n";
    for (const auto& o : m.outputs)
      h_ << HtmlEscape(o.name + " = " + o.equation.expression) << "   ["
         << HtmlEscape(o.DisplayUnit()) << "]\n";
    h_ << "</pre>";
  }

  // Estimates with the reference comparison, then R.
  void Estimates() {
    std::map<std::string, const DerivativeCheck*> checks;
    if (in_.validation) {
      for (const auto& c : in_.validation->derivatives) checks[c.name] = &c;
    }
    h_ << "<h2>Estimates</h2><table><tr><th class=\"l\">parameter</th><th "
          "class=\"l\">segment</th><th>estimate</th>"
       << "<th>&sigma; (Cram&eacute;r-Rao)</th><th>&sigma; corrected</th><th>% "
          "&sigma;</th><th>start</th>"
       << "<th class=\"l\">unit</th><th>reference</th><th>difference "
          "(&sigma;)</th><th>result</th></tr>";
    md_ << "\n## Estimates\n\n| parameter | estimate | sigma | corrected "
           "sigma | unit | reference | in sigma | result |\n"
        << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : fit_.estimates) {
      const double v = e.value, sd = e.standard_error;
      h_ << "<tr><td class=\"l\">" << HtmlEscape(e.name)
         << "</td><td class=\"l\">" << HtmlEscape(e.segment) << "</td><td>"
         << Num(v, "%.6g") << "</td>";
      if (!e.free) {
        h_ << "<td colspan=\"3\">fixed</td>";
      } else if (!e.identifiable) {
        h_ << "<td colspan=\"3\" class=\"fail\">not identifiable</td>";
      } else {
        h_ << "<td>" << Num(sd, "%.3g") << "</td><td>"
           << Num(e.corrected_standard_error, "%.3g") << "</td><td>"
           << Num(100 * sd / std::abs(v), "%.2f") << "</td>";
      }
      h_ << "<td>" << Num(e.start, "%.6g") << "</td><td class=\"l\">"
         << HtmlEscape(e.unit) << "</td>";
      const std::string row = "| " + MdEscape(e.name) + " | " + Num(v, "%.6g") +
                              " | " + Num(sd, "%.3g") + " | " +
                              Num(e.corrected_standard_error, "%.3g") + " | " +
                              MdEscape(e.unit) + " | ";
      const auto it = checks.find(e.name);
      if (it != checks.end() && e.kind == ParameterKind::kModel) {
        const DerivativeCheck& c = *it->second;
        h_ << "<td>" << Num(c.reference, "%.6g") << "</td><td>"
           << Num(c.sigmas, "%.2f") << "</td><td class=\""
           << (c.pass ? "pass\">pass" : "fail\">FAIL") << "</td>";
        md_ << row << Num(c.reference, "%.6g") << " | " << Num(c.sigmas, "%.2f")
            << " | " << (c.pass ? "pass" : "FAIL") << " |\n";
      } else {
        h_ << "<td></td><td></td><td></td>";
        if (e.free) md_ << row << "| | |\n";
      }
      h_ << "</tr>";
    }
    h_ << "</table>";
    if (in_.validation) {
      const ValidationReport& v = *in_.validation;
      h_ << "<p>Reference: <code>" << HtmlEscape(v.reference_path)
         << "</code>; rule |estimate &minus; reference| &lt; "
         << Num(v.sigma_limit)
         << " combined &sigma; or the table's tolerance: " << v.passed()
         << " pass, " << v.failed() << " fail.</p>";
    }
    h_ << "<h3>Noise covariance R</h3><table><tr><th "
          "class=\"l\">output</th><th>variance</th><th>&sigma;</th><th "
          "class=\"l\">unit</th></tr>";
    for (Eigen::Index j = 0; j < fit_.noise_variance.size(); ++j) {
      const size_t k = static_cast<size_t>(j);
      h_ << "<tr><td class=\"l\">" << HtmlEscape(fit_.output_names[k])
         << "</td><td>" << Num(fit_.noise_variance[j]) << "</td><td>"
         << Num(std::sqrt(fit_.noise_variance[j])) << "</td><td class=\"l\">("
         << HtmlEscape(fit_.output_units[k]) << ")^2</td></tr>";
    }
    h_ << "</table>";
  }

  // Filter error: the estimated process noise and how white the innovations
  // are (a filter that models the turbulence leaves white innovations; the
  // same band as the residuals' below).
  void ProcessNoise() {
    if (fit_.method != FitMethod::kFilterError) return;
    h_ << "<h2>Process noise and innovations</h2><p>Filter error: "
          "x&prime; = f(x, u) + F w with w white of unit intensity; the "
          "residuals are the innovations z &minus; y<sub>pred</sub> of the "
          "steady-state Kalman filter, and R is the measurement noise.</p>"
       << "<table><tr><th class=\"l\">process noise</th><th>F</th>"
          "<th>&sigma; (Cram&eacute;r-Rao)</th><th>start</th><th "
          "class=\"l\">unit</th></tr>";
    md_ << "\n## Process noise (filter error)\n\n| term | F | sigma | unit "
           "|\n|---|---|---|---|\n";
    for (const auto& e : fit_.estimates) {
      if (e.kind != ParameterKind::kNoise) continue;
      h_ << "<tr><td class=\"l\">" << HtmlEscape(e.name) << "</td><td>"
         << Num(e.value, "%.4g") << "</td><td>"
         << (e.free ? Num(e.standard_error, "%.3g") : "fixed") << "</td><td>"
         << Num(e.start, "%.4g") << "</td><td class=\"l\">"
         << HtmlEscape(e.unit) << "</td></tr>";
      md_ << "| " << MdEscape(e.name) << " | " << Num(e.value, "%.4g") << " | "
          << (e.free ? Num(e.standard_error, "%.3g") : "fixed") << " | "
          << MdEscape(e.unit) << " |\n";
    }
    h_ << "</table><table><tr><th class=\"l\">segment</th><th "
          "class=\"l\">output</th><th>innovation rms</th><th "
          "class=\"l\">unit</th><th>whiteness: lags outside "
          "&plusmn;2/&radic;N</th></tr>";
    for (const auto& f : fit_.fits) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(f.segment)
         << "</td><td class=\"l\">" << HtmlEscape(f.output) << "</td><td>"
         << Num(f.rms) << "</td><td class=\"l\">" << HtmlEscape(f.unit)
         << "</td><td>" << Num(100 * f.whiteness_outside, "%.0f") << " % of "
         << f.lags << "</td></tr>";
    }
    h_ << "</table><p class=\"small\">White innovations leave about 5 % of "
          "the lags outside the band. The convergence table's det R is det B, "
          "the innovation covariance.</p>";
  }

  void Correlation() {
    h_ << "<h2>Correlation matrix</h2><table class=\"corr\"><tr><th></th>";
    std::vector<std::string> names;
    for (int i : fit_.free_indices)
      names.push_back(fit_.estimates[static_cast<size_t>(i)].Label());
    for (const auto& n : names) h_ << "<th>" << HtmlEscape(n) << "</th>";
    h_ << "</tr>";
    const Eigen::MatrixXd r = fit_.Correlation();
    for (Eigen::Index i = 0; i < r.rows(); ++i) {
      h_ << "<th class=\"l\">"
         << HtmlEscape(static_cast<size_t>(i) < names.size()
                           ? names[static_cast<size_t>(i)]
                           : "")
         << "</th>";
      for (Eigen::Index j = 0; j < r.cols(); ++j) {
        h_ << "<td class=\"corr\" style=\"background:"
           << CorrelationColor(r(i, j)) << "\">" << Num(r(i, j), "%.2f")
           << "</td>";
      }
      h_ << "</tr>";
    }
    h_ << "</table><p class=\"small\">red: positive, blue: negative "
          "correlation; |&rho;| &gt; 0.95 is listed under warnings.</p>";
  }

  // Time histories and residuals, with the fit metrics of each.
  void TimeHistories() {
    h_ << "<h2>Measured and model outputs</h2><table><tr><th "
          "class=\"l\">segment</th><th class=\"l\">output</th><th>rms</th>"
       << "<th class=\"l\">unit</th><th>Theil</th><th>R&sup2;</th><th>"
          "whiteness: lags outside &plusmn;2/&radic;N</th><th>max "
          "|r(residual, input)|</th></tr>";
    std::ostringstream plots;
    for (const auto& s : fit_.segments) {
      for (size_t j = 0; j < fit_.output_names.size(); ++j) {
        const Eigen::Index c = static_cast<Eigen::Index>(j);
        if (c >= s.measured.cols()) break;
        const std::string& output = fit_.output_names[j];
        const std::string& unit = fit_.output_units[j];
        const Eigen::VectorXd z = s.measured.col(c), y = s.model.col(c),
                              v = z - y;
        auto vec = [](const Eigen::VectorXd& x) {
          return std::vector<double>(x.data(), x.data() + x.size());
        };
        LinePlot p;
        p.title = output + ", segment " + s.name;
        p.x_label = "time (s)";
        p.y_label = output + " (" + unit + ")";
        p.series = {{"measured", "#777", s.time, vec(z)},
                    {"model", "#d62728", s.time, vec(y)}};
        p.width = 1060;
        p.height = 300;
        p.wide = true;
        plots << RenderSvg(p);
        LinePlot r;
        r.title = "residual " + output + ", segment " + s.name;
        r.x_label = "time (s)";
        r.y_label = "residual (" + unit + ")";
        r.series = {{"measured - model", "#1f77b4", s.time, vec(v)}};
        r.height = 160;
        plots << RenderSvg(r);
        const int lags = std::min<int>(100, static_cast<int>(v.size()) / 4);
        const std::vector<double> ac = ResidualAutocorrelation(v, lags);
        std::vector<double> lag;
        for (size_t k = 0; k < ac.size(); ++k)
          lag.push_back(static_cast<double>(k));
        const double band = 2.0 / std::sqrt(static_cast<double>(v.size()));
        int outside = 0;
        for (size_t k = 1; k < ac.size(); ++k)
          outside += std::abs(ac[k]) > band;
        LinePlot a;
        a.title = "residual autocorrelation " + output + ", segment " + s.name;
        a.x_label = "lag (samples)";
        a.y_label = "autocorrelation (-)";
        PlotSeries stems{"r(k)/r(0)", "#2ca02c", lag, ac};
        stems.stems = true;
        a.series = {stems};
        a.horizontal_lines = {band, -band};
        a.height = 160;
        plots << RenderSvg(a);
        for (const auto& f : fit_.fits) {
          if (f.segment != s.name || f.output != output) continue;
          const size_t total = ac.empty() ? 0 : ac.size() - 1;
          h_ << "<tr><td class=\"l\">" << HtmlEscape(s.name)
             << "</td><td class=\"l\">" << HtmlEscape(output) << "</td><td>"
             << Num(f.rms) << "</td><td class=\"l\">" << HtmlEscape(unit)
             << "</td><td>" << Num(f.theil, "%.4f") << "</td><td>"
             << Num(f.r_squared, "%.4f") << "</td><td>" << outside << " of "
             << total << " ("
             << Num(100.0 * outside / std::max<size_t>(1, total), "%.0f")
             << " %)</td><td>" << Num(f.max_input_correlation, "%.3f") << " ("
             << HtmlEscape(f.most_correlated_input) << "; bound "
             << Num(f.correlation_bound, "%.3f") << ")</td></tr>";
        }
      }
    }
    h_ << "</table><p class=\"small\">White residuals leave about 5 % of the "
          "lags outside the band; many more mean colored residuals "
          "(unmodeled dynamics or turbulence), for which the corrected "
          "&sigma; applies.</p>"
       << plots.str();
  }

  // Bode plots: magnitude, phase and coherence of each pair (log frequency),
  // the data's response solid, the model's dashed, the equivalent system's
  // dotted-color; the threshold of coherence as a dashed line.
  void FrequencyResponses() {
    if (!in_.frequency_responses) return;
    const ReportFrequencyResponses& f = *in_.frequency_responses;
    h_ << "<h2>Frequency responses</h2><p>" << HtmlEscape(f.description)
       << "</p><table><tr><th class=\"l\">output / input</th><th "
          "class=\"l\">estimate</th><th>mean &gamma;&sup2;</th><th>model "
          "within the 95 % band</th></tr>";
    md_ << "\n## Frequency responses\n\n| pair | estimate | mean coherence | "
           "model within the 95 % band |\n|---|---|---|---|\n";
    std::ostringstream plots;
    for (const auto& p : f.pairs) {
      double sum = 0;
      int n = 0;
      for (double g : p.coherence) {
        if (std::isfinite(g)) sum += g, ++n;
      }
      const std::string pair = p.output + " / " + p.input;
      const std::string within =
          p.model_magnitude_db.empty()
              ? "&ndash;"
              : (std::isfinite(p.model_within_band)
                     ? Num(100 * p.model_within_band, "%.0f") + " % of " +
                           std::to_string(p.coherent_frequencies) +
                           (std::isfinite(p.estimator_bias_db)
                                ? " (bias up to " +
                                      Num(p.estimator_bias_db, "%.2f") +
                                      " dB, " +
                                      Num(p.estimator_bias_deg, "%.1f") +
                                      " deg)"
                                : "")
                     : "no coherent frequency");
      const char* kind = p.conditioned ? "conditioned (MISO)" : "ordinary";
      h_ << "<tr><td class=\"l\">" << HtmlEscape(pair)
         << "</td><td class=\"l\">" << kind << "</td><td>"
         << Num(n ? sum / n : NAN, "%.3f") << "</td><td>" << within
         << "</td></tr>";
      md_ << "| " << MdEscape(pair) << " | " << kind << " | "
          << Num(n ? sum / n : NAN, "%.3f") << " | "
          << (p.model_magnitude_db.empty() ? "-" : within) << " |\n";
      auto plot = [&](const std::string& what, const std::string& unit,
                      const std::vector<double>& data,
                      const std::vector<double>& model,
                      const std::vector<double>& equivalent) {
        LinePlot b;
        b.title = what + " " + pair;
        b.x_label = "frequency (Hz)";
        b.y_label = what + " (" + unit + ")";
        b.log_x = true;
        b.height = 200;
        b.series.push_back({"data", "#1f77b4", f.frequency_hz, data});
        if (!model.empty()) {
          PlotSeries m{"identified model", "#d62728", f.frequency_hz, model};
          m.dashed = true;
          b.series.push_back(m);
        }
        if (!equivalent.empty())
          b.series.push_back(
              {"equivalent system", "#2ca02c", f.frequency_hz, equivalent});
        plots << RenderSvg(b);
      };
      plot("magnitude", "dB, " + p.output_unit + " per " + p.input_unit,
           p.magnitude_db, p.model_magnitude_db, p.equivalent_magnitude_db);
      plot("phase", "deg", p.phase_deg, p.model_phase_deg,
           p.equivalent_phase_deg);
      LinePlot c;
      c.title = (p.conditioned ? "partial coherence " : "coherence ") + pair;
      c.x_label = "frequency (Hz)";
      c.y_label = "coherence (-)";
      c.log_x = true;
      c.height = 140;
      c.series = {{"gamma^2", "#2ca02c", f.frequency_hz, p.coherence}};
      c.horizontal_lines = {f.coherence_threshold};
      plots << RenderSvg(c);
    }
    h_ << "</table><p class=\"small\">The model lies within the 95 % band "
          "where |H &minus; H<sub>model</sub>| &le; r|H|, r the radius of "
          "the 95 % confidence circle of the estimate H (Goodman's F "
          "distribution from the coherence and the number of averages), "
          "counted over the frequencies where the model's expected "
          "coherence |H<sub>model</sub>|&sup2;G<sub>xx</sub> / "
          "(|H<sub>model</sub>|&sup2;G<sub>xx</sub> + 2&sigma;&sup2;dt), "
          "&sigma;&sup2; the output's residual variance, is at least "
       << Num(f.coherence_threshold, "%.2g")
       << " (the data's own coherence would select on the noise the circle "
          "is about); H<sub>model</sub> is the model's simulated outputs "
          "through the same windows (it carries the estimator's bias, the "
          "largest difference from G(j&omega;) given in brackets).</p>";
    for (const auto& w : f.warnings)
      h_ << "<div class=\"warn\">" << HtmlEscape(w) << "</div>";
    for (const auto& e : f.equivalent) EquivalentSystem(e);
    h_ << plots.str();
  }

  // The low-order equivalent system: its parameters with sigma and unit and
  // the mismatch cost against the MIL-STD-1797A criterion.
  void EquivalentSystem(const ReportEquivalentSystem& e) {
    const std::string pair = e.output + " / " + e.input;
    h_ << "<h3>Low-order equivalent system " << HtmlEscape(pair) << "</h3><p>"
       << HtmlEscape(e.choice) << " Fitted to the frequency "
       << "response, weighted by its coherence, over " << HtmlEscape(e.band)
       << ":</p><p><code>" << HtmlEscape(e.formula) << "</code></p>";
    md_ << "\n### Low-order equivalent system " << MdEscape(pair) << "\n\n"
        << e.choice << " Over " << e.band << ": `" << e.formula
        << "`\n\n| parameter | value | sigma | unit |\n|---|---|---|---|\n";
    h_ << "<table><tr><th class=\"l\">parameter</th><th>value</th><th>"
          "&sigma;</th><th class=\"l\">unit</th></tr>";
    for (const auto& p : e.parameters) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(p.name) << "</td><td>"
         << Num(p.value, "%.5g") << "</td><td>" << Num(p.sigma, "%.2g")
         << "</td><td class=\"l\">" << HtmlEscape(p.unit) << "</td></tr>";
      md_ << "| " << MdEscape(p.name) << " | " << Num(p.value, "%.5g") << " | "
          << Num(p.sigma, "%.2g") << " | " << MdEscape(p.unit) << " |\n";
    }
    const std::string verdict =
        e.good_match ? "&le; 100: the low-order form describes the response"
                     : "&gt; 100: the low-order form does not describe the "
                       "response";
    h_ << "<tr><td class=\"l\">mismatch cost J</td><td>" << Num(e.cost, "%.4g")
       << "</td><td>&ndash;</td><td class=\"l\">-"
       << "</td></tr></table><p class=\"small\">J " << verdict
       << " (MIL-STD-1797A; Tischler &amp; Remple 2012, ch. 12). &sigma; "
          "from the residual variance of the fit, not a Cram&eacute;r-Rao "
          "bound.</p>";
    md_ << "| mismatch cost J | " << Num(e.cost, "%.4g") << " | - | - |\n\n"
        << (e.good_match ? "J <= 100: a good match" : "J > 100: not a match")
        << " (MIL-STD-1797A); sigma from the residual variance of the fit.\n";
    if (!e.usable)
      h_ << "<div class=\"warn\">The equivalent-system fit is not usable: "
         << HtmlEscape(e.message) << "</div>";
  }

  // The identified model's modes (always, when they could be computed), then
  // the published values of the reference table.
  void Modes() {
    if (!in_.modes || in_.modes->modes.empty()) return;
    h_ << "<h2>Modes of the identified model</h2><table><tr><th "
          "class=\"l\">mode</th><th>eigenvalue (1/s)</th>"
       << "<th>&omega;<sub>n</sub> (rad/s)</th><th>&zeta; (-)</th><th>1/&tau; "
          "(1/s)</th></tr>";
    md_ << "\n## Modes (1 sigma)\n\n| mode | wn (rad/s) | zeta | 1/tau (1/s) "
           "|\n|---|---|---|---|\n";
    for (const auto& m : in_.modes->modes) {
      const ModeCharacteristics& c = m.mode.characteristics;
      const std::string kind = DisplayName(m.mode.kind);
      const auto html = ModeCells(m, " &plusmn; ", "&ndash;");
      const auto md = ModeCells(m, " ± ", "-");
      h_ << "<tr><td class=\"l\">" << HtmlEscape(kind) << "</td><td>"
         << Num(c.eigenvalue.real())
         << (c.oscillatory ? " &plusmn; " + Num(c.eigenvalue.imag()) + "j" : "")
         << "</td><td>" << html[0] << "</td><td>" << html[1] << "</td><td>"
         << html[2] << "</td></tr>";
      md_ << "| " << MdEscape(kind) << " | " << md[0] << " | " << md[1] << " | "
          << md[2] << " |\n";
    }
    h_ << "</table><p class=\"small\">Linearized at "
       << HtmlEscape(in_.modes->linear.description)
       << "; confidence intervals: first order from the parameter covariance "
          "(eigenvalue sensitivities).</p>";
    if (!in_.validation || in_.validation->mode_checks.empty()) return;
    h_ << "<table><tr><th class=\"l\">published "
          "value</th><th>identified</th><th>&sigma;</th><th>published</th>"
       << "<th>relative</th><th>in &sigma;</th><th "
          "class=\"l\">source</th></tr>";
    for (const auto& c : in_.validation->mode_checks) {
      h_ << "<tr><td class=\"l\">"
         << HtmlEscape(c.mode + " " + c.quantity + " (" + c.unit + ")")
         << "</td><td>" << Num(c.estimate) << "</td><td>"
         << Num(c.sigma, "%.2g") << "</td><td>" << Num(c.reference)
         << "</td><td>" << Num(100 * c.relative, "%+.2f") << " %</td><td>"
         << Num(c.sigmas, "%.2f") << "</td><td class=\"l\">"
         << HtmlEscape(c.source) << "</td></tr>";
    }
    h_ << "</table>";
  }

  void Prediction() {
    if (!in_.prediction) return;
    const ReportPrediction& p = *in_.prediction;
    h_ << "<h2>Prediction</h2><p>The identified model flown through <code>"
       << HtmlEscape(p.experiment)
       << "</code>, which the fit did not use.</p><table><tr><th "
          "class=\"l\">segment</th><th class=\"l\">output</th>"
       << "<th>rms</th><th class=\"l\">unit</th><th>Theil</th><th>R&sup2;</th>"
          "<th>whiteness</th><th>max |r(residual, input)|</th></tr>";
    md_ << "\n## Prediction (" << MdEscape(p.experiment)
        << ")\n\n| segment | output | rms | unit | Theil | R^2 "
           "|\n|---|---|---|---|---|---|\n";
    for (const auto& f : p.fits) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(f.segment)
         << "</td><td class=\"l\">" << HtmlEscape(f.output) << "</td><td>"
         << Num(f.rms) << "</td><td class=\"l\">" << HtmlEscape(f.unit)
         << "</td><td>" << Num(f.theil, "%.4f") << "</td><td>"
         << Num(f.r_squared, "%.4f") << "</td><td>"
         << Num(100 * f.whiteness_outside, "%.0f") << " %</td><td>"
         << Num(f.max_input_correlation, "%.3f") << "</td></tr>";
      md_ << "| " << MdEscape(f.segment) << " | " << MdEscape(f.output) << " | "
          << Num(f.rms) << " | " << MdEscape(f.unit) << " | "
          << Num(f.theil, "%.4f") << " | " << Num(f.r_squared, "%.4f")
          << " |\n";
    }
    h_ << "</table>";
  }

  void Convergence() {
    h_ << "<h2>Convergence</h2><table><tr><th>relaxation</th><th>solver "
          "iterations</th><th>cost</th><th>det R</th></tr>";
    int k = 0;
    for (const auto& s : fit_.history) {
      h_ << "<tr><td>" << ++k << "</td><td>" << s.solver_iterations
         << "</td><td>" << Num(s.cost, "%.6g") << "</td><td>"
         << Num(s.det_r, "%.6g") << "</td></tr>";
    }
    h_ << "</table>";
  }

  // What produced these numbers, so a reviewer can reproduce them: the
  // version (with its commit), when and by what command the fit was made,
  // every option of the fit, the initial state of each segment, and the
  // SHA-256 of every input file.
  void Provenance() {
    const FitOptions& o = fit_.experiment.fit;
    h_ << "<h2>Provenance</h2><p>flightid " << HtmlEscape(fit_.version)
       << (fit_.date.empty() ? "" : "; fit made " + HtmlEscape(fit_.date))
       << (fit_.command_line.empty()
               ? ""
               : " by <code>" + HtmlEscape(fit_.command_line) + "</code>")
       << ".</p>";
    auto list = [](const std::vector<std::string>& v) {
      std::string s;
      for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
      return s.empty() ? std::string("(all)") : s;
    };
    std::string noise = "estimated";
    if (!o.estimate_noise) {
      noise = "fixed:";
      for (const auto& [name, variance] : o.noise_variance)
        noise += " " + name + " " + FormatNumber("%.6g", variance);
    }
    const std::vector<std::pair<std::string, std::string>> options = {
        {"method", ToString(o.method)},
        {"start values", ToString(o.start_values)},
        {"outputs", list(o.outputs)},
        {"initial state", ToString(o.initial_state)},
        {"noise", noise},
        {"biases", o.biases.empty() ? "none" : list(o.biases)},
        {"interpolation", ToString(o.interpolation)},
        {"max iterations", std::to_string(o.max_iterations)},
        {"convergence (relative change of det R)",
         FormatNumber("%.3g", o.convergence)},
        {"resample (Hz)",
         o.resample_hz > 0 ? FormatNumber("%.6g", o.resample_hz) : "no"},
        {"robust loss",
         ToString(o.robust_loss) +
             (o.robust_loss == RobustLoss::kNone
                  ? ""
                  : ", scale " + FormatNumber("%.4g", o.robust_scale))},
        {"multiple shooting", ToString(o.multiple_shooting) + ", pieces of " +
                                  FormatNumber("%.4g", o.shooting_interval_s) +
                                  " s"},
        {"stepwise F in / out",
         FormatNumber("%.4g", o.f_in) + " / " + FormatNumber("%.4g", o.f_out)},
    };
    h_ << "<table><tr><th class=\"l\">option</th><th class=\"l\">value"
          "</th></tr>";
    for (const auto& [name, value] : options) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(name)
         << "</td><td class=\"l\"><code>" << HtmlEscape(value)
         << "</code></td></tr>";
    }
    h_ << "</table>";
    InitialStates();
    md_ << "\n## Provenance\n\n- flightid " << MdEscape(fit_.version)
        << (fit_.date.empty() ? "" : ", fit made " + MdEscape(fit_.date))
        << "\n";
    if (!fit_.command_line.empty())
      md_ << "- command: `" << MdEscape(fit_.command_line) << "`\n";
    if (fit_.files.empty()) return;
    h_ << "<table><tr><th class=\"l\">input</th><th class=\"l\">file</th><th "
          "class=\"l\">SHA-256</th></tr>";
    md_ << "\n| input | file | SHA-256 |\n|---|---|---|\n";
    for (const auto& f : fit_.files) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(f.role)
         << "</td><td class=\"l\"><code>" << HtmlEscape(f.path)
         << "</code></td><td class=\"l\"><code>" << HtmlEscape(f.sha256)
         << "</code></td></tr>";
      md_ << "| " << MdEscape(f.role) << " | `" << MdEscape(f.path) << "` | `"
          << f.sha256 << "` |\n";
    }
    h_ << "</table>";
  }

  // The state each segment started from (given, first sample or estimated),
  // in the model's state order and SI units.
  void InitialStates() {
    if (fit_.segments.empty()) return;
    h_ << "<table><tr><th class=\"l\">initial state</th>";
    const Eigen::Index n = fit_.segments.front().initial_state.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      const bool named = in_.model && k < in_.model->states.size();
      h_ << "<th>"
         << (named ? HtmlEscape(in_.model->states[k].name) + " (" +
                         HtmlEscape(in_.model->states[k].DisplayUnit()) + ")"
                   : "x" + std::to_string(i + 1))
         << "</th>";
    }
    h_ << "</tr>";
    for (const auto& s : fit_.segments) {
      h_ << "<tr><td class=\"l\">" << HtmlEscape(s.name) << "</td>";
      for (Eigen::Index i = 0; i < s.initial_state.size(); ++i)
        h_ << "<td>" << Num(s.initial_state[i], "%.6g") << "</td>";
      h_ << "</tr>";
    }
    h_ << "</table><p class=\"small\">initial states: "
       << HtmlEscape(ToString(fit_.experiment.fit.initial_state))
       << " (given values of the experiment file take precedence).</p>";
  }

  const ReportInputs& in_;
  const FitSummary& fit_;
  std::ostringstream h_, md_;
};

}  // namespace

IdentificationReport BuildIdentificationReport(const ReportInputs& inputs) {
  FLIGHTID_CHECK(inputs.fit != nullptr);
  return ReportWriter(inputs).Write();
}

}  // namespace flightid
