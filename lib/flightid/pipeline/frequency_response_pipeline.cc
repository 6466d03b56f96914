#include "flightid/pipeline/frequency_response_pipeline.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <sstream>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/frequency/transfer_function.h"
#include "flightid/identify/prediction.h"
#include "flightid/models/linearize.h"
#include "flightid/pipeline/fit_pipeline.h"

namespace flightid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Complex = std::complex<double>;

std::string Hz(double w) { return FormatNumber("%.4g", w / (2 * M_PI)); }

bool Varies(const Eigen::VectorXd& x) {
  if (x.size() < 2) return false;
  const double lo = x.minCoeff(), hi = x.maxCoeff();
  return hi - lo > 1e-12 * (1.0 + std::max(std::abs(lo), std::abs(hi)));
}

}  // namespace

bool FrequencyResponseOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  const bool band = min_frequency_hz != 0 || max_frequency_hz != 0;
  if (band && !(min_frequency_hz > 0 && max_frequency_hz > min_frequency_hz))
    return fail("the band must be f0-f1 Hz with 0 < f0 < f1");
  if (frequencies < 2 || frequencies > 100000)
    return fail("the number of frequencies must be 2 to 100000");
  for (double L : window_lengths_s) {
    if (!(L > 0) || !std::isfinite(L))
      return fail("window lengths must be positive (s)");
  }
  if (!(overlap_fraction >= 0 && overlap_fraction <= 0.95))
    return fail("the overlap must be in [0, 0.95]");
  if (!(coherence_threshold > 0 && coherence_threshold < 1))
    return fail("the coherence threshold must be in (0, 1)");
  if (!(input_coherence_threshold > 0 && input_coherence_threshold < 1))
    return fail("the input coherence threshold must be in (0, 1)");
  return true;
}

Eigen::VectorXd PairFrequencyResponse::MagnitudeDb() const {
  return BodeMagnitudeDbAndPhaseDeg(response).first;
}
Eigen::VectorXd PairFrequencyResponse::PhaseDeg() const {
  return BodeMagnitudeDbAndPhaseDeg(response).second;
}

ResponseData ResponseData::Of(const Experiment& e) {
  ResponseData d;
  const ModelDefinition& def = e.model->definition();
  for (const auto& u : def.inputs) {
    d.input_names.push_back(u.name);
    d.input_units.push_back(u.DisplayUnit());
  }
  for (int o : e.fit_outputs) {
    d.output_names.push_back(def.outputs[static_cast<size_t>(o)].name);
    d.output_units.push_back(def.outputs[static_cast<size_t>(o)].DisplayUnit());
  }
  for (const Segment& s : e.segments) {
    d.segments.push_back(s.name);
    d.sample_periods_s.push_back(s.dt);
    d.inputs.push_back(s.inputs);
    d.outputs.push_back(s.measured);
  }
  d.band_min_hz = e.spec.fit.band_min_hz;
  d.band_max_hz = e.spec.fit.band_max_hz;
  return d;
}

ResponseData ResponseData::Of(const FitSummary& fit) {
  ResponseData d;
  d.input_names = fit.input_names;
  d.input_units = fit.input_units;
  d.output_names = fit.output_names;
  d.output_units = fit.output_units;
  for (const SegmentTimeHistory& s : fit.segments) {
    d.segments.push_back(s.name);
    d.sample_periods_s.push_back(s.dt);
    d.inputs.push_back(s.inputs);
    d.outputs.push_back(s.measured);
    d.model_outputs.push_back(s.model);
  }
  d.band_min_hz = fit.experiment.fit.band_min_hz;
  d.band_max_hz = fit.experiment.fit.band_max_hz;
  return d;
}

const PairFrequencyResponse* FrequencyResponseSummary::Find(
    const std::string& output, const std::string& input) const {
  for (const auto& p : pairs) {
    if (p.output == output && p.input == input) return &p;
  }
  return nullptr;
}

ComparedModel ComparedModelOf(const FittedModel& fitted) {
  ComparedModel m;
  m.model = fitted.model;
  m.values = fitted.values;
  m.point = OperatingPointOf(fitted);
  m.description = fitted.model->definition().name + " at " +
                  m.point.description + " (" + fitted.folder + ")";
  return m;
}

ComparedModel ExperimentModelAt(const Experiment& e,
                                const ParameterSet& parameters,
                                const std::string& source,
                                ResponseData* data) {
  const PredictionSummary flown =
      Predict(e, parameters, e.spec.fit.interpolation);
  data->model_outputs = flown.model_outputs;
  // A fit of the experiment's maneuvers at these values, without estimates:
  // what OperatingPointOf flies the model through for a nonlinear model.
  FittedModel f;
  f.folder = e.spec.model_file + " " + source;  // for OperatingPointOf's errors
  f.model = e.model;
  for (const auto& p : e.model->definition().parameters) {
    const int i = parameters.Find(p.name);
    f.values.push_back(i >= 0 ? parameters[i].value : p.value);
  }
  f.fit.experiment = e.spec;
  for (const Segment& s : e.segments)
    f.fit.segments.push_back(TimeHistoryOf(s));
  ComparedModel m = ComparedModelOf(f);
  m.description = e.model->definition().name + " (" + e.spec.model_file + ") " +
                  source + ", linearized at " + m.point.description;
  return m;
}

FrequencyResponseSummary EstimateFrequencyResponses(
    const ResponseData& data,
    const FrequencyResponseOptions& options,
    const FittedModel& model) {
  const ComparedModel m = ComparedModelOf(model);
  return EstimateFrequencyResponses(data, options, &m);
}

FrequencyResponseSummary EstimateFrequencyResponses(
    const ResponseData& d,
    const FrequencyResponseOptions& options,
    const ComparedModel* model) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("frequency response: " + why);
  const size_t S = d.inputs.size();
  const Eigen::Index q = static_cast<Eigen::Index>(d.input_names.size());
  if (S == 0 || q == 0 || d.output_names.empty())
    throw InputError("frequency response: no maneuver, input or output");
  FrequencyResponseSummary out;
  // The model's outputs pass through the estimator with the data when the
  // model is compared and they are there.
  const bool reference = model && d.model_outputs.size() == S;
  for (size_t g = 0; reference && g < S; ++g) {
    if (d.model_outputs[g].rows() != d.outputs[g].rows() ||
        d.model_outputs[g].cols() != d.outputs[g].cols())
      throw InputError("frequency response: segment " + d.segments[g] +
                       " has " + std::to_string(d.model_outputs[g].rows()) +
                       " model samples for " +
                       std::to_string(d.outputs[g].rows()) + " measured");
  }
  // Window lengths.
  double shortest = INFINITY, slowest_rate = INFINITY, largest_dt = 0;
  for (size_t g = 0; g < S; ++g) {
    const double dt = d.sample_periods_s[g];
    shortest =
        std::min(shortest, static_cast<double>(d.inputs[g].rows() - 1) * dt);
    slowest_rate = std::min(slowest_rate, 1.0 / dt);
    largest_dt = std::max(largest_dt, dt);
  }
  std::vector<double> windows = options.window_lengths_s;
  if (windows.empty()) windows = {shortest / 2, shortest / 4, shortest / 8};
  std::sort(windows.begin(), windows.end(), std::greater<double>());
  out.window_lengths_s = windows;
  // The band and the log-spaced frequencies.
  double f0 = options.min_frequency_hz, f1 = options.max_frequency_hz;
  if (f1 == 0) f0 = d.band_min_hz, f1 = d.band_max_hz;
  if (f1 == 0) {
    f0 = 2.0 / windows.front();
    f1 = slowest_rate / 5.0;
    out.notes.push_back("band " + FormatNumber("%.4g", f0) + " to " +
                        FormatNumber("%.4g", f1) +
                        " Hz (two cycles of the longest window to a fifth of "
                        "the sample rate; set fit: band: to choose)");
  }
  if (!(f0 > 0)) f0 = 1.0 / windows.front();
  if (!(f1 < 0.5 / largest_dt))
    throw InputError("frequency response: the band's upper end " +
                     FormatNumber("%.4g", f1) +
                     " Hz is not below the Nyquist frequency " +
                     FormatNumber("%.4g", 0.5 / largest_dt) + " Hz");
  if (!(f1 > f0))
    throw InputError("frequency response: the band " +
                     FormatNumber("%.4g", f0) + " to " +
                     FormatNumber("%.4g", f1) + " Hz is empty");
  // Log-spaced, or every 3/T_w from f0 (nearly independent estimates).
  const double step_hz = 3.0 / windows.back();
  const int M = options.resolution_spaced
                    ? 1 + static_cast<int>(std::floor((f1 - f0) / step_hz))
                    : options.frequencies;
  Eigen::VectorXd w(M);
  for (int m = 0; m < M; ++m) {
    w[m] = 2 * M_PI *
           (options.resolution_spaced ? f0 + m * step_hz
                                      : f0 * std::pow(f1 / f0, m / (M - 1.0)));
  }
  out.frequencies_rad_per_s = w;
  out.resolution_spaced = options.resolution_spaced;
  out.coherence_threshold = options.coherence_threshold;
  if (options.resolution_spaced)
    out.notes.push_back(
        std::to_string(M) + " frequencies every " +
        FormatNumber("%.4g", step_hz) + " Hz (3/T of the " +
        FormatNumber("%.4g", windows.back()) +
        " s window: nearly independent estimates, so the count within the "
        "95 % band is binomial)");
  SpectralOptions spectral;
  spectral.overlap_fraction = options.overlap_fraction;
  // A window is used in a maneuver that holds two segments of it at least
  // (one segment has coherence 1 and no confidence region).
  auto fits = [&](size_t g, double L) {
    return L * (2.0 - options.overlap_fraction) <=
           static_cast<double>(d.inputs[g].rows() - 1) * d.sample_periods_s[g] +
               1e-9;
  };
  for (double L : windows) {
    bool any = false;
    for (size_t g = 0; g < S; ++g) any = any || fits(g, L);
    if (!any)
      throw InputError(
          "frequency response: the window of " + FormatNumber("%.4g", L) +
          " s does not fit twice in any maneuver (two segments overlapping " +
          FormatNumber("%.0f", 100 * options.overlap_fraction) + " % need " +
          FormatNumber("%.4g", L * (2.0 - options.overlap_fraction)) +
          " s; the shortest maneuver is " + FormatNumber("%.4g", shortest) +
          " s): give shorter --windows");
  }
  // Correlated inputs?
  bool correlated = false;
  if (q > 1) {
    double worst = 0;
    std::string between;
    for (size_t g = 0; g < S; ++g) {
      spectral.window_length_s = windows.back();
      if (!fits(g, spectral.window_length_s)) continue;
      for (Eigen::Index a = 0; a < q; ++a) {
        for (Eigen::Index b = a + 1; b < q; ++b) {
          if (!Varies(d.inputs[g].col(a)) || !Varies(d.inputs[g].col(b)))
            continue;
          const SpectralEstimate e =
              EstimateFrequencyResponse(d.inputs[g].col(a), d.inputs[g].col(b),
                                        d.sample_periods_s[g], w, spectral);
          for (Eigen::Index m = 0; m < M; ++m) {
            if (e.coherence[m] > worst) {
              worst = e.coherence[m];
              between = d.input_names[static_cast<size_t>(a)] + " and " +
                        d.input_names[static_cast<size_t>(b)] + " at " +
                        Hz(w[m]) + " Hz in " + d.segments[g];
            }
          }
        }
      }
    }
    correlated = worst > options.input_coherence_threshold;
    out.notes.push_back(
        std::string(correlated ? "inputs correlated" : "inputs uncorrelated") +
        ": the largest coherence between two inputs is " +
        FormatNumber("%.2f", worst) +
        (between.empty() ? "" : " (" + between + ")") +
        (correlated ? ", above " : ", not above ") +
        FormatNumber("%.2f", options.input_coherence_threshold) +
        (correlated ? ": conditioned (MISO) responses"
                    : ": single-input responses"));
  }
  for (size_t o = 0; o < d.output_names.size(); ++o) {
    const Eigen::Index oc = static_cast<Eigen::Index>(o);
    if (!correlated) {
      for (Eigen::Index i = 0; i < q; ++i) {
        std::vector<SpectralEstimate> maneuvers;
        for (size_t g = 0; g < S; ++g) {
          if (!Varies(d.inputs[g].col(i))) continue;
          std::vector<double> use;
          for (double L : windows)
            if (fits(g, L)) use.push_back(L);
          if (use.empty()) continue;
          const Eigen::VectorXd y_model =
              reference ? Eigen::VectorXd(d.model_outputs[g].col(oc))
                        : Eigen::VectorXd();
          maneuvers.push_back(EstimateCompositeFrequencyResponse(
              d.inputs[g].col(i), d.outputs[g].col(oc), d.sample_periods_s[g],
              w, use, spectral, reference ? &y_model : nullptr));
        }
        if (maneuvers.empty()) continue;
        const SpectralEstimate c = maneuvers.size() == 1
                                       ? maneuvers[0]
                                       : CompositeFrequencyResponse(maneuvers);
        PairFrequencyResponse p;
        p.output = d.output_names[o];
        p.output_unit = d.output_units[o];
        p.input = d.input_names[static_cast<size_t>(i)];
        p.input_unit = d.input_units[static_cast<size_t>(i)];
        p.response = c.frequency_response;
        p.coherence = c.coherence;
        p.magnitude_random_error = c.magnitude_random_error;
        p.confidence_radius = c.confidence_radius;
        p.input_autospectrum = c.input_autospectrum;
        p.model_estimate = c.reference_response;
        out.pairs.push_back(std::move(p));
      }
      continue;
    }
    // Conditioned: at each frequency the window and maneuver with the
    // smallest random error.
    std::vector<PairFrequencyResponse> pairs(static_cast<size_t>(q));
    for (Eigen::Index i = 0; i < q; ++i) {
      PairFrequencyResponse& p = pairs[static_cast<size_t>(i)];
      p.output = d.output_names[o];
      p.output_unit = d.output_units[o];
      p.input = d.input_names[static_cast<size_t>(i)];
      p.input_unit = d.input_units[static_cast<size_t>(i)];
      p.conditioned = true;
      p.response = Eigen::VectorXcd::Constant(M, Complex(kNaN, kNaN));
      p.coherence = Eigen::VectorXd::Constant(M, kNaN);
      p.magnitude_random_error = Eigen::VectorXd::Constant(M, INFINITY);
      p.confidence_radius = Eigen::VectorXd::Constant(M, INFINITY);
      p.input_autospectrum = Eigen::VectorXd::Constant(M, kNaN);
      if (reference)
        p.model_estimate = Eigen::VectorXcd::Constant(M, Complex(kNaN, kNaN));
    }
    for (size_t g = 0; g < S; ++g) {
      bool all = true;
      for (Eigen::Index i = 0; i < q; ++i)
        all = all && Varies(d.inputs[g].col(i));
      if (!all) continue;  // a maneuver without one of the inputs
      for (double L : windows) {
        if (!fits(g, L)) continue;
        spectral.window_length_s = L;
        ConditionedSpectralEstimate e;
        const Eigen::VectorXd y_model =
            reference ? Eigen::VectorXd(d.model_outputs[g].col(oc))
                      : Eigen::VectorXd();
        try {
          e = EstimateConditionedFrequencyResponses(
              d.inputs[g], d.outputs[g].col(oc), d.sample_periods_s[g], w,
              spectral, reference ? &y_model : nullptr);
        } catch (const InputError&) {
          continue;  // too few averages for the conditioning
        }
        for (Eigen::Index i = 0; i < q; ++i) {
          PairFrequencyResponse& p = pairs[static_cast<size_t>(i)];
          for (Eigen::Index m = 0; m < M; ++m) {
            const double eps = e.magnitude_random_error(m, i);
            if (std::isfinite(eps) && eps < p.magnitude_random_error[m]) {
              p.magnitude_random_error[m] = eps;
              p.response[m] = e.frequency_response(m, i);
              p.coherence[m] = e.partial_coherence(m, i);
              p.confidence_radius[m] = e.confidence_radius(m, i);
              p.input_autospectrum[m] = e.conditioned_input_autospectrum(m, i);
              if (reference) p.model_estimate[m] = e.reference_response(m, i);
            }
          }
        }
      }
    }
    for (auto& p : pairs) {
      if (p.coherence.array().isFinite().any())
        out.pairs.push_back(std::move(p));
    }
  }
  if (out.pairs.empty())
    throw InputError(
        "frequency response: no input varies in any maneuver long enough for "
        "the windows");
  for (auto& p : out.pairs) {
    p.low_coherence =
        LowCoherenceBands(w, p.coherence, options.coherence_threshold);
    if (p.low_coherence.empty()) continue;
    std::string bands;
    for (size_t b = 0; b < p.low_coherence.size() && b < 6; ++b) {
      const LowCoherenceBand& band = p.low_coherence[b];
      bands += (b ? ", " : "") + Hz(band.min_frequency_rad_per_s) + "-" +
               Hz(band.max_frequency_rad_per_s) + " Hz (min " +
               FormatNumber("%.2f", std::isfinite(band.min_coherence)
                                        ? band.min_coherence
                                        : 0.0) +
               ")";
    }
    if (p.low_coherence.size() > 6)
      bands += ", ... (" + std::to_string(p.low_coherence.size()) + " bands)";
    out.warnings.push_back(p.output + "/" + p.input + ": coherence below " +
                           FormatNumber("%.2f", options.coherence_threshold) +
                           " in " + bands +
                           ": the response is unreliable there");
  }
  // The identified model.
  if (model) {
    const OperatingPoint& point = model->point;
    const StateSpaceModel ss =
        LinearizeModel(*model->model, model->values, point.x, point.u);
    out.model_description = model->description;
    std::vector<Eigen::MatrixXcd> G;
    for (Eigen::Index m = 0; m < M; ++m)
      G.push_back(FrequencyResponse(ss, w[m]));
    // The residual's density 2 sigma^2 dt per output, over the maneuvers.
    std::vector<double> noise_density(d.output_names.size(), kNaN);
    for (size_t o = 0; reference && o < d.output_names.size(); ++o) {
      double sum = 0, count = 0;
      for (size_t g = 0; g < S; ++g) {
        const Eigen::VectorXd r =
            d.outputs[g].col(static_cast<Eigen::Index>(o)) -
            d.model_outputs[g].col(static_cast<Eigen::Index>(o));
        const double mean = r.mean();
        sum += 2.0 * (r.array() - mean).square().sum() * d.sample_periods_s[g];
        count += static_cast<double>(r.size());
      }
      noise_density[o] = sum / count;
    }
    for (auto& p : out.pairs) {
      const int yo = model->model->FindOutput(p.output),
                ui = model->model->FindInput(p.input);
      if (yo < 0 || ui < 0) continue;
      const auto oi = static_cast<size_t>(
          std::find(d.output_names.begin(), d.output_names.end(), p.output) -
          d.output_names.begin());
      p.model_response.resize(M);
      if (p.model_estimate.size()) p.expected_coherence.resize(M);
      int coherent = 0, within = 0;
      double bias_db = 0, bias_deg = 0;
      for (Eigen::Index m = 0; m < M; ++m) {
        p.model_response[m] = G[static_cast<size_t>(m)](yo, ui);
        double screen = p.coherence[m];
        if (p.model_estimate.size()) {
          const double signal =
              std::norm(p.model_estimate[m]) * p.input_autospectrum[m];
          p.expected_coherence[m] = signal / (signal + noise_density[oi]);
          screen = p.expected_coherence[m];
        }
        if (!(screen >= options.coherence_threshold) ||
            !std::isfinite(p.confidence_radius[m]))
          continue;
        // The centre: the model's outputs through the same estimator where
        // they are there (the estimator's bias cancels), else G(jw).
        const Complex centre =
            p.model_estimate.size() ? p.model_estimate[m] : p.model_response[m];
        ++coherent;
        if (std::abs(p.response[m] - centre) <=
            p.confidence_radius[m] * std::abs(p.response[m]))
          ++within;
        if (p.model_estimate.size()) {
          const Complex b = p.model_estimate[m] / p.model_response[m];
          bias_db = std::max(bias_db, std::abs(20 * std::log10(std::abs(b))));
          bias_deg = std::max(bias_deg, std::abs(std::arg(b)) * 180 / M_PI);
        }
      }
      p.coherent_frequencies = coherent;
      p.within_frequencies = within;
      p.model_within_band =
          coherent > 0 ? static_cast<double>(within) / coherent : kNaN;
      const bool bias = p.model_estimate.size() && coherent > 0;
      p.estimator_bias_db = bias ? bias_db : kNaN;
      p.estimator_bias_deg = bias ? bias_deg : kNaN;
    }
  }
  // The equivalent system.
  if (options.equivalent) {
    const EquivalentSystemRequest& r = *options.equivalent;
    const PairFrequencyResponse* pair = out.Find(r.output, r.input);
    if (!pair) {
      std::string known;
      for (const auto& p : out.pairs)
        known += (known.empty() ? "" : ", ") + p.output + "/" + p.input;
      throw InputError("--equivalent: no frequency response " + r.output + "/" +
                       r.input + " in the data (there are " + known + ")");
    }
    EquivalentSystemFit fit = FitEquivalentSystemTo(
        r, w, pair->response, pair->coherence, pair->PhaseDeg());
    if (!fit.summary.IsSolutionUsable())
      out.warnings.push_back("the equivalent system fit of " + r.output + "/" +
                             r.input +
                             " is not usable: " + fit.summary.message);
    out.equivalent = std::move(fit);
  }
  return out;
}

}  // namespace flightid
