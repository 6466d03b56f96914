// `flightid init`: an experiment file for a user's own log and model file, so
// that a first fit takes minutes, not an afternoon of YAML.
//
// The channel map is guessed from the log's column names and the units written
// in them, each guess with a YAML comment saying why:
//   - a unit in brackets or parentheses: "Elevator [deg]", "V (kt)";
//   - a unit as the last underscore-separated part: "alpha_deg", "q_radps"
//     (rad/s), "q_dps" (deg/s), "V_mps" (m/s), "az_mps2" (m/s^2), "h_ft";
//   - the rest of the name, compared with the model's states, inputs and
//     outputs: the same name (case-sensitive, then ignoring case, spaces and
//     punctuation), else a name of the same quantity ("Elevator" for de,
//     "AoA" for alpha, "Pitch rate" for q, "TAS" for V, ...);
//   - a candidate whose unit has another dimension than the model name's is
//     not taken; a column without a unit is read as SI, and the comment says
//     so.
// The time column is the one named time (t, Time [s], time_s, ...), else the
// first. Segments are the runs between gaps in time (a step over 1.5 times
// the median step, the rule flightid/identify/experiment.h refuses gaps by),
// each a data item with its time window; irregular sampling gets
// `resample_hz:` at the median rate. Initial states are the first samples
// where every state has a column, else estimated.
//
// What is left to the user is listed with the line of the experiment file to
// edit: an input with no column (the fit cannot run without it), a fitted
// output or state with none, angles without a unit whose values look like
// degrees.
#pragma once

#include <string>
#include <vector>

#include "flightid/simulate/maneuver_file.h"

namespace flightid {

struct InitOptions {
  // The logs (CSV); each becomes one data item per segment.
  std::vector<std::string> logs;
  // The model file.
  std::string model;
  // Where the experiment file will be: its paths are made relative to its
  // folder.
  std::string experiment;
  // The time column (empty: guessed).
  std::string time_column;
  bool IsValid(std::string* why) const;
};

// One model name and the column guessed for it.
struct ChannelGuess {
  std::string model_name;
  std::string column;
  std::string unit;  // of the column, as written in the file; empty: SI
  std::string why;   // the comment written beside it
};

struct InitSummary {
  // The experiment file, YAML with a comment on every guess.
  std::string yaml;
  std::vector<ChannelGuess> channels;
  std::string time_column;
  int segments = 0;
  // What to edit or check, each naming the line of `yaml`, the most
  // important first; "line N: ..." (1-based).
  std::vector<std::string> next;
  // Every input has a column: the experiment is expected to load as it is.
  bool complete = false;
};

// Reads the logs and the model. Throws InputError for a log or model file
// that cannot be read, naming file, line and column.
InitSummary InitExperiment(const InitOptions& options);

// The experiment of a log that `flightid simulate` writes from `maneuver`:
// the maneuver's own channel map (columns, units, delays undone by shifts),
// its model and initial state, the recorded model outputs fitted. Paths
// relative to the folder of `experiment`.
std::string ExperimentForManeuver(const ManeuverSpec& maneuver,
                                  const std::string& log,
                                  const std::string& experiment);

// <log without .csv>.experiment.yaml.
std::string ExperimentPathForLog(const std::string& log);

}  // namespace flightid
