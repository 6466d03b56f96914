#include "flightid/frequency/spectral_estimates.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "flightid/core/error.h"
#include "flightid/frequency/transfer_function.h"

namespace flightid {

namespace {

using Complex = std::complex<double>;

// The segments' spectral matrices: for each frequency the (c x c) matrix
// G_ab = 2 / (K dt sum w^2) sum_i conj(X_a,i) X_b,i over the c channels.
struct SegmentAverages {
  std::vector<Eigen::MatrixXcd> G;
  int segments = 0;
  double effective = 0.0;
};

SegmentAverages AverageSegments(const Eigen::MatrixXd& channels,
                                double dt,
                                const Eigen::VectorXd& w,
                                const SpectralOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError("spectral estimate: sample period " +
                     FormatNumber("%.6g", dt) + " s is not positive");
  for (Eigen::Index m = 0; m < w.size(); ++m) {
    if (!(w[m] > 0) || !(w[m] < M_PI / dt))
      throw InputError(
          "spectral estimate: frequency " + FormatNumber("%.6g", w[m]) +
          " rad/s is outside (0, Nyquist = " + FormatNumber("%.6g", M_PI / dt) +
          ")");
  }
  const Eigen::Index N = channels.rows(), C = channels.cols();
  const Eigen::Index L =
      static_cast<Eigen::Index>(std::lround(options.window_length_s / dt));
  if (L < 4 || L > N)
    throw InputError("spectral estimate: the window of " +
                     FormatNumber("%.6g", options.window_length_s) + " s is " +
                     std::to_string(L) + " samples, the record " +
                     std::to_string(N));
  const Eigen::Index S = std::max<Eigen::Index>(
      1, static_cast<Eigen::Index>(std::lround(
             (1.0 - options.overlap_fraction) * static_cast<double>(L))));
  const Eigen::Index K = (N - L) / S + 1;
  const Eigen::VectorXd window = WindowSamples(options, L);
  const double power = window.squaredNorm();
  SegmentAverages out;
  out.segments = static_cast<int>(K);
  out.effective = EffectiveAverages(window, S, K);
  out.G.assign(static_cast<size_t>(w.size()), Eigen::MatrixXcd::Zero(C, C));
  FourierTransformOptions transform;  // Euler rule, no detrending here
  for (Eigen::Index i = 0; i < K; ++i) {
    Eigen::MatrixXd segment =
        Detrended(channels.middleRows(i * S, L), options.detrend);
    segment = window.asDiagonal() * segment;
    const Eigen::MatrixXcd X =
        FiniteFourierTransform(segment, dt, w, transform);
    for (Eigen::Index m = 0; m < w.size(); ++m)
      out.G[static_cast<size_t>(m)] +=
          X.row(m).adjoint() * X.row(m);  // (a, b) = conj(X_a) X_b
  }
  const double scale = 2.0 / (static_cast<double>(K) * dt * power);
  for (auto& G : out.G) G *= scale;
  return out;
}

double RandomError(double coherence, double averages) {
  const double g2 = std::clamp(coherence, 1e-300, 1.0);
  return std::sqrt(1.0 - g2) / (std::sqrt(g2) * std::sqrt(2.0 * averages));
}

void FillSiso(const Eigen::VectorXd& gxx,
              const Eigen::VectorXd& gyy,
              const Eigen::VectorXcd& gxy,
              const Eigen::VectorXcd& gxr,
              double averages,
              SpectralEstimate* e) {
  const Eigen::Index M = gxx.size();
  e->input_autospectrum = gxx;
  e->output_autospectrum = gyy;
  e->cross_spectrum = gxy;
  e->frequency_response.resize(M);
  e->coherence.resize(M);
  e->magnitude_random_error.resize(M);
  e->phase_random_error_deg.resize(M);
  e->confidence_radius.resize(M);
  e->reference_cross_spectrum = gxr;
  e->reference_response.resize(gxr.size());
  for (Eigen::Index m = 0; m < M; ++m) {
    e->frequency_response[m] = gxy[m] / gxx[m];
    e->coherence[m] = std::norm(gxy[m]) / (gxx[m] * gyy[m]);
    e->magnitude_random_error[m] = RandomError(e->coherence[m], averages);
    e->phase_random_error_deg[m] = e->magnitude_random_error[m] * 180.0 / M_PI;
    e->confidence_radius[m] = ConfidenceRadius(e->coherence[m], averages, 1);
    if (gxr.size()) e->reference_response[m] = gxr[m] / gxx[m];
  }
}

}  // namespace

double ConfidenceRadius(double coherence,
                        double averages,
                        int inputs,
                        double level) {
  const double v = 2.0 * (averages - static_cast<double>(inputs));
  if (!(v > 0) || !(coherence > 0)) return INFINITY;
  const double g2 = std::min(coherence, 1.0);
  const double f = 0.5 * v * (std::pow(1.0 - level, -2.0 / v) - 1.0);
  return std::sqrt(f * (1.0 - g2) / (0.5 * v * g2));
}

std::string ToString(SpectralWindow window) {
  switch (window) {
    case SpectralWindow::kRectangular:
      return "rectangular";
    case SpectralWindow::kHann:
      return "hann";
    case SpectralWindow::kTukey:
      return "tukey";
  }
  return "hann";
}

bool SpectralOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "spectral options: " + m;
    return false;
  };
  if (!(window_length_s > 0)) return fail("window_length_s must be > 0");
  if (!(overlap_fraction >= 0 && overlap_fraction <= 0.95))
    return fail("overlap_fraction must be in [0, 0.95]");
  if (window == SpectralWindow::kTukey &&
      !(tukey_taper_fraction > 0 && tukey_taper_fraction <= 1))
    return fail("tukey_taper_fraction must be in (0, 1]");
  return true;
}

Eigen::VectorXd WindowSamples(const SpectralOptions& options, Eigen::Index L) {
  Eigen::VectorXd w = Eigen::VectorXd::Ones(L);
  const double last = static_cast<double>(L - 1);
  switch (options.window) {
    case SpectralWindow::kRectangular:
      break;
    case SpectralWindow::kHann:
      // w_k = sin^2(pi k / (L - 1)), zero at both ends.
      for (Eigen::Index k = 0; k < L; ++k)
        w[k] = std::pow(std::sin(M_PI * static_cast<double>(k) / last), 2);
      break;
    case SpectralWindow::kTukey: {
      // Cosine tapers over r (L - 1) / 2 samples at each end, 1 between.
      const double edge = 0.5 * options.tukey_taper_fraction * last;
      for (Eigen::Index k = 0; k < L; ++k) {
        const double d =
            std::min(static_cast<double>(k), last - static_cast<double>(k));
        if (d < edge) w[k] = std::pow(std::sin(0.5 * M_PI * d / edge), 2);
      }
      break;
    }
  }
  return w;
}

double EffectiveAverages(const Eigen::VectorXd& window,
                         Eigen::Index shift,
                         Eigen::Index segments) {
  const Eigen::Index L = window.size(), K = segments;
  const double power = window.squaredNorm();
  double sum = 1.0;
  for (Eigen::Index j = 1; j < K && j * shift < L; ++j) {
    const Eigen::Index lag = j * shift;
    const double overlap =
        window.head(L - lag).dot(window.tail(L - lag)) / power;
    sum += 2.0 * (1.0 - static_cast<double>(j) / static_cast<double>(K)) *
           overlap * overlap;
  }
  return static_cast<double>(K) / sum;
}

Eigen::VectorXd SpectralEstimate::MagnitudeDb() const {
  return BodeMagnitudeDbAndPhaseDeg(frequency_response).first;
}

Eigen::VectorXd SpectralEstimate::PhaseDeg() const {
  return BodeMagnitudeDbAndPhaseDeg(frequency_response).second;
}

SpectralEstimate EstimateFrequencyResponse(const Eigen::VectorXd& input,
                                           const Eigen::VectorXd& output,
                                           double dt,
                                           const Eigen::VectorXd& w,
                                           const SpectralOptions& options,
                                           const Eigen::VectorXd* reference) {
  if (input.size() != output.size() ||
      (reference && reference->size() != output.size()))
    throw InputError("spectral estimate: " + std::to_string(input.size()) +
                     " input samples but " + std::to_string(output.size()) +
                     " output samples" +
                     (reference ? " and " + std::to_string(reference->size()) +
                                      " reference samples"
                                : ""));
  Eigen::MatrixXd channels(input.size(), reference ? 3 : 2);
  channels.col(0) = input;
  channels.col(1) = output;
  if (reference) channels.col(2) = *reference;
  const SegmentAverages a = AverageSegments(channels, dt, w, options);
  const Eigen::Index M = w.size();
  Eigen::VectorXd gxx(M), gyy(M);
  Eigen::VectorXcd gxy(M), gxr(reference ? M : 0);
  for (Eigen::Index m = 0; m < M; ++m) {
    const Eigen::MatrixXcd& G = a.G[static_cast<size_t>(m)];
    gxx[m] = G(0, 0).real();
    gyy[m] = G(1, 1).real();
    gxy[m] = G(0, 1);
    if (reference) gxr[m] = G(0, 2);
  }
  SpectralEstimate e;
  e.frequencies_rad_per_s = w;
  FillSiso(gxx, gyy, gxy, gxr, a.effective, &e);
  e.window_lengths_s = {options.window_length_s};
  e.segments = {a.segments};
  e.effective_averages = {a.effective};
  return e;
}

SpectralEstimate CompositeFrequencyResponse(
    const std::vector<SpectralEstimate>& windows) {
  if (windows.empty())
    throw InputError("composite frequency response: no windows");
  const Eigen::VectorXd& w = windows[0].frequencies_rad_per_s;
  for (const SpectralEstimate& e : windows) {
    if (e.frequencies_rad_per_s.size() != w.size() ||
        (e.frequencies_rad_per_s - w).cwiseAbs().maxCoeff() >
            1e-12 * w.cwiseAbs().maxCoeff())
      throw InputError(
          "composite frequency response: the windows' frequencies differ");
  }
  const Eigen::Index M = w.size();
  const bool reference = windows[0].reference_cross_spectrum.size() == M;
  Eigen::VectorXd gxx = Eigen::VectorXd::Zero(M), gyy = gxx, weight = gxx;
  Eigen::VectorXcd gxy = Eigen::VectorXcd::Zero(M),
                   gxr = Eigen::VectorXcd::Zero(reference ? M : 0);
  SpectralEstimate c;
  c.frequencies_rad_per_s = w;
  std::vector<Eigen::VectorXd> weights;
  for (const SpectralEstimate& e : windows) {
    if (reference && e.reference_cross_spectrum.size() != M)
      throw InputError(
          "composite frequency response: a window without the reference "
          "output");
    Eigen::VectorXd wt(M);
    for (Eigen::Index m = 0; m < M; ++m) {
      const double eps = e.magnitude_random_error[m];
      wt[m] = 1.0 / std::max(eps * eps, 1e-300);
      gxx[m] += wt[m] * e.input_autospectrum[m];
      gyy[m] += wt[m] * e.output_autospectrum[m];
      gxy[m] += wt[m] * e.cross_spectrum[m];
      if (reference) gxr[m] += wt[m] * e.reference_cross_spectrum[m];
      weight[m] += wt[m];
    }
    weights.push_back(wt);
    c.window_lengths_s.insert(c.window_lengths_s.end(),
                              e.window_lengths_s.begin(),
                              e.window_lengths_s.end());
    c.segments.insert(c.segments.end(), e.segments.begin(), e.segments.end());
    c.effective_averages.insert(c.effective_averages.end(),
                                e.effective_averages.begin(),
                                e.effective_averages.end());
  }
  gxx.array() /= weight.array();
  gyy.array() /= weight.array();
  gxy.array() /= weight.array().cast<Complex>();
  if (reference) gxr.array() /= weight.array().cast<Complex>();
  FillSiso(gxx, gyy, gxy, gxr, 1.0, &c);
  // H_c = sum_k a_k H_k, a_k = w_k G_xx,k / sum_j w_j G_xx,j: the errors'
  // bound sum_k a_k eps_k |H_k| (fully correlated windows; see the header).
  for (Eigen::Index m = 0; m < M; ++m) {
    double eps = 0, radius = 0;
    for (size_t k = 0; k < windows.size(); ++k) {
      const SpectralEstimate& e = windows[k];
      if (weights[k][m] == 0.0) continue;
      const double a =
          weights[k][m] * e.input_autospectrum[m] / (weight[m] * gxx[m]);
      const double h = std::abs(e.frequency_response[m]);
      eps += a * e.magnitude_random_error[m] * h;
      radius += a * e.confidence_radius[m] * h;
    }
    const double hc = std::abs(c.frequency_response[m]);
    c.magnitude_random_error[m] = eps / hc;
    c.confidence_radius[m] = radius / hc;
  }
  c.phase_random_error_deg = c.magnitude_random_error * 180.0 / M_PI;
  return c;
}

SpectralEstimate EstimateCompositeFrequencyResponse(
    const Eigen::VectorXd& input,
    const Eigen::VectorXd& output,
    double dt,
    const Eigen::VectorXd& w,
    const std::vector<double>& window_lengths_s,
    const SpectralOptions& options,
    const Eigen::VectorXd* reference) {
  std::vector<SpectralEstimate> windows;
  for (double length : window_lengths_s) {
    SpectralOptions o = options;
    o.window_length_s = length;
    windows.push_back(
        EstimateFrequencyResponse(input, output, dt, w, o, reference));
  }
  return CompositeFrequencyResponse(windows);
}

ConditionedSpectralEstimate EstimateConditionedFrequencyResponses(
    const Eigen::MatrixXd& inputs,
    const Eigen::VectorXd& output,
    double dt,
    const Eigen::VectorXd& w,
    const SpectralOptions& options,
    const Eigen::VectorXd* reference) {
  if (inputs.rows() != output.size() ||
      (reference && reference->size() != output.size()))
    throw InputError("conditioned spectral estimate: " +
                     std::to_string(inputs.rows()) + " input samples but " +
                     std::to_string(output.size()) + " output samples" +
                     (reference ? " and " + std::to_string(reference->size()) +
                                      " reference samples"
                                : ""));
  const Eigen::Index q = inputs.cols(), M = w.size();
  if (q < 1) throw InputError("conditioned spectral estimate: no inputs");
  Eigen::MatrixXd channels(inputs.rows(), q + (reference ? 2 : 1));
  channels.leftCols(q) = inputs;
  channels.col(q) = output;
  if (reference) channels.col(q + 1) = *reference;
  const SegmentAverages a = AverageSegments(channels, dt, w, options);
  if (a.effective <= static_cast<double>(q))
    throw InputError(
        "conditioned spectral estimate: " + FormatNumber("%.3g", a.effective) +
        " effective averages for " + std::to_string(q) +
        " inputs (shorter windows are needed)");
  ConditionedSpectralEstimate e;
  e.frequencies_rad_per_s = w;
  e.segments = a.segments;
  e.effective_averages = a.effective;
  e.input_output_cross_spectrum.resize(M, q);
  e.output_autospectrum.resize(M);
  e.frequency_response.resize(M, q);
  e.multiple_coherence.resize(M);
  e.partial_coherence.resize(M, q);
  e.conditioned_input_autospectrum.resize(M, q);
  e.ordinary_coherence.resize(M, q);
  e.magnitude_random_error.resize(M, q);
  e.phase_random_error_deg.resize(M, q);
  e.confidence_radius.resize(M, q);
  if (reference) e.reference_response.resize(M, q);
  const double dof = a.effective - static_cast<double>(q - 1);
  for (Eigen::Index m = 0; m < M; ++m) {
    const Eigen::MatrixXcd& G = a.G[static_cast<size_t>(m)];
    const Eigen::MatrixXcd Gxx = G.topLeftCorner(q, q);
    const Eigen::VectorXcd Gxy = G.col(q).head(q);
    const double Gyy = G(q, q).real();
    e.input_spectral_matrix.push_back(Gxx);
    e.input_output_cross_spectrum.row(m) = Gxy.transpose();
    e.output_autospectrum[m] = Gyy;
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Gxx);
    const Eigen::VectorXcd H = lu.solve(Gxy);
    e.frequency_response.row(m) = H.transpose();
    if (reference)
      e.reference_response.row(m) =
          lu.solve(Eigen::VectorXcd(G.col(q + 1).head(q))).transpose();
    e.multiple_coherence[m] = (Gxy.adjoint() * H)(0, 0).real() / Gyy;
    for (Eigen::Index i = 0; i < q; ++i) {
      const double gaa = Gxx(i, i).real();
      e.ordinary_coherence(m, i) = std::norm(Gxy[i]) / (gaa * Gyy);
      // Condition on the other inputs r: the Schur complements of the
      // spectral matrix of [x_i, y] given x_r.
      std::vector<Eigen::Index> rest;
      for (Eigen::Index r = 0; r < q; ++r)
        if (r != i) rest.push_back(r);
      Complex g_ii = Gxx(i, i), g_iy = Gxy[i], g_yy = Gyy;
      if (!rest.empty()) {
        const Eigen::Index nr = static_cast<Eigen::Index>(rest.size());
        Eigen::MatrixXcd Grr(nr, nr);
        Eigen::VectorXcd Gri(nr), Gry(nr);
        for (Eigen::Index a1 = 0; a1 < nr; ++a1) {
          for (Eigen::Index b1 = 0; b1 < nr; ++b1)
            Grr(a1, b1) = Gxx(rest[static_cast<size_t>(a1)],
                              rest[static_cast<size_t>(b1)]);
          Gri[a1] = Gxx(rest[static_cast<size_t>(a1)], i);
          Gry[a1] = Gxy[rest[static_cast<size_t>(a1)]];
        }
        const Eigen::PartialPivLU<Eigen::MatrixXcd> lr(Grr);
        const Eigen::VectorXcd Grr_ri = lr.solve(Gri), Grr_ry = lr.solve(Gry);
        // G_ir = G_ri^H (Hermitian), G_yr = G_ry^H.
        g_ii -= Gri.dot(Grr_ri);  // conj(G_ri)^T G_rr^-1 G_ri
        g_iy -= Gri.dot(Grr_ry);
        g_yy -= Gry.dot(Grr_ry);
      }
      const double partial = std::norm(g_iy) / (g_ii.real() * g_yy.real());
      e.partial_coherence(m, i) = partial;
      e.conditioned_input_autospectrum(m, i) = g_ii.real();
      e.magnitude_random_error(m, i) = RandomError(partial, dof);
      e.phase_random_error_deg(m, i) =
          e.magnitude_random_error(m, i) * 180.0 / M_PI;
      e.confidence_radius(m, i) =
          ConfidenceRadius(partial, a.effective, static_cast<int>(q));
    }
  }
  return e;
}

std::vector<LowCoherenceBand> LowCoherenceBands(
    const Eigen::VectorXd& w,
    const Eigen::VectorXd& coherence,
    double threshold) {
  if (w.size() != coherence.size())
    throw InputError("low-coherence bands: " + std::to_string(w.size()) +
                     " frequencies but " + std::to_string(coherence.size()) +
                     " coherence values");
  std::vector<LowCoherenceBand> bands;
  bool open = false;
  for (Eigen::Index m = 0; m < w.size(); ++m) {
    const bool low = !(coherence[m] >= threshold);
    if (low && !open) {
      bands.push_back({w[m], w[m], coherence[m]});
      open = true;
    } else if (low) {
      bands.back().max_frequency_rad_per_s = w[m];
      bands.back().min_coherence =
          std::min(bands.back().min_coherence, coherence[m]);
    } else {
      open = false;
    }
  }
  return bands;
}

}  // namespace flightid
