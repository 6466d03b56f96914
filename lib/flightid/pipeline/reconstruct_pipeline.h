// Flight-path reconstruction (the data-compatibility check of flight-test
// engineering; Jategaonkar 2015, ch. 10; Klein & Morelli 2006, ch. 10; SIDPAC
// compfmc/xsmep): a kinematic model driven by the recorded accelerometers and
// rate gyros (datasets/models/flight_path_reconstruction.yaml, or its
// longitudinal form) is fitted by output error to the recorded airspeed,
// vane angles, attitude and altitude. The unknowns are each sensor's bias and
// scale factor (model parameters <channel>_bias, <channel>_scale), the time
// shifts of channels (shift: estimate, ParameterKind::kShift; a sensor that
// lags by tau has shift -tau) and the initial states; the wind, constant in
// NED axes, when freed.
//
// The corrected log: every recorded channel the experiment maps to a model
// input or fitted output is shifted by its estimated shift and freed of its
// estimated sensor error,
//   input i (IMU):      corrected u_i = <i>_true = (u_i - bias) / (1 + scale)
//   output j (air data, attitude, altitude):
//                       corrected z_j = z_j - (y_j - y_j,true)
// with y_j the model's sensor output and y_j,true the same quantity at the
// c.g. without sensor errors (the model outputs <j>_true; for a vane on a
// boom, y - y_true also holds the rate-induced flow angle). The values are
// written in the columns' own units and names, so the log replaces the
// recorded one in the experiments of `flightid fit`; channels without a
// <name>_true output are copied as recorded (shifted where estimated), and
// columns the experiment does not use are copied where the time stamps
// match.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/identify/experiment.h"
#include "flightid/pipeline/fit_pipeline.h"

namespace flightid {

struct ReconstructionSummary {
  // The output-error fit of the kinematic model (method
  // flight_path_reconstruction).
  FitSummary fit;
  // The corrected log (CSV, core/csv_writer.h): the time column, then the
  // record's columns, the corrected ones replaced; the segments one after
  // another.
  std::string corrected_log;
  // What was applied to each channel, one line each ("alpha (alpha_deg, deg):
  // shifted +0.05 s, sensor error alpha - alpha_true removed"), and the
  // channels left as recorded.
  std::vector<std::string> corrections;
  // The sensor-error estimates (biases, scale factors, shifts, wind) with
  // their sigma, one line each, in the parameters' units.
  std::vector<std::string> estimates;

  // The text of reconstruction.txt: the estimates and the corrections.
  std::string Note() const;
};

// Fits `experiment` (its fit: block, the method output error on the
// kinematic model) and corrects its channels. Throws InputError when the
// model has no <name>_true output for any fitted output or input (not a
// reconstruction model), NumericalError when the fitted model cannot be
// flown.
ReconstructionSummary ReconstructFlightPath(const Experiment& experiment,
                                            const FitPipelineOptions& options);

// The corrected log, the note and the fit's files (fit.json, estimates.csv,
// timehistories.csv) written as one output set into `dir`: log.csv,
// reconstruction.txt, fit.json, estimates.csv, timehistories.csv. Nothing is
// written when it fails (InputError naming the folder).
void WriteReconstructionFolder(const ReconstructionSummary& reconstruction,
                               const std::string& dir,
                               const std::vector<std::string>& inputs);

}  // namespace flightid
