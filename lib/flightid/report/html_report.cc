// The identification report (flightid/report/html_report.h): the writer's
// page (inline CSS, the one-page summary a reviewer signs and its print style
// sheet), its header, summary, warnings, data, model and provenance sections,
// and the table cells every section uses; the results are written in
// html_report_results.cc.
#include "flightid/report/html_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/fit_metrics.h"
#include "flightid/report/internal/report_writer.h"
#include "flightid/report/svg_plot.h"

namespace flightid::internal {

std::string Num(double v, const char* f) {
  return std::isfinite(v) ? FormatNumber(f, v) : "&ndash;";
}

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

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                         "#9467bd", "#ff7f0e", "#8c564b"};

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

}  // namespace

IdentificationReport ReportWriter::Write() {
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

void ReportWriter::Header() {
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
     << fit_.relaxations << " noise relaxations and " << fit_.solver_iterations
     << " solver iterations (" << Num(fit_.wall_time_s * 1000, "%.3g")
     << " ms): " << HtmlEscape(fit_.message) << "</p>";
  md_ << "# Identification report: " << MdEscape(name) << "\n\n"
      << "- experiment: `" << MdEscape(fit_.experiment.path) << "`\n"
      << "- " << (converged ? "converged" : "NOT converged") << ": "
      << MdEscape(fit_.message) << "\n";
}

// The page a reviewer signs: the free model parameters with their
// standard errors (and the reference's verdict), the identified modes, the
// warnings counted, and where the numbers came from.
void ReportWriter::Summary() {
  std::map<std::string, const DerivativeCheck*> checks;
  if (in_.validation) {
    for (const auto& c : in_.validation->derivatives) checks[c.name] = &c;
  }
  h_ << "<h2>Summary for review</h2><table><tr><th class=\"l\">parameter"
        "</th><th>estimate</th><th>&sigma;</th><th>&sigma; corrected</th>"
        "<th class=\"l\">unit</th>"
     << (in_.validation ? "<th>reference</th><th>result</th>" : "") << "</tr>";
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
     << (warnings ? " (listed below the summary)" : "") << "; fitted outputs:";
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

std::string ReportWriter::MethodText() const {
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
void ReportWriter::Warnings() {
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

void ReportWriter::Data() {
  h_ << "<h2>Data</h2><table><tr><th class=\"l\">segment</th><th "
        "class=\"l\">file</th><th>samples</th><th>t begin (s)</th>"
     << "<th>t end (s)</th><th>dt (s)</th><th>rate (Hz)</th></tr>";
  for (const auto& s : fit_.segments) {
    h_ << "<tr><td class=\"l\">" << HtmlEscape(s.name)
       << "</td><td class=\"l\"><code>" << HtmlEscape(s.file)
       << "</code></td><td>" << s.samples() << "</td><td>"
       << Num(s.time.empty() ? NAN : s.time.front()) << "</td><td>"
       << Num(s.time.empty() ? NAN : s.time.back()) << "</td><td>" << Num(s.dt)
       << "</td><td>" << Num(1 / s.dt) << "</td></tr>";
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
         << HtmlEscape(c.unit_text.empty() ? "SI" : c.unit_text) << "</td><td>"
         << Num(c.shift) << "</td></tr>";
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

void ReportWriter::Model() {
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

// What produced these numbers, so a reviewer can reproduce them: the
// version (with its commit), when and by what command the fit was made,
// every option of the fit, the initial state of each segment, and the
// SHA-256 of every input file.
void ReportWriter::Provenance() {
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
      << (fit_.date.empty() ? "" : ", fit made " + MdEscape(fit_.date)) << "\n";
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
void ReportWriter::InitialStates() {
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

}  // namespace flightid::internal

namespace flightid {

using internal::ReportWriter;

IdentificationReport BuildIdentificationReport(const ReportInputs& inputs) {
  FLIGHTID_CHECK(inputs.fit != nullptr);
  return ReportWriter(inputs).Write();
}

}  // namespace flightid
