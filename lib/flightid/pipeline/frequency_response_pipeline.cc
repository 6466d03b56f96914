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
#include "flightid/models/linearize.h"

namespace flightid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Complex = std::complex<double>;

std::string Hz(double w) { return FormatNumber("%.4g", w / (2 * M_PI)); }

// The phase of `curve` (deg) moved by a multiple of 360 deg to lie within 180
// deg of `reference` at the first index where both are finite.
Eigen::VectorXd AlignPhase(const Eigen::VectorXd& reference,
                           Eigen::VectorXd curve) {
  for (Eigen::Index m = 0; m < curve.size(); ++m) {
    if (std::isfinite(reference[m]) && std::isfinite(curve[m])) {
      curve.array() -= 360.0 * std::round((curve[m] - reference[m]) / 360.0);
      break;
    }
  }
  return curve;
}

bool Varies(const Eigen::VectorXd& x) {
  if (x.size() < 2) return false;
  const double lo = x.minCoeff(), hi = x.maxCoeff();
  return hi - lo > 1e-12 * (1.0 + std::max(std::abs(lo), std::abs(hi)));
}

// The starts of the multi-start equivalent-system fit: the characteristic
// frequency wc at 8 log-spaced values of the band; zeros at wc (0.5, 0.25,
// ...), the second-order pairs at wc (1, 2, ...) with zeta 0.5, a first-order
// pole at wc, tau 0.02 s; K matched to the data's mean magnitude and phase.
std::vector<EquivalentSystemParameters> Starts(const EquivalentSystemRequest& r,
                                               const Eigen::VectorXd& w,
                                               const Eigen::VectorXcd& H) {
  std::vector<EquivalentSystemParameters> starts;
  const double lo = std::max(r.min_frequency_rad_per_s, w.minCoeff());
  const double hi = std::min(r.max_frequency_rad_per_s, w.maxCoeff());
  const int count = r.denominator + r.numerator > 0 ? 8 : 1;
  for (int c = 0; c < count; ++c) {
    const double wc =
        count == 1
            ? std::sqrt(lo * hi)
            : lo * std::pow(hi / lo, (c + 0.5) / static_cast<double>(count));
    EquivalentSystemParameters p;
    for (int i = 0; i < r.numerator; ++i)
      p.zeros_rad_per_s.push_back(wc * std::pow(0.5, i + 1));
    for (int j = 0; j < r.denominator / 2; ++j) {
      p.natural_frequencies_rad_per_s.push_back(wc * std::pow(2.0, j));
      p.damping_ratios.push_back(0.5);
    }
    if (r.denominator % 2 == 1) p.poles_rad_per_s.push_back(wc);
    p.delay_s = 0.02;
    // K: the mean dB difference and the circular mean phase difference over
    // the band.
    double db = 0;
    Complex phase(0, 0);
    int n = 0;
    for (Eigen::Index m = 0; m < w.size(); ++m) {
      if (w[m] < lo || w[m] > hi || !std::isfinite(std::abs(H[m]))) continue;
      double mag, deg;
      EquivalentSystemResponse(p, w[m], &mag, &deg);
      db += 20 * std::log10(std::abs(H[m])) - mag;
      phase += std::polar(1.0, std::arg(H[m]) - deg * M_PI / 180);
      ++n;
    }
    if (n == 0) break;
    p.gain = std::pow(10.0, db / n / 20.0) *
             (std::abs(std::arg(phase)) > M_PI / 2 ? -1.0 : 1.0);
    starts.push_back(p);
  }
  return starts;
}

std::string WithSigma(double v, double s, const char* unit) {
  return FormatSignificant(v, 5) + " +- " + FormatSignificant(s, 2) +
         (unit[0] ? std::string(" ") + unit : "");
}

}  // namespace

EquivalentSystemRequest ParseEquivalentSystem(const std::string& flag,
                                              const std::string& text) {
  auto fail = [&](const std::string& why) -> EquivalentSystemRequest {
    throw InputError("--" + flag + "=" + text + ": " + why + " (e.g. --" +
                     flag +
                     "=q/de:1/2 for K (s + z) e^{-tau s} "
                     "/ (s^2 + 2 zeta wn s + wn^2), optionally ,band=0.1-10 "
                     "in rad/s)");
  };
  EquivalentSystemRequest r;
  std::string spec = text, band;
  const size_t comma = text.find(',');
  if (comma != std::string::npos) {
    spec = text.substr(0, comma);
    band = text.substr(comma + 1);
  }
  const size_t slash = spec.find('/'), colon = spec.find(':');
  if (slash == std::string::npos || colon == std::string::npos || colon < slash)
    return fail("expected output/input:numerator/denominator");
  r.output = spec.substr(0, slash);
  r.input = spec.substr(slash + 1, colon - slash - 1);
  const std::string orders = spec.substr(colon + 1);
  const size_t over = orders.find('/');
  if (r.output.empty() || r.input.empty() || over == std::string::npos)
    return fail("expected output/input:numerator/denominator");
  auto order = [&](const std::string& s) {
    if (s.size() != 1 || s[0] < '0' || s[0] > '4')
      fail("the orders are whole numbers from 0 to 4");
    return s[0] - '0';
  };
  r.numerator = order(orders.substr(0, over));
  r.denominator = order(orders.substr(over + 1));
  if (!band.empty()) {
    double lo = 0, hi = 0;
    char dash = 0, rest = 0;
    if (band.rfind("band=", 0) != 0 ||
        std::sscanf(band.c_str() + 5, "%lf%c%lf%c", &lo, &dash, &hi, &rest) !=
            3 ||
        dash != '-' || !(lo > 0) || !(hi > lo))
      return fail("the band is band=w0-w1 in rad/s with 0 < w0 < w1");
    r.min_frequency_rad_per_s = lo;
    r.max_frequency_rad_per_s = hi;
  }
  return r;
}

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

FrequencyResponseSummary EstimateFrequencyResponses(
    const ResponseData& d,
    const FrequencyResponseOptions& options,
    const FittedModel* model) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("frequency response: " + why);
  const size_t S = d.inputs.size();
  const Eigen::Index q = static_cast<Eigen::Index>(d.input_names.size());
  if (S == 0 || q == 0 || d.output_names.empty())
    throw InputError("frequency response: no maneuver, input or output");
  FrequencyResponseSummary out;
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
  const int M = options.frequencies;
  Eigen::VectorXd w(M);
  for (int m = 0; m < M; ++m)
    w[m] = 2 * M_PI * f0 * std::pow(f1 / f0, m / static_cast<double>(M - 1));
  out.frequencies_rad_per_s = w;
  SpectralOptions spectral;
  spectral.overlap_fraction = options.overlap_fraction;
  auto fits = [&](size_t g, double L) {
    return L <=
           static_cast<double>(d.inputs[g].rows() - 1) * d.sample_periods_s[g] +
               1e-9;
  };
  for (double L : windows) {
    bool any = false;
    for (size_t g = 0; g < S; ++g) any = any || fits(g, L);
    if (!any)
      throw InputError("frequency response: the window of " +
                       FormatNumber("%.4g", L) +
                       " s is longer than every maneuver (the shortest is " +
                       FormatNumber("%.4g", shortest) + " s)");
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
          maneuvers.push_back(EstimateCompositeFrequencyResponse(
              d.inputs[g].col(i), d.outputs[g].col(oc), d.sample_periods_s[g],
              w, use, spectral));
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
        try {
          e = EstimateConditionedFrequencyResponses(
              d.inputs[g], d.outputs[g].col(oc), d.sample_periods_s[g], w,
              spectral);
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
    const OperatingPoint point = OperatingPointOf(*model);
    const StateSpaceModel ss =
        LinearizeModel(*model->model, model->values, point.x, point.u);
    out.model_description = model->model->definition().name + " at " +
                            point.description + " (" + model->folder + ")";
    std::vector<Eigen::MatrixXcd> G;
    for (Eigen::Index m = 0; m < M; ++m)
      G.push_back(FrequencyResponse(ss, w[m]));
    for (auto& p : out.pairs) {
      const int yo = model->model->FindOutput(p.output),
                ui = model->model->FindInput(p.input);
      if (yo < 0 || ui < 0) continue;
      p.model_response.resize(M);
      int coherent = 0, within = 0;
      for (Eigen::Index m = 0; m < M; ++m) {
        p.model_response[m] = G[static_cast<size_t>(m)](yo, ui);
        if (!(p.coherence[m] >= options.coherence_threshold)) continue;
        const double eps = p.magnitude_random_error[m];
        const Complex ratio = p.model_response[m] / p.response[m];
        ++coherent;
        if (std::abs(std::log(std::abs(ratio))) <= 2 * eps &&
            std::abs(std::arg(ratio)) <= 2 * eps)
          ++within;
      }
      p.coherent_frequencies = coherent;
      p.model_within_band =
          coherent > 0 ? static_cast<double>(within) / coherent : kNaN;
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
    EquivalentSystemOptions eo;
    eo.min_frequency_rad_per_s = r.min_frequency_rad_per_s;
    eo.max_frequency_rad_per_s = r.max_frequency_rad_per_s;
    Eigen::VectorXd coherence = pair->coherence;
    for (Eigen::Index m = 0; m < M; ++m)
      if (!std::isfinite(coherence[m])) coherence[m] = 0.0;
    std::optional<EquivalentSystemSummary> best;
    for (const auto& start : Starts(r, w, pair->response)) {
      EquivalentSystemSummary s =
          FitEquivalentSystem(w, pair->response, coherence, start, eo);
      const bool better = !best ||
                          (s.IsSolutionUsable() && !best->IsSolutionUsable()) ||
                          (s.IsSolutionUsable() == best->IsSolutionUsable() &&
                           s.cost < best->cost);
      if (better) best = std::move(s);
    }
    if (!best)
      throw InputError(
          "--equivalent: no frequency of " + r.output + "/" + r.input + " in " +
          FormatNumber("%.4g", r.min_frequency_rad_per_s) + " to " +
          FormatNumber("%.4g", r.max_frequency_rad_per_s) + " rad/s");
    EquivalentSystemFit fit;
    fit.request = r;
    fit.summary = std::move(*best);
    fit.magnitude_db.resize(M);
    fit.phase_deg.resize(M);
    for (Eigen::Index m = 0; m < M; ++m)
      EquivalentSystemResponse(fit.summary.estimates, w[m],
                               &fit.magnitude_db[m], &fit.phase_deg[m]);
    fit.phase_deg = AlignPhase(pair->PhaseDeg(), fit.phase_deg);
    if (!fit.summary.IsSolutionUsable())
      out.warnings.push_back("the equivalent system fit of " + r.output + "/" +
                             r.input +
                             " is not usable: " + fit.summary.message);
    out.equivalent = std::move(fit);
  }
  return out;
}

std::string EquivalentSystemFit::Formula() const {
  const EquivalentSystemParameters& p = summary.estimates;
  std::ostringstream o;
  o << FormatSignificant(p.gain, 5);
  for (double z : p.zeros_rad_per_s)
    o << " (s + " << FormatSignificant(z, 4) << ")";
  // e^{-tau s}; a negative estimated tau (a lead, not physical) as e^(+...).
  o << (p.delay_s < 0 ? " e^(+" : " e^(-")
    << FormatSignificant(std::abs(p.delay_s), 3) << " s) / [";
  bool first = true;
  for (size_t j = 0; j < p.natural_frequencies_rad_per_s.size(); ++j) {
    const double wn = p.natural_frequencies_rad_per_s[j],
                 zeta = p.damping_ratios[j];
    o << (first ? "" : " ") << "(s^2 + " << FormatSignificant(2 * zeta * wn, 4)
      << " s + " << FormatSignificant(wn * wn, 4) << ")";
    first = false;
  }
  for (double pole : p.poles_rad_per_s) {
    o << (first ? "" : " ") << "(s + " << FormatSignificant(pole, 4) << ")";
    first = false;
  }
  if (first) o << "1";
  o << "]";
  return o.str();
}

std::string EquivalentSystemFit::FormatText() const {
  const EquivalentSystemParameters &p = summary.estimates,
                                   &s = summary.standard_errors;
  std::ostringstream o;
  o << "low-order equivalent system " << request.output << "/" << request.input
    << " (numerator " << request.numerator << ", denominator "
    << request.denominator << ") over " << summary.frequencies_used
    << " frequencies in "
    << FormatNumber("%.4g", request.min_frequency_rad_per_s) << " to "
    << FormatNumber("%.4g", request.max_frequency_rad_per_s)
    << " rad/s, coherence-weighted:\n  " << Formula() << "\n";
  o << "  K       = " << WithSigma(p.gain, s.gain, "") << "\n";
  for (size_t i = 0; i < p.zeros_rad_per_s.size(); ++i)
    o << "  zero " << i + 1 << "  = "
      << WithSigma(p.zeros_rad_per_s[i], s.zeros_rad_per_s[i], "rad/s")
      << (i == 0 && request.numerator == 1 && request.denominator == 2
              ? "   (1/T_theta2 for pitch rate)"
              : "")
      << "\n";
  for (size_t j = 0; j < p.natural_frequencies_rad_per_s.size(); ++j) {
    o << "  wn " << j + 1 << "    = "
      << WithSigma(p.natural_frequencies_rad_per_s[j],
                   s.natural_frequencies_rad_per_s[j], "rad/s")
      << "\n  zeta " << j + 1 << "  = "
      << WithSigma(p.damping_ratios[j], s.damping_ratios[j], "") << "\n";
  }
  for (size_t l = 0; l < p.poles_rad_per_s.size(); ++l)
    o << "  pole " << l + 1 << "  = "
      << WithSigma(p.poles_rad_per_s[l], s.poles_rad_per_s[l], "rad/s") << "\n";
  o << "  tau     = " << WithSigma(p.delay_s, s.delay_s, "s") << "\n";
  o << "  mismatch cost J = " << FormatNumber("%.4g", summary.cost)
    << (summary.IsGoodMatch()
            ? " <= 100: the low-order form describes the response "
            : " > 100: the low-order form does not describe the response ")
    << "(MIL-STD-1797A; Tischler & Remple 2012, ch. 12: J <= 100 is a good "
       "match)\n";
  o << "  (sigma from the residual variance of the fit, not a Cramer-Rao "
       "bound)\n";
  return o.str();
}

std::string FrequencyResponseSummary::FormatText() const {
  std::ostringstream o;
  const Eigen::VectorXd& w = frequencies_rad_per_s;
  o << "frequency responses at " << w.size() << " log-spaced frequencies, "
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
    const std::string model =
        p.model_response.size() == 0
            ? "-"
            : (std::isfinite(p.model_within_band)
                   ? FormatNumber("%.0f", 100 * p.model_within_band) +
                         " % of " + std::to_string(p.coherent_frequencies) +
                         " coherent frequencies"
                   : "no coherent frequency");
    std::snprintf(b, sizeof(b), "  %-16s %-11s %8.3f %8.3f %-22s %s\n",
                  (p.output + "/" + p.input).c_str(),
                  p.conditioned ? "conditioned" : "ordinary", n ? sum / n : 0.0,
                  n ? lo : 0.0,
                  p.low_coherence.empty() ? "yes" : "no (see warnings)",
                  model.c_str());
    o << b;
  }
  for (const auto& wtext : warnings) o << "warning: " << wtext << "\n";
  if (equivalent) o << equivalent->FormatText();
  return o.str();
}

std::string FrequencyResponseSummary::Csv() const {
  CsvWriter c;
  c.Comment(
      "frequency responses (flightid frequency-response): H = output/input, "
      "e^{-jwt}; coherence ordinary or, when conditioned, partial; "
      "magnitude_random_error eps is a fraction of |H|");
  bool with_model = false;
  for (const auto& p : pairs)
    with_model = with_model || p.model_response.size();
  c.Text("output")
      .Text("input")
      .Text("frequency_hz")
      .Text("frequency_rad_per_s");
  c.Text("magnitude_db").Text("phase_deg").Text("coherence");
  c.Text("magnitude_random_error").Text("phase_random_error_deg");
  c.Text("conditioned");
  if (with_model) c.Text("model_magnitude_db").Text("model_phase_deg");
  c.EndRow();
  const Eigen::VectorXd& w = frequencies_rad_per_s;
  for (const auto& p : pairs) {
    const Eigen::VectorXd mag = p.MagnitudeDb(), phase = p.PhaseDeg();
    Eigen::VectorXd model_mag, model_phase;
    if (p.model_response.size()) {
      const auto bode = BodeMagnitudeDbAndPhaseDeg(p.model_response);
      model_mag = bode.first;
      model_phase = AlignPhase(phase, bode.second);
    }
    for (Eigen::Index m = 0; m < w.size(); ++m) {
      c.Text(p.output).Text(p.input);
      c.Number(w[m] / (2 * M_PI)).Number(w[m]);
      c.Number(mag[m]).Number(phase[m]).Number(p.coherence[m]);
      c.Number(p.magnitude_random_error[m])
          .Number(p.magnitude_random_error[m] * 180 / M_PI);
      c.Text(p.conditioned ? "yes" : "no");
      if (with_model) {
        if (p.model_response.size()) {
          c.Number(model_mag[m]).Number(model_phase[m]);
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
  std::istringstream text(e.FormatText());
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
