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
};

// One data item: a file, optionally a time window, given initial states.
struct DataSpec {
  std::string name;
  std::string file;                                // resolved path
  std::optional<double> window_begin, window_end;  // s
  std::map<std::string, double> initial_state;     // SI, given values
  int line = 0;
};

struct ExperimentSpec {
  std::string path;
  std::string model_file;  // resolved path
  std::string time_column = "time";
  std::vector<DataSpec> data;
  std::vector<ChannelSpec> channels;
  FitOptions fit;

  // The channel of a model name, or null (the log column of that name is
  // then read, SI).
  const ChannelSpec* Channel(const std::string& model_name) const;
};

}  // namespace flightid
