// The options of an identification, as the `fit:` block of an experiment file
// states them (flightid/io/experiment_file.h parses them, once, into these
// types; README "The methods" explains each method). Every field has its
// default here; enums are written in files by the names of their
// ToString/FromString tables.
//
// The estimators take their own options (OutputErrorOptions with the nested
// ceres::Solver::Options, StepwiseOptions, ...), made from these by the
// identification pipeline (flightid/pipeline/fit_pipeline.h).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace flightid {

enum class FitMethod {
  kOutputError,         // "output_error": maximum likelihood, simulated outputs
  kEquationError,       // "equation_error": regression on measured states
  kStepwiseRegression,  // "stepwise_regression": term selection, then
                        // equation error
  kFilterError,         // "filter_error": maximum likelihood with a Kalman
                        // filter in the loop (process and measurement noise)
  // "stabilized_output_error": output error with the measured states fed
  // back, the gain then removed (flightid/identify/stabilized_output_error.h)
  kStabilizedOutputError,
  // Frequency-domain methods (flightid/identify/frequency_estimators.h), on
  // the finite Fourier transforms of the data in fit: band.
  kFrequencyEquationError,  // "frequency_equation_error": complex
                            // regression of the transformed state equations
  kFrequencyOutputError,    // "frequency_output_error": transfer functions
                            // of the linearized model against the
                            // transformed outputs, R per output
  // "flight_path_reconstruction": output error on a kinematic model (the IMU
  // as inputs), then the recorded channels corrected for the estimated sensor
  // errors (flightid/pipeline/reconstruct_pipeline.h)
  kFlightPathReconstruction,
};
// True for the two frequency-domain methods.
bool IsFrequencyDomain(FitMethod method);
std::string ToString(FitMethod method);
bool FromString(std::string_view name, FitMethod* method);
std::string ValidNames(FitMethod);

// Where output error starts.
enum class StartValues {
  kModel,          // "model": the model file's values
  kEquationError,  // "equation_error": an equation-error fit's estimates
};
std::string ToString(StartValues start);
bool FromString(std::string_view name, StartValues* start);
std::string ValidNames(StartValues);

// The initial state of each segment.
enum class InitialStateMode {
  kFirstSample,  // "first_sample": the first sample of the state's channel
  kEstimate,     // "estimate": estimated, one per segment
};
std::string ToString(InitialStateMode mode);
bool FromString(std::string_view name, InitialStateMode* mode);
std::string ValidNames(InitialStateMode);

// Inputs between samples in the simulation.
enum class InputInterpolation {
  kLinear,         // "linear"
  kZeroOrderHold,  // "zoh": each sample held to the next
};
std::string ToString(InputInterpolation interpolation);
bool FromString(std::string_view name, InputInterpolation* interpolation);
std::string ValidNames(InputInterpolation);

// M-estimation against outlying samples (OutputErrorOptions::robust_loss).
enum class RobustLoss { kNone, kHuber, kCauchy };
std::string ToString(RobustLoss loss);
bool FromString(std::string_view name, RobustLoss* loss);
std::string ValidNames(RobustLoss);

// Multiple shooting for output error (README "The methods": unstable
// aircraft and poor start values).
enum class MultipleShootingMode {
  kNever,   // "never": plain output error only
  kAuto,    // "auto": when the start diverges or plain output error fails
  kAlways,  // "always": from the start
};
std::string ToString(MultipleShootingMode mode);
bool FromString(std::string_view name, MultipleShootingMode* mode);
std::string ValidNames(MultipleShootingMode);

struct FitOptions {
  FitMethod method = FitMethod::kOutputError;
  StartValues start_values = StartValues::kModel;
  // The model outputs fitted (empty: all of them).
  std::vector<std::string> outputs;
  InitialStateMode initial_state = InitialStateMode::kFirstSample;
  // The measurement-noise covariance R: estimated (relaxed), or fixed at the
  // given variances (output name -> SI^2).
  bool estimate_noise = true;
  std::map<std::string, double> noise_variance;
  // Fitted outputs with an estimated bias per segment.
  std::vector<std::string> biases;
  InputInterpolation interpolation = InputInterpolation::kLinear;
  // Solver iterations per noise relaxation.
  int max_iterations = 100;
  // Relative change of det(R) between relaxations that ends them.
  double convergence = 1e-6;
  // Resample every log to this rate (Hz, linear interpolation); 0: only
  // uniformly sampled logs are accepted.
  double resample_hz = 0.0;
  RobustLoss robust_loss = RobustLoss::kNone;
  // In noise standard deviations; 0: the loss's default (Huber 1.345,
  // Cauchy 2.385).
  double robust_scale = 0.0;
  // Stepwise regression: partial F to enter and to stay.
  double f_in = 4.0, f_out = 4.0;
  MultipleShootingMode multiple_shooting = MultipleShootingMode::kAuto;
  // The length of a multiple-shooting piece, s.
  double shooting_interval_s = 1.0;
  // Output error is checked against an independent equation-error estimate
  // where the states are measured (flightid/identify/cross_check.h): the
  // stability of both models and the estimates in sigma. With
  // multiple_shooting auto or always, a disagreement also runs output error
  // from the equation-error estimates and keeps the better path.
  bool cross_check = true;

  // Frequency-domain analysis (the frequency-domain methods, `flightid
  // frequency-response`, the report's Bode plots): the band [band_min_hz,
  // band_max_hz] (`band: [f0, f1]`, Hz; both 0: not given) and the spacing of
  // the analysis frequencies (`frequency_spacing:`, Hz; 0: the resolution
  // 1/T of each maneuver's record length T, the spacing at which the
  // transforms of white noise are uncorrelated; Klein & Morelli 2006, ch. 7).
  double band_min_hz = 0.0, band_max_hz = 0.0;
  double frequency_spacing_hz = 0.0;
  bool has_band() const { return band_max_hz > 0.0; }

  // Filter error (method: filter_error; flightid/identify/filter_error.h).
  // The states with process noise: the diagonal of the distribution matrix F
  // of x' = f(x, u) + F w (w white, unit intensity), estimated unless
  // process_noise_fixed. Start values per state in (state unit)/sqrt(s)
  // (process_noise: {q: 0.01}); states without one start from the default.
  // Empty: every state that the fitted outputs depend on.
  std::vector<std::string> process_noise;
  std::map<std::string, double> process_noise_start;
  bool process_noise_fixed = false;
  // The line of the process_noise key (0: none), for messages.
  int process_noise_line = 0;

  // The line of the `fit:` block in the experiment file (0: none), for
  // messages.
  int source_line = 0;

  bool IsValid(std::string* why) const;

  // The fixed noise variances (noise_variance) of the fitted outputs, in
  // their order. Throws InputError naming `experiment_file`, source_line and
  // the first output that has none.
  Eigen::VectorXd FixedNoiseVariances(
      const std::vector<std::string>& fitted_outputs,
      const std::string& experiment_file) const;
};

}  // namespace flightid
