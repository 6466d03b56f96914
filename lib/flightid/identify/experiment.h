// An experiment ready to fit: the compiled model, the fitted outputs and one
// Segment per maneuver, assembled from an experiment file
// (flightid/io/experiment_file.h) and its logs.
//
// Assembly checks, each an InputError naming the file and line (or row): a
// model name with no channel, a channel naming a missing column, a fitted
// output that is not a model output, time that does not increase (duplicate or
// decreasing stamps), irregular sampling (unless resampling was requested:
// linear interpolation onto a uniform grid, stated in the notes), NaN samples
// in a channel the fit uses, a data item with no stretch of 3 samples.
//
// Gaps and recordings: a log whose time steps once by more than 1.5 times its
// median step (maneuvers recorded back to back with pauses, a recorder that
// stopped) is split at each such gap into segments "<name>.1", "<name>.2", ...,
// each with its own initial state; a stretch shorter than 3 samples between
// two gaps is left out. Both are stated in the notes. (With fit: resample_hz
// the log is interpolated onto its grid across the gaps instead.) A data item
// may also name several recordings (files: [a.csv, b.csv]), concatenated in
// that order into one record (same columns; time increasing across them),
// which then splits at its gaps in the same way. The data item's given
// initial states are those of its first segment; the later ones start from
// the first sample of each state's channel, and states without a channel are
// estimated there.
//
// PX4 ULog files (.ulg, flightid/io/ulog.h) are read like a CSV log: the data
// item's topics: name the fields, which become the columns "topic.field"
// ("topic@N.field" for multi id N) beside the time column "time_s" (s from the
// first sample); a field name without its index ("q", "gyro_rad") stands for
// all its elements. Topics on several clocks need resample_hz:. The logger's
// dropouts are notes with their times; a malformed or truncated file is one
// InputError naming the byte offset.
//
// Estimated shifts (`shift: estimate`, flightid/identify/channel_shift.h): each
// becomes a ChannelShift of the experiment, and every segment keeps the
// unshifted samples of that channel (ShiftSource): an input's for the
// estimator to interpolate, an output's for WithShiftsApplied (the estimator
// interpolates the model output instead).
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flightid/core/experiment_spec.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/channel_shift.h"
#include "flightid/io/flight_log.h"
#include "flightid/models/compiled_model.h"

namespace flightid {

struct Segment {
  std::string name;
  std::string file;
  double dt = 0.0;                // s, uniform
  std::vector<double> time;       // s
  Eigen::MatrixXd inputs;         // samples x model inputs, SI
  Eigen::MatrixXd measured;       // samples x fitted outputs, SI
  Eigen::VectorXd initial_state;  // SI
  std::vector<bool> initial_state_free;
  std::vector<int> bias_outputs;  // indices into the fitted outputs
  // The states where a channel measures them (equation error), samples x
  // states; columns of unmeasured states are NaN.
  Eigen::MatrixXd measured_states;
  int first_row_line = 0;  // file line of the first sample
  // Per estimated shift (Experiment::shifts): the channel's unshifted
  // samples; `inputs` and `measured` hold them unshifted too.
  std::vector<ShiftSource> shift_sources;
  // The data item (ExperimentSpec::data) the segment comes from.
  int data_item = -1;
  int samples() const { return static_cast<int>(measured.rows()); }
};

struct Experiment {
  ExperimentSpec spec;
  std::shared_ptr<const CompiledModel> model;
  // The model parameters as the experiment states them (the model file's start
  // values, free/fixed, bounds and priors): where an estimator starts unless it
  // is given other values. A fit changes values here, never the model.
  ParameterSet parameters;
  std::vector<int> fit_outputs;  // model output index of each fitted output
  std::vector<Segment> segments;
  std::vector<std::string>
      notes;  // what was done to the data (resampling, shifts)
  // The channels whose time shift is estimated (shift: estimate), in channel
  // map order.
  std::vector<ChannelShift> shifts;

  // The model output names of fit_outputs, in their order.
  std::vector<std::string> FittedOutputNames() const;
};

Experiment LoadExperiment(const ExperimentSpec& spec);
// The same with some data files already read: `logs` maps a data file path,
// as the spec holds it (resolved), to its log; the others are read.
Experiment LoadExperiment(const ExperimentSpec& spec,
                          const std::map<std::string, io::FlightLog>& logs);
Experiment LoadExperiment(const std::string& experiment_file);

// A data item's record as LoadExperiment reads it: its files concatenated,
// a ULog's topic fields as columns; and the name of its time column.
struct DataRecord {
  io::FlightLog log;
  std::string time_column;
};
DataRecord ReadDataRecord(const ExperimentSpec& spec, const DataSpec& item);

// What `flightid check` prints: model, channels, segments, sampling,
// parameters.
std::string DescribeExperiment(const Experiment& experiment);

// Which channels WithShiftsApplied moves: the inputs alone (the data as an
// output-error fit compares them: an output's shift moves the model output,
// channel_shift.h), or the fitted outputs' records too (the measurement put
// on the model's clock: a corrected log, a prediction).
enum class ShiftedChannels { kInputs, kInputsAndOutputs };

// The experiment with its estimated shifts applied at `values` (one per
// Experiment::shifts, s): every segment's shifted inputs, and with
// kInputsAndOutputs its shifted fitted outputs, interpolated by the spline of
// channel_shift.h, the sources dropped; the same experiment when there are
// none.
Experiment WithShiftsApplied(const Experiment& experiment,
                             const std::vector<double>& values,
                             ShiftedChannels which);
// The values of the shifts in `parameters` (kShift entries, by name), or
// their starts where it has none.
std::vector<double> ShiftValues(const Experiment& experiment,
                                const ParameterSet& parameters);

}  // namespace flightid
