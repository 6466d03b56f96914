// `flightid check`: a file read and checked as what it is, and a description
// of what was found, without fitting or flying anything long.
//  - experiment file (has data:): the model, data and channel map assembled
//    (flightid/identify/experiment.h, DescribeExperiment);
//  - model file (states:, equations:, include: ...): compiled; its states,
//    inputs, outputs and parameters with units;
//  - maneuver file (duration:, sample_rate:): read, and its model flown once;
//  - derivative or reference table (.csv): read, units to SI;
//  - state-space file (.csv with states, A and B rows): read, its modes.
#pragma once

#include <string>

#include "flightid/core/error.h"

namespace flightid {

enum class FileKind {
  kExperiment,
  kModel,
  kManeuver,
  kTable,
  kStateSpace,
  // A PX4 ULog (.ulg): its info, topics with multi ids, message sizes and
  // data points as pyulog's ulog_info prints them (io::FormatULogInfo).
  kULog,
};

// From the extension and the top-level keys; InputError when it is none of
// them.
FileKind DetectFileKind(const std::string& path);

// What `flightid check` prints, ending with an "ok: ..." line and a "next:"
// line (the command that uses the file: fit an experiment, init an
// experiment for a model, simulate a maneuver, modes or validate with a
// table). Throws the file's InputError (file, line, column) when it is not
// right.
std::string CheckFile(const std::string& path);

// What to fix after `error` from CheckFile(path): "next: edit FILE line L
// (column C): ..., then flightid check PATH again".
std::string CheckNextStep(const std::string& path, const InputError& error);

}  // namespace flightid
