// The printed summary and the CSV files of `flightid frequency-response`
// (flightid/pipeline/frequency_response_pipeline.h).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "flightid/core/csv_writer.h"
#include "flightid/core/format.h"
#include "flightid/frequency/transfer_function.h"
#include "flightid/pipeline/frequency_response_pipeline.h"

namespace flightid {

namespace {
std::string Hz(double w) { return FormatNumber("%.4g", w / (2 * M_PI)); }
}  // namespace

std::string PairFrequencyResponse::ResponseUnit() const {
  return "(" + output_unit + ")/(" + input_unit + ")";
}

std::string FrequencyResponseSummary::FormatText() const {
  std::ostringstream o;
  const Eigen::VectorXd& w = frequencies_rad_per_s;
  o << "frequency responses at " << w.size()
    << (resolution_spaced ? " evenly " : " log-") << "spaced frequencies, "
    << Hz(w[0]) << " to " << Hz(w[w.size() - 1]) << " Hz; Hann windows of";
  for (size_t i = 0; i < window_lengths_s.size(); ++i)
    o << (i ? ", " : " ") << FormatNumber("%.4g", window_lengths_s[i]);
  o << " s combined (composite)\n";
  for (const auto& n : notes) o << "note: " << n << "\n";
  if (!model_description.empty()) o << "model: " << model_description << "\n";
  char b[256];
  std::snprintf(b, sizeof(b), "  %-16s %-11s %8s %8s %-22s %s\n", "pair",
                "method", "mean g2", "min g2", "coherent everywhere",
                "model within the 95 % band");
  o << b;
  for (const auto& p : pairs) {
    double sum = 0, lo = INFINITY;
    int n = 0;
    for (Eigen::Index m = 0; m < p.coherence.size(); ++m) {
      if (!std::isfinite(p.coherence[m])) continue;
      sum += p.coherence[m], lo = std::min(lo, p.coherence[m]), ++n;
    }
    std::string model = "-";
    if (p.model_response.size()) {
      model = std::isfinite(p.model_within_band)
                  ? std::to_string(p.within_frequencies) + " of " +
                        std::to_string(p.coherent_frequencies) +
                        (p.expected_coherence.size() ? " informative"
                                                     : " coherent") +
                        " frequencies (" +
                        FormatNumber("%.0f", 100 * p.model_within_band) + " %)"
                  : "no frequency to check";
      if (std::isfinite(p.estimator_bias_db))
        model += " (estimator bias up to " +
                 FormatNumber("%.2f", p.estimator_bias_db) + " dB, " +
                 FormatNumber("%.1f", p.estimator_bias_deg) + " deg)";
    }
    std::snprintf(b, sizeof(b), "  %-16s %-11s %8.3f %8.3f %-22s %s\n",
                  (p.output + "/" + p.input).c_str(),
                  p.conditioned ? "conditioned" : "ordinary", n ? sum / n : 0.0,
                  n ? lo : 0.0,
                  p.low_coherence.empty() ? "yes" : "no (see warnings)",
                  model.c_str());
    o << b;
  }
  if (!model_description.empty())
    o << "  (within: |H - H_model| <= r |H|, r the 95 % confidence radius of "
         "H from the coherence and the averages; H_model the model's "
         "simulated outputs through the same windows, else G(jw); "
         "informative: the model's expected coherence |H_model|^2 G_xx / "
         "(|H_model|^2 G_xx + 2 sigma^2 dt) >= "
      << FormatNumber("%.2f", coherence_threshold)
      << ", sigma^2 the residual variance of the output)\n";
  for (const auto& wtext : warnings) o << "warning: " << wtext << "\n";
  if (equivalent) {
    const PairFrequencyResponse* p =
        Find(equivalent->request.output, equivalent->request.input);
    o << equivalent->FormatText(p ? p->ResponseUnit() : "");
  }
  return o.str();
}

std::string FrequencyResponseSummary::Csv() const {
  CsvWriter c;
  c.Comment(
      "frequency responses (flightid frequency-response): H = output/input, "
      "e^{-jwt}; coherence ordinary or, when conditioned, partial; "
      "magnitude_random_error eps and confidence_radius_95 (Goodman's 95 % "
      "circle of H) are fractions of |H|");
  if (!model_description.empty())
    c.Comment("model (model_* columns, the 95 % bands drawn about it): " +
              model_description);
  bool with_model = false;
  for (const auto& p : pairs)
    with_model = with_model || p.model_response.size();
  c.Text("output")
      .Text("input")
      .Text("frequency_hz")
      .Text("frequency_rad_per_s");
  c.Text("magnitude_db").Text("phase_deg").Text("coherence");
  c.Text("magnitude_random_error").Text("phase_random_error_deg");
  c.Text("confidence_radius_95").Text("conditioned");
  if (with_model) {
    c.Text("model_magnitude_db").Text("model_phase_deg");
    c.Text("model_estimate_magnitude_db").Text("model_estimate_phase_deg");
  }
  c.EndRow();
  const Eigen::VectorXd& w = frequencies_rad_per_s;
  for (const auto& p : pairs) {
    const Eigen::VectorXd mag = p.MagnitudeDb(), phase = p.PhaseDeg();
    Eigen::VectorXd model_mag, model_phase, estimate_mag, estimate_phase;
    if (p.model_response.size()) {
      const auto bode = BodeMagnitudeDbAndPhaseDeg(p.model_response);
      model_mag = bode.first;
      model_phase = AlignPhaseDeg(phase, bode.second);
    }
    if (p.model_estimate.size()) {
      const auto bode = BodeMagnitudeDbAndPhaseDeg(p.model_estimate);
      estimate_mag = bode.first;
      estimate_phase = AlignPhaseDeg(phase, bode.second);
    }
    for (Eigen::Index m = 0; m < w.size(); ++m) {
      c.Text(p.output).Text(p.input);
      c.Number(w[m] / (2 * M_PI)).Number(w[m]);
      c.Number(mag[m]).Number(phase[m]).Number(p.coherence[m]);
      c.Number(p.magnitude_random_error[m])
          .Number(p.magnitude_random_error[m] * 180 / M_PI);
      c.Number(p.confidence_radius[m]).Text(p.conditioned ? "yes" : "no");
      if (with_model) {
        if (p.model_response.size()) {
          c.Number(model_mag[m]).Number(model_phase[m]);
        } else {
          c.Empty().Empty();
        }
        if (p.model_estimate.size()) {
          c.Number(estimate_mag[m]).Number(estimate_phase[m]);
        } else {
          c.Empty().Empty();
        }
      }
      c.EndRow();
    }
  }
  return c.Release();
}

std::string FrequencyResponseSummary::EquivalentCsv() const {
  if (!equivalent) return "";
  const EquivalentSystemFit& e = *equivalent;
  const PairFrequencyResponse* p = Find(e.request.output, e.request.input);
  CsvWriter c;
  std::istringstream text(e.FormatText(p ? p->ResponseUnit() : ""));
  for (std::string line; std::getline(text, line);) c.Comment(line);
  c.Text("frequency_hz").Text("frequency_rad_per_s").Text("magnitude_db");
  c.Text("phase_deg").Text("coherence").Text("equivalent_magnitude_db");
  c.Text("equivalent_phase_deg").Text("in_band");
  c.EndRow();
  const Eigen::VectorXd mag = p->MagnitudeDb(), phase = p->PhaseDeg();
  const Eigen::VectorXd& w = frequencies_rad_per_s;
  for (Eigen::Index m = 0; m < w.size(); ++m) {
    c.Number(w[m] / (2 * M_PI)).Number(w[m]).Number(mag[m]).Number(phase[m]);
    c.Number(p->coherence[m]).Number(e.magnitude_db[m]).Number(e.phase_deg[m]);
    c.Text(w[m] >= e.request.min_frequency_rad_per_s &&
                   w[m] <= e.request.max_frequency_rad_per_s
               ? "yes"
               : "no");
    c.EndRow();
  }
  return c.Release();
}

}  // namespace flightid
