#include "flightid/pipeline/report_pipeline.h"

#include <cmath>
#include <optional>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/frequency/transfer_function.h"
#include "flightid/io/fit_files.h"
#include "flightid/pipeline/predict_pipeline.h"
#include "flightid/pipeline/validate_pipeline.h"

namespace flightid {

namespace {

std::vector<double> Values(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// The typed section of the report from the frequency responses.
ReportFrequencyResponses ForReport(const FrequencyResponseSummary& s,
                                   const FrequencyResponseOptions& options,
                                   const std::string& choice) {
  ReportFrequencyResponses r;
  const Eigen::VectorXd& w = s.frequencies_rad_per_s;
  for (Eigen::Index m = 0; m < w.size(); ++m)
    r.frequency_hz.push_back(w[m] / (2 * M_PI));
  r.coherence_threshold = options.coherence_threshold;
  r.description =
      "Non-parametric frequency responses of the fit's data: Hann "
      "windows of";
  for (size_t i = 0; i < s.window_lengths_s.size(); ++i)
    r.description +=
        (i ? ", " : " ") + FormatNumber("%.4g", s.window_lengths_s[i]);
  r.description += " s combined (composite), " +
                   FormatNumber("%.4g", r.frequency_hz.front()) + " to " +
                   FormatNumber("%.4g", r.frequency_hz.back()) + " Hz.";
  for (const auto& n : s.notes) r.description += " " + n + ".";
  if (!s.model_description.empty())
    r.description += " Identified model: " + s.model_description + ".";
  for (const PairFrequencyResponse& p : s.pairs) {
    ReportBodePair b;
    b.output = p.output;
    b.input = p.input;
    b.output_unit = p.output_unit;
    b.input_unit = p.input_unit;
    b.conditioned = p.conditioned;
    const Eigen::VectorXd phase = p.PhaseDeg();
    b.magnitude_db = Values(p.MagnitudeDb());
    b.phase_deg = Values(phase);
    b.coherence = Values(p.coherence);
    if (p.model_response.size()) {
      const auto bode = BodeMagnitudeDbAndPhaseDeg(p.model_response);
      b.model_magnitude_db = Values(bode.first);
      b.model_phase_deg = Values(AlignPhaseDeg(phase, bode.second));
      b.model_within_band = p.model_within_band;
      b.coherent_frequencies = p.coherent_frequencies;
      b.estimator_bias_db = p.estimator_bias_db;
      b.estimator_bias_deg = p.estimator_bias_deg;
    }
    if (s.equivalent && s.equivalent->request.output == p.output &&
        s.equivalent->request.input == p.input) {
      b.equivalent_magnitude_db = Values(s.equivalent->magnitude_db);
      b.equivalent_phase_deg = Values(s.equivalent->phase_deg);
    }
    r.pairs.push_back(std::move(b));
  }
  if (s.equivalent) {
    const EquivalentSystemFit& fit = *s.equivalent;
    const PairFrequencyResponse* pair =
        s.Find(fit.request.output, fit.request.input);
    ReportEquivalentSystem e;
    e.output = fit.request.output;
    e.input = fit.request.input;
    e.formula = fit.Formula();
    e.band =
        FormatNumber("%.4g", fit.request.min_frequency_rad_per_s) + " to " +
        FormatNumber("%.4g", fit.request.max_frequency_rad_per_s) + " rad/s (" +
        std::to_string(fit.summary.frequencies_used) + " frequencies)";
    for (const auto& v : fit.Parameters(pair ? pair->ResponseUnit() : ""))
      e.parameters.push_back({v.name, v.value, v.sigma, v.unit});
    e.cost = fit.summary.cost;
    e.good_match = fit.summary.IsGoodMatch();
    e.usable = fit.summary.IsSolutionUsable();
    e.message = fit.summary.message;
    e.choice = choice;
    r.equivalent.push_back(std::move(e));
  }
  r.warnings = s.warnings;
  return r;
}

// The default equivalent system of a frequency-domain fit: of the pair with
// the highest mean coherence, the MIL-STD-1797A short-period form K (s +
// 1/T_theta2) e^{-tau s} / (s^2 + 2 zeta wn s + wn^2) over 0.1-10 rad/s (the
// standard's band). Fitted into `s` (its Bode curves with the pair's), and the
// sentence that says so.
std::string DefaultEquivalentSystem(FrequencyResponseSummary* s) {
  const PairFrequencyResponse* best = nullptr;
  double best_mean = -1;
  for (const PairFrequencyResponse& p : s->pairs) {
    double sum = 0;
    int n = 0;
    for (Eigen::Index m = 0; m < p.coherence.size(); ++m)
      if (std::isfinite(p.coherence[m])) sum += p.coherence[m], ++n;
    if (n > 0 && sum / n > best_mean) best = &p, best_mean = sum / n;
  }
  if (!best) return "";
  EquivalentSystemRequest r;
  r.output = best->output;
  r.input = best->input;
  try {
    s->equivalent =
        FitEquivalentSystemTo(r, s->frequencies_rad_per_s, best->response,
                              best->coherence, best->PhaseDeg());
  } catch (const InputError&) {
    return "";  // no frequency of the pair in 0.1-10 rad/s
  }
  return "The default for a frequency-domain fit: the pair with the highest "
         "mean coherence (" +
         FormatNumber("%.3f", best_mean) +
         ") in the short-period form of MIL-STD-1797A (numerator 1, "
         "denominator 2); choose another with flightid report "
         "--equivalent=output/input:numerator/denominator.";
}

}  // namespace

IdentificationReport ReportFit(const FittedModel& fitted,
                               const ReportOptions& options) {
  ReportInputs in;
  in.fit = &fitted.fit;
  in.model = &fitted.model->definition();
  in.folder = fitted.folder;
  FitSummary fit_with_notes;  // the fit, plus what the report found
  std::optional<FitValidation> validation;
  std::optional<FittedModes> modes;
  std::vector<std::string> notes = fitted.notes;
  std::string reference = options.reference;
  double sigma_limit = options.sigma_limit > 0 ? options.sigma_limit : 3.0;
  if (reference.empty() && options.use_folder_requests) {
    if (auto r = io::ReadValidationRequest(fitted.folder)) {
      reference = r->reference;
      if (!(options.sigma_limit > 0)) sigma_limit = r->sigma_limit;
    }
  }
  try {
    if (!reference.empty()) {
      validation = ValidateFit(fitted, reference, {sigma_limit});
      in.validation = &validation->report;
      in.modes = &validation->modes;
    } else {
      modes = ModesOf(fitted, OperatingPointOf(fitted));
      in.modes = &*modes;
    }
  } catch (const NumericalError& e) {
    notes.push_back(std::string("no modes: ") + e.what());
  }
  std::optional<ReportPrediction> prediction;
  std::string experiment = options.prediction_experiment;
  if (experiment.empty() && options.use_folder_requests) {
    if (auto p = io::ReadPredictionRequest(fitted.folder)) experiment = *p;
  }
  if (!experiment.empty()) {
    const PredictionSummary p =
        PredictWithFit(fitted, LoadExperiment(experiment));
    prediction = ReportPrediction{experiment, p.fits};
    in.prediction = &*prediction;
  }
  // Bode plots, when the experiment has a band or an equivalent system is
  // asked for; for a frequency-domain fit an equivalent system by default.
  std::optional<ReportFrequencyResponses> bode;
  if (fitted.fit.experiment.fit.has_band() || options.equivalent) {
    FrequencyResponseOptions f;
    f.equivalent = options.equivalent;
    try {
      FrequencyResponseSummary s =
          EstimateFrequencyResponses(ResponseData::Of(fitted.fit), f, fitted);
      std::string choice = "Asked for (--equivalent).";
      if (!s.equivalent && IsFrequencyDomain(fitted.fit.method)) {
        choice = DefaultEquivalentSystem(&s);
      }
      bode = ForReport(s, f, choice);
      in.frequency_responses = &*bode;
    } catch (const NumericalError& e) {
      notes.push_back(std::string("no frequency responses: ") + e.what());
    }
  }
  if (!notes.empty()) {
    fit_with_notes = fitted.fit;
    for (const auto& n : notes) fit_with_notes.warnings.push_back(n);
    in.fit = &fit_with_notes;
  }
  return BuildIdentificationReport(in);
}

}  // namespace flightid
