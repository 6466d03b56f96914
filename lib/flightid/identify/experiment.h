// An experiment ready to fit: the compiled model, the fitted outputs and one
// Segment per maneuver, assembled from an experiment file
// (flightid/io/experiment_file.h) and its logs.
//
// Assembly checks, each an InputError naming the file and line (or row): a
// model name with no channel, a channel naming a missing column, a fitted
// output that is not a model output, time that does not increase (duplicate or
// decreasing stamps), irregular sampling or gaps (unless resampling was
// requested: linear interpolation onto a uniform grid, stated in the notes),
// NaN samples in a channel the fit uses, a segment shorter than 3 samples.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flightid/core/experiment_spec.h"
#include "flightid/core/parameter_set.h"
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
};

Experiment LoadExperiment(const ExperimentSpec& spec);
// The same with some data files already read: `logs` maps a data file path,
// as the spec holds it (resolved), to its log; the others are read.
Experiment LoadExperiment(const ExperimentSpec& spec,
                          const std::map<std::string, io::FlightLog>& logs);
Experiment LoadExperiment(const std::string& experiment_file);

// What `flightid check` prints: model, channels, segments, sampling,
// parameters.
std::string DescribeExperiment(const Experiment& experiment);

}  // namespace flightid
