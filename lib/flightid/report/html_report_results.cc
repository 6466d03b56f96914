// The results sections of the identification report
// (flightid/report/html_report.h, written by the ReportWriter of
// flightid/report/internal/report_writer.h): estimates with the reference
// comparison and the noise covariance, the filter error's process noise, the
// correlation matrix as a colored grid, time histories and residuals with
// their whiteness band, Bode plots of data, model and equivalent system, the
// modes with their published values, the prediction and the convergence
// history.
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

namespace {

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

}  // namespace

// Estimates with the reference comparison, then R.
void ReportWriter::Estimates() {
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
void ReportWriter::ProcessNoise() {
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
       << Num(e.start, "%.4g") << "</td><td class=\"l\">" << HtmlEscape(e.unit)
       << "</td></tr>";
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

void ReportWriter::Correlation() {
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
void ReportWriter::TimeHistories() {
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
      for (size_t k = 1; k < ac.size(); ++k) outside += std::abs(ac[k]) > band;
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
void ReportWriter::FrequencyResponses() {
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
                                    Num(p.estimator_bias_db, "%.2f") + " dB, " +
                                    Num(p.estimator_bias_deg, "%.1f") + " deg)"
                              : "")
                   : "no coherent frequency");
    const char* kind = p.conditioned ? "conditioned (MISO)" : "ordinary";
    h_ << "<tr><td class=\"l\">" << HtmlEscape(pair) << "</td><td class=\"l\">"
       << kind << "</td><td>" << Num(n ? sum / n : NAN, "%.3f") << "</td><td>"
       << within << "</td></tr>";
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
void ReportWriter::EquivalentSystem(const ReportEquivalentSystem& e) {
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
void ReportWriter::Modes() {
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
       << "</td><td>" << Num(c.estimate) << "</td><td>" << Num(c.sigma, "%.2g")
       << "</td><td>" << Num(c.reference) << "</td><td>"
       << Num(100 * c.relative, "%+.2f") << " %</td><td>"
       << Num(c.sigmas, "%.2f") << "</td><td class=\"l\">"
       << HtmlEscape(c.source) << "</td></tr>";
  }
  h_ << "</table>";
}

void ReportWriter::Prediction() {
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
        << Num(f.theil, "%.4f") << " | " << Num(f.r_squared, "%.4f") << " |\n";
  }
  h_ << "</table>";
}

void ReportWriter::Convergence() {
  h_ << "<h2>Convergence</h2><table><tr><th>relaxation</th><th>solver "
        "iterations</th><th>cost</th><th>det R</th></tr>";
  int k = 0;
  for (const auto& s : fit_.history) {
    h_ << "<tr><td>" << ++k << "</td><td>" << s.solver_iterations << "</td><td>"
       << Num(s.cost, "%.6g") << "</td><td>" << Num(s.det_r, "%.6g")
       << "</td></tr>";
  }
  h_ << "</table>";
}

}  // namespace flightid::internal
