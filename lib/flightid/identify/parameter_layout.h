// The unknowns of an identification problem and their place in the vectors
// the solver sees (Maine & Iliff, NASA RP-1168, 1986: parameters common to
// every maneuver, initial conditions and biases per maneuver):
//   shared     the free model parameters, then the estimated channel shifts
//              (ParameterKind::kShift, flightid/identify/channel_shift.h),
//              one block for every segment;
//   local[s]   segment s's free initial states, then its output biases.
// The covariance of a fit is ordered [shared | local[0] | local[1] | ...].
//
// The layout is the one map between theta and a ParameterSet
// (flightid/core/parameter_set.h): it takes the model parameters of a
// ParameterSet (values, free, bounds, priors) and the segments' initial states
// and biases, and turns a solution back into EstimatedParameters. Nothing
// else translates between the two.
#pragma once

#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"

namespace flightid {

// Segment s's block of unknowns.
struct SegmentLayout {
  std::vector<int> free_states;   // state indices estimated for this segment
  std::vector<int> bias_outputs;  // fitted-output indices with a bias
  int size() const {
    return static_cast<int>(free_states.size() + bias_outputs.size());
  }
};

class ParameterLayout {
 public:
  // `parameters` holds the model parameters, model order (per-segment
  // entries, if any, are ignored: the segments give their own), and may hold
  // start values of the shifts (kShift entries, by name; else the
  // experiment's starts).
  ParameterLayout(const Experiment& experiment, const ParameterSet& parameters);

  // The shared unknowns: the free model parameters, then the shifts.
  int num_shared() const {
    return static_cast<int>(shared_.size() + shifts_.size());
  }
  int num_shifts() const { return static_cast<int>(shifts_.size()); }
  // The shifts as unknowns (kShift, start value, bounds), in
  // Experiment::shifts order; unknown num_shared() - num_shifts() + i.
  const std::vector<Parameter>& shifts() const { return shifts_; }
  int num_segments() const { return static_cast<int>(segments_.size()); }
  int num_local(int segment) const {
    return segments_[static_cast<size_t>(segment)].size();
  }
  int num_local_total() const;
  // The model parameter index of each shared unknown that is a model
  // parameter (the first shared().size() of them).
  const std::vector<int>& shared() const { return shared_; }
  const SegmentLayout& segment(int s) const {
    return segments_[static_cast<size_t>(s)];
  }
  // The model parameters as given (values of the fixed ones, bounds, priors).
  const ParameterSet& parameters() const { return parameters_; }
  // Shared unknown i: the free model parameters (shared()), then the shifts;
  // its bounds and prior.
  const Parameter& SharedUnknown(int i) const {
    const int model = static_cast<int>(shared().size());
    return i < model ? parameters_[shared()[static_cast<size_t>(i)]]
                     : shifts_[static_cast<size_t>(i - model)];
  }

  // The start: the shared values, and each segment's local values (its initial
  // states as the experiment gives them, biases 0).
  std::vector<double> SharedStart() const;
  std::vector<std::vector<double>> LocalStart() const;

  // Every model parameter's value with the shared unknowns taken from
  // `shared` (num_shared() values; the shifts at the end are not used).
  std::vector<double> ModelValues(const double* shared) const;

  // The estimates of a solution: every model parameter, the shifts, then per
  // segment its free initial states and biases, with start, value and free;
  // sigmas NaN (the caller sets them). *free_indices gets the estimate index
  // of each unknown in covariance order.
  std::vector<EstimatedParameter> Estimates(
      const double* shared,
      const std::vector<std::vector<double>>& local,
      std::vector<int>* free_indices) const;

 private:
  const Experiment* experiment_;
  ParameterSet parameters_;
  std::vector<int> shared_;
  std::vector<Parameter> shifts_;
  std::vector<SegmentLayout> segments_;
};

}  // namespace flightid
