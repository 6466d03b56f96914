// Internal to the identify layer: what the assembly of an experiment
// (flightid/identify/experiment.h; LoadExperiment in experiment.cc) takes
// from the reading of its data items (experiment_record.cc): each item's
// record, its CSV or ULog files read and concatenated, the place of its rows
// in those files for messages, and the channels of a log mapped to model
// names in SI.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "flightid/core/experiment_spec.h"
#include "flightid/io/flight_log.h"

namespace flightid::internal {

// The channels of one log, mapped to model names, in SI.
class ChannelResolver {
 public:
  ChannelResolver(const ExperimentSpec& spec, const io::FlightLog& log)
      : spec_(spec), log_(log) {}

  const ChannelSpec* Spec(const std::string& model_name) const {
    return spec_.Channel(model_name);
  }

  // The raw (unshifted, SI) samples of a model name; nullopt when not mapped
  // and no column has that name.
  std::vector<double> Raw(const std::string& model_name) const;

 private:
  const ExperimentSpec& spec_;
  const io::FlightLog& log_;
};

// One data item's record: its files read (CSV, or ULog with its topics) and
// concatenated in order.
struct DataItemRecord {
  // The log: `owned` (a ULog's channels, concatenated recordings) or a
  // single CSV log held by the caller's map.
  const io::FlightLog& log() const { return view ? *view : owned; }
  const io::FlightLog* view = nullptr;
  io::FlightLog owned;
  std::vector<std::string> files;
  std::vector<bool> ulog;        // per file
  std::vector<int> file_of_row;  // per row, into files
  std::string time_column;
};

DataItemRecord ReadRecord(const ExperimentSpec& spec,
                          const DataSpec& d,
                          std::map<std::string, io::FlightLog>* logs,
                          std::vector<std::string>* notes);

// Reads the CSV logs of `spec` that `logs` does not hold yet into it, at
// once on the pool's threads (ParallelFor) where its workers run already,
// before ReadRecord takes them in turn: a command-line fit's reading of two
// ATTAS logs overlaps. Otherwise, and for one log, it does nothing. A log that
// cannot be read is left out: ReadRecord reads it again where it comes in
// turn and throws then, so the messages and their order are those of
// reading one log after another. The paths are noted as read
// (NoteInputRead) in their order in `spec`, as reading them in turn would.
void ReadLogsAhead(const ExperimentSpec& spec,
                   std::map<std::string, io::FlightLog>* logs);

// Where rows of a record are, for messages: the file of the first, and the
// lines (CSV) or sample numbers (ULog) of those in that file.
struct RowPlace {
  std::string file;
  int line = 0;      // 0 for a ULog
  std::string text;  // "lines 4, 5" or "samples 4, 5"
};

RowPlace PlaceOf(const DataItemRecord& record, const std::vector<size_t>& rows);

}  // namespace flightid::internal
