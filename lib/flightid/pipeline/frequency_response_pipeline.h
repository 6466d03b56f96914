// `flightid frequency-response`: the non-parametric frequency responses of an
// experiment's data (or of a fit's time histories, for the report's Bode
// plots), for every input-output pair, and optionally a low-order equivalent
// system of one pair (flightid/frequency/spectral_estimates.h,
// flightid/frequency/equivalent_system.h; Tischler & Remple, "Aircraft and
// Rotorcraft System Identification", 2nd ed., AIAA 2012, ch. 7-9 and 12).
//
// Each maneuver: Hann-windowed segments with 50 % overlap for each window
// length, the mean removed from each; the windows combined into the
// composite response (weights 1/eps^2 of the spectra, CIFER's COMPOSITE in
// closed form); the maneuvers combined the same way. Several inputs: the
// ordinary coherence between every two inputs is computed first (shortest
// window, the most averages); where it exceeds input_coherence_threshold
// somewhere in the band the inputs are correlated, and each output's
// responses are the conditioned (MISO) ones, H = G_xx^-1 G_xy with the partial
// coherences, taken at each frequency from the window (and maneuver) with the
// smallest random error. Frequencies where the (partial) coherence is below
// coherence_threshold (0.6, Tischler & Remple's guideline) are listed as a
// warning, per pair.
//
// Against a model (a fit's folder, or an experiment's model at given values:
// its file values, a fit's estimates, the truth of a simulation): its transfer
// functions G(jw) at its operating point (flightid/pipeline/fitted_model.h),
// and per pair the
// fraction of the coherent frequencies where the data's estimate lies within
// its 95 % confidence circle (flightid/frequency/spectral_estimates.h:
// Goodman's F(2, 2(n - q)) region from the coherence and the averages; a box
// of 2 eps in log-magnitude and phase would hold 91 %, not 95 %, and only for
// many averages) about the model. The model's simulated outputs, when the
// data carry them (a fit's time histories), pass through the same segments,
// windows and weights as the measured ones: the circle is then centred on
// the model's estimate, which carries the estimator's bias (leakage and
// resolution, largest for short windows at low frequency), and the largest
// difference between the model's estimate and G(jw) in the coherent band is
// reported as the estimator's bias. The coherence counts leakage as noise,
// so on records whose errors are mostly leakage (simulated, nearly noise-free
// flights) the circle is wider than the measurement noise alone would make it
// and the fraction within exceeds 95 %.
//
// Which frequencies are checked: those where the model says the data are
// informative, the expected coherence
//   gamma_e^2 = S / (S + G_nn),  S = |H_model|^2 G_xx (G_xx conditioned on
//   the other inputs where the responses are), G_nn = 2 sigma^2 dt,
// sigma^2 the variance of the output's residual (measured - model) over the
// maneuvers (white noise of variance sigma^2 sampled every dt has the
// one-sided density 2 sigma^2 dt), at least coherence_threshold. Screening by
// the data's own coherence instead would select on the noise the circle is
// about: Goodman's region holds 95 % of all estimates, but at a frequency
// where the input explains little of the output the data's coherence exceeds
// 0.6 only when the noise happens to line up with the input, and then the
// estimate is outside the circle (with n = 4 independent averages and no
// signal, the estimated gamma^2 has the Beta(1, n - 1) distribution,
// P(gamma^2 > 0.6) = 0.4^3 = 6.4 %, and each estimate with gamma^2 above
// about 0.66 lies outside its circle; Bendat & Piersol, "Random Data", 4th
// ed., Wiley 2010, ch. 9): measured on the lateral doublets with one 15 s
// window, 0 of 2 and 0 of 1 inside for ay/da and phi/dr about the true
// model. S and sigma^2 do not depend on the noise at that frequency (sigma^2
// averages it over the whole record). A window is used only in a maneuver
// that holds two of its segments (a single segment has coherence 1 and no
// confidence region), and frequencies with an infinite circle are not
// counted.
//
// The log-spaced frequencies are correlated over the windows' resolution, so
// the fraction within is not a count of independent trials. With
// resolution_spaced the frequencies are linearly spaced by 3/T_w, T_w the
// shortest window: the Fourier coefficients of white noise through a Hann
// window of length T_w are correlated as the transform of w^2 = 3/8 -
// cos(2 pi t/T_w)/2 + cos(4 pi t/T_w)/8, i.e. -2/3 one bin (1/T_w) apart, 1/6
// two bins apart and 0 from three bins on (the Hann window's kernel: Harris,
// "On the use of windows for harmonic analysis with the discrete Fourier
// transform", Proc. IEEE 66(1), 1978, 51-83); the longer windows, whose
// lengths are whole multiples of T_w by default, are then a whole number >=
// 3 of their bins apart too. Given the inputs, the checks at these
// frequencies are then independent trials, and the number within is
// Bin(n, 0.95) for a correct model (or more, the circle being wider where
// leakage counts as noise): a count that can be tested.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/frequency/spectral_estimates.h"
#include "flightid/identify/experiment.h"
#include "flightid/pipeline/equivalent_system_fit.h"
#include "flightid/pipeline/fitted_model.h"

namespace flightid {

struct FrequencyResponseOptions {
  // The band (Hz); both 0: the experiment's fit: band, else from 2 cycles of
  // the longest window to a fifth of the sample rate.
  double min_frequency_hz = 0.0;
  double max_frequency_hz = 0.0;
  // Log-spaced analysis frequencies in the band.
  int frequencies = 100;
  // Window lengths (s); empty: T/2, T/4 and T/8 of the shortest maneuver.
  std::vector<double> window_lengths_s;
  double overlap_fraction = 0.5;
  // gamma^2 below which a band is listed as a warning.
  double coherence_threshold = 0.6;
  // Inputs whose mutual coherence exceeds this are treated as correlated.
  double input_coherence_threshold = 0.3;
  std::optional<EquivalentSystemRequest> equivalent;
  // The frequencies linearly spaced from the band's lower end by 3/T_w of the
  // shortest window (nearly independent estimates) instead of `frequencies`
  // log-spaced ones.
  bool resolution_spaced = false;

  bool IsValid(std::string* why) const;
};

struct PairFrequencyResponse {
  std::string output, input, output_unit, input_unit;
  bool conditioned = false;   // MISO, on the other inputs
  Eigen::VectorXcd response;  // H (output unit / input unit)
  // gamma^2: ordinary (single input) or partial (conditioned).
  Eigen::VectorXd coherence;
  Eigen::VectorXd magnitude_random_error;  // eps, a fraction of |H|
  // The radius of the 95 % confidence circle of H, a fraction of |H|.
  Eigen::VectorXd confidence_radius;
  // G_xx, the input's one-sided autospectrum ((input unit)^2/Hz),
  // conditioned on the other inputs where the responses are.
  Eigen::VectorXd input_autospectrum;
  std::vector<LowCoherenceBand> low_coherence;
  // The identified model's G(jw) for this pair (empty without a model), and
  // the fraction of the coherent frequencies within the 95 % band (NaN when
  // none is coherent).
  Eigen::VectorXcd model_response;
  // The model's simulated outputs through the same estimator (empty without
  // them), and the largest |20 log10 |ratio|| (dB) and |angle| (deg) of it to
  // G(jw) over the frequencies checked: the estimator's bias (NaN without
  // them or without a frequency to check).
  Eigen::VectorXcd model_estimate;
  double estimator_bias_db = 0.0, estimator_bias_deg = 0.0;
  // With the model's outputs: gamma_e^2 (above), the frequencies checked
  // being those where it is at least the threshold (else, without them, the
  // data's coherence).
  Eigen::VectorXd expected_coherence;
  double model_within_band = 0.0;
  int coherent_frequencies = 0;
  int within_frequencies = 0;  // of the coherent ones

  Eigen::VectorXd MagnitudeDb() const;
  Eigen::VectorXd PhaseDeg() const;  // unwrapped
  std::string ResponseUnit() const;  // "(rad/s)/(rad)"
};

struct FrequencyResponseSummary {
  Eigen::VectorXd frequencies_rad_per_s;
  std::vector<double> window_lengths_s;
  std::vector<PairFrequencyResponse> pairs;
  std::optional<EquivalentSystemFit> equivalent;
  std::vector<std::string> notes, warnings;
  // The model compared, if any: "<model name> at <operating point> (<model
  // file> at its file values | with the estimates of DIR | ...)".
  std::string model_description;
  bool resolution_spaced = false;    // the frequencies every 3/T_w
  double coherence_threshold = 0.6;  // of the options

  const PairFrequencyResponse* Find(const std::string& output,
                                    const std::string& input) const;
  // The printed summary: per pair the band, coherence, warnings, the model's
  // agreement; then the equivalent system.
  std::string FormatText() const;
  // One row per pair and frequency: output, input, frequency (Hz, rad/s),
  // magnitude (dB), phase (deg), coherence, random errors, conditioned, and
  // the model's magnitude and phase when there is one.
  std::string Csv() const;
  // The equivalent system's fit against the data, one row per frequency of
  // its band ("" without one).
  std::string EquivalentCsv() const;
};

// The data of the responses: per maneuver the inputs and the outputs, and
// their names and units.
struct ResponseData {
  std::vector<std::string> input_names, input_units;
  std::vector<std::string> output_names, output_units;
  std::vector<std::string> segments;
  std::vector<double> sample_periods_s;
  std::vector<Eigen::MatrixXd> inputs, outputs;  // samples x channels
  // The identified model's outputs of a fit (as `outputs`), else empty.
  std::vector<Eigen::MatrixXd> model_outputs;

  // The model inputs and the fitted outputs of the experiment's maneuvers.
  static ResponseData Of(const Experiment& experiment);
  // The same from a fit's time histories (inputs and measured outputs).
  static ResponseData Of(const FitSummary& fit);
  // The experiment's fit: band (0, 0 when none).
  double band_min_hz = 0.0, band_max_hz = 0.0;
};

// A model the responses are compared with: its transfer functions at `point`.
struct ComparedModel {
  std::shared_ptr<const CompiledModel> model;
  std::vector<double> values;  // every model parameter, model order
  OperatingPoint point;
  std::string description;  // FrequencyResponseSummary::model_description
};

// A fit's model at its estimates and operating point (OperatingPointOf).
ComparedModel ComparedModelOf(const FittedModel& fitted);

// The experiment's model at `parameters` (matched by name; the model file's
// value where there is none: the experiment's own parameters, a fit's
// PredictionParameters, a simulation's truth), `source` saying which values
// they are ("at its file values", "with the estimates of DIR"). The model is
// flown through the experiment's maneuvers (flightid/identify/prediction.h),
// its outputs put in `data` (ResponseData::Of(experiment)) as the model's
// outputs, and linearized at zero when it is affine, else at the trim
// nearest the mean flight condition of that flight. Throws NumericalError
// when the simulation diverges or no trim is found.
ComparedModel ExperimentModelAt(const Experiment& experiment,
                                const ParameterSet& parameters,
                                const std::string& source,
                                ResponseData* data);

// Throws InputError for invalid options, a window that fits twice in no
// maneuver, frequencies at or above the Nyquist frequency, or an
// equivalent-system pair that is not in the data. `model` (may be null): the
// model to compare with.
FrequencyResponseSummary EstimateFrequencyResponses(
    const ResponseData& data,
    const FrequencyResponseOptions& options,
    const ComparedModel* model = nullptr);
// The same against a fit's model (ComparedModelOf).
FrequencyResponseSummary EstimateFrequencyResponses(
    const ResponseData& data,
    const FrequencyResponseOptions& options,
    const FittedModel& model);

}  // namespace flightid
