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
// Against an identified model (a fit's folder): its transfer functions at its
// operating point (flightid/pipeline/fitted_model.h), and per pair the
// fraction of the coherent frequencies where the model lies within the 95 %
// band of the estimate, |ln(|H_model| / |H|)| <= 2 eps and |angle H_model -
// angle H| <= 2 eps rad (eps the normalized random error of |H|, which is also
// the standard deviation of its phase in rad; Bendat & Piersol, "Random
// Data", 4th ed., 2010, sec. 9.2).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/frequency/equivalent_system.h"
#include "flightid/frequency/spectral_estimates.h"
#include "flightid/identify/experiment.h"
#include "flightid/pipeline/fitted_model.h"

namespace flightid {

// A low-order equivalent system of one pair, output/input:
//   K prod_i (s + z_i) e^{-tau s} / [prod_j (s^2 + 2 zeta_j wn_j s + wn_j^2)
//   prod_l (s + p_l)]
// with `numerator` first-order zeros and a denominator of order `denominator`
// (denominator / 2 second-order pairs, one first-order pole if odd), fitted
// over [min, max] rad/s (default 0.1-10 rad/s, the MIL-STD-1797A band).
struct EquivalentSystemRequest {
  std::string output, input;
  int numerator = 1;
  int denominator = 2;
  double min_frequency_rad_per_s = 0.1;
  double max_frequency_rad_per_s = 10.0;
};

// "q/de:1/2" (output/input:numerator/denominator, orders 0-4), optionally
// ",band=0.5-15" (rad/s). Throws InputError naming --flag and the text.
EquivalentSystemRequest ParseEquivalentSystem(const std::string& flag,
                                              const std::string& text);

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

  bool IsValid(std::string* why) const;
};

struct PairFrequencyResponse {
  std::string output, input, output_unit, input_unit;
  bool conditioned = false;   // MISO, on the other inputs
  Eigen::VectorXcd response;  // H (output unit / input unit)
  // gamma^2: ordinary (single input) or partial (conditioned).
  Eigen::VectorXd coherence;
  Eigen::VectorXd magnitude_random_error;  // eps, a fraction of |H|
  std::vector<LowCoherenceBand> low_coherence;
  // The identified model's G(jw) for this pair (empty without a model), and
  // the fraction of the coherent frequencies within the 95 % band (NaN when
  // none is coherent).
  Eigen::VectorXcd model_response;
  double model_within_band = 0.0;
  int coherent_frequencies = 0;

  Eigen::VectorXd MagnitudeDb() const;
  Eigen::VectorXd PhaseDeg() const;  // unwrapped
};

struct EquivalentSystemFit {
  EquivalentSystemRequest request;
  EquivalentSystemSummary summary;
  // The equivalent system's Bode values at every analysis frequency.
  Eigen::VectorXd magnitude_db, phase_deg;
  // "K (s + z1) e^{-tau s} / (s^2 + 2 zeta wn s + wn^2)" with the values.
  std::string Formula() const;
  // The parameters with sigma, J and the MIL-STD-1797A guidance.
  std::string FormatText() const;
};

struct FrequencyResponseSummary {
  Eigen::VectorXd frequencies_rad_per_s;
  std::vector<double> window_lengths_s;
  std::vector<PairFrequencyResponse> pairs;
  std::optional<EquivalentSystemFit> equivalent;
  std::vector<std::string> notes, warnings;
  std::string model_description;  // the model compared, if any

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

  // The model inputs and the fitted outputs of the experiment's maneuvers.
  static ResponseData Of(const Experiment& experiment);
  // The same from a fit's time histories (inputs and measured outputs).
  static ResponseData Of(const FitSummary& fit);
  // The experiment's fit: band (0, 0 when none).
  double band_min_hz = 0.0, band_max_hz = 0.0;
};

// Throws InputError for invalid options, a window longer than every maneuver,
// frequencies at or above the Nyquist frequency, or an equivalent-system pair
// that is not in the data. `model` (may be null): the identified model to
// compare with.
FrequencyResponseSummary EstimateFrequencyResponses(
    const ResponseData& data,
    const FrequencyResponseOptions& options,
    const FittedModel* model = nullptr);

}  // namespace flightid
