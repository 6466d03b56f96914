// An experiment as its file states it (flightid/io/experiment_file.h reads
// it): the model, the data files and their segments, the channel map, and the
// fit options. Plain data with paths resolved; flightid/identify/experiment.h
// assembles it with the model and the logs into something to fit.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/expression.h"
#include "flightid/core/fit_options.h"

namespace flightid {

// How a model name (state, input or output) is read from a log.
struct ChannelSpec {
  std::string model_name;
  std::string column;  // or empty when `expression` is given
  std::string expression;
  SourceLocation expression_where;
  std::string unit_text;  // empty: the column is already SI
  double to_si = 1.0;
  double shift = 0.0;  // s: the samples are moved this much later
  int line = 0;

  // shift: estimate (or {start: s, bounds: [lo, hi]}): the shift is an
  // unknown of the fit (ParameterKind::kShift), starting at `shift`, within
  // [shift_lower, shift_upper] (s). Inputs and fitted outputs only.
  bool estimate_shift = false;
  double shift_lower = -1.0, shift_upper = 1.0;
};

// One data item: a file, optionally a time window, given initial states.
struct DataSpec {
  std::string name;
  std::string file;                                // resolved path
  std::optional<double> window_begin, window_end;  // s
  std::map<std::string, double> initial_state;     // SI, given values
  int line = 0;

  // Recordings concatenated after `file` in this order (files: [a, b, c]:
  // file = a, more_files = {b, c}; resolved): one record whose time goes on
  // increasing from file to file, split at its gaps like any log.
  std::vector<std::string> more_files;
  // A PX4 ULog (.ulg) file: the topics read, each with its fields as
  // flattened ("q[0]", "gyro_rad[1]", the derived "phi"; empty: every
  // field), keyed "topic" or "topic@N" for multi id N. The channels are then
  // the columns "topic.field" / "topic@N.field" with the time column
  // "time_s" (flightid/io/ulog.h, FlightLogFromULog).
  std::vector<std::pair<std::string, std::vector<std::string>>> topics;
  // Topics on different clocks are put on one grid at this rate (Hz, linear
  // interpolation; 0: fit: resample_hz, and without it one clock is needed).
  double resample_hz = 0.0;
  // Every file of the item: `file`, then `more_files`.
  std::vector<std::string> Files() const;
};

// An experiment's change to a model parameter (parameters: in the file): a
// value, free or fixed, bounds. The model stays as compiled; only the
// ParameterSet the fit starts from changes.
struct ParameterOverride {
  std::string name;
  std::optional<double> value;  // SI
  std::optional<bool> free;
  std::optional<double> lower, upper;  // SI
  int line = 0;
};

struct ExperimentSpec {
  std::string path;
  std::string model_file;  // resolved path
  std::string time_column = "time";
  std::vector<DataSpec> data;
  std::vector<ChannelSpec> channels;
  FitOptions fit;
  std::vector<ParameterOverride> parameters;

  // The channel of a model name, or null (the log column of that name is
  // then read, SI).
  const ChannelSpec* Channel(const std::string& model_name) const;
};

}  // namespace flightid
