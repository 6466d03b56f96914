// The data items of an experiment read into records
// (flightid/identify/internal/experiment_record.h): CSV logs used where they
// are or concatenated, PX4 ULog files (flightid/io/ulog.h) read for the
// channels their topics or the channel map name, the place of rows in the
// files for messages, and the channels of a log evaluated (a column or an
// expression of columns) and converted to SI.
#include "flightid/identify/internal/experiment_record.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <optional>

#include "flightid/core/error.h"
#include "flightid/core/expression.h"
#include "flightid/core/inputs_read.h"
#include "flightid/core/names.h"
#include "flightid/core/parallel_for.h"
#include "flightid/identify/experiment.h"
#include "flightid/io/flight_log.h"
#include "flightid/io/ulog.h"

namespace flightid::internal {

namespace {

std::string Rows(const std::vector<int>& lines) {
  std::string s;
  for (size_t i = 0; i < lines.size() && i < 5; ++i)
    s += (i ? ", " : "") + std::to_string(lines[i]);
  if (lines.size() > 5)
    s += ", ... (" + std::to_string(lines.size()) + " in all)";
  return s;
}

// A column's name as a channel expression writes it: each character an
// identifier cannot hold (the '.', '[', ']' and '@' of the ULog columns
// "topic@1.field[0]") becomes '_', a trailing one dropped. So
// "vehicle_local_position.z" is vehicle_local_position_z and
// "sensor_combined.gyro_rad[1]" sensor_combined_gyro_rad_1 in an expression.
std::string IdentifierOf(const std::string& column) {
  std::string id = column;
  for (char& c : id) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  }
  while (id.size() > 1 && id.back() == '_' && column.back() != '_')
    id.pop_back();
  return id;
}

bool IsULogFile(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".ulg") == 0;
}

// The channels of a ULog data item: its topics' fields ("q" standing for
// q[0], q[1], ...), or without topics: the columns the channel map names.
std::vector<std::string> ULogChannelNames(const ExperimentSpec& spec,
                                          const DataSpec& d,
                                          const io::ULogFile& file) {
  std::vector<std::string> channels;
  auto add = [&](const std::string& c) {
    if (std::find(channels.begin(), channels.end(), c) == channels.end())
      channels.push_back(c);
  };
  for (const auto& [label, fields] : d.topics) {
    std::string name = label;
    int multi_id = 0;
    if (const size_t at = label.find('@'); at != std::string::npos) {
      name = label.substr(0, at);
      multi_id = std::atoi(label.c_str() + at + 1);
    }
    const io::ULogTopic* topic = file.FindTopic(name, multi_id);
    if (!topic) {
      // FlightLogFromULog names the topics the log has.
      add(label + "." + (fields.empty() ? "timestamp" : fields.front()));
      continue;
    }
    if (fields.empty()) {
      for (const auto& f : topic->fields) {
        if (f.name != "timestamp") add(label + "." + f.name);
      }
      continue;
    }
    for (const auto& f : fields) {
      if (topic->Find(f) < 0 && topic->Find(f + "[0]") >= 0) {
        for (int i = 0; topic->Find(f + "[" + std::to_string(i) + "]") >= 0;
             ++i)
          add(label + "." + f + "[" + std::to_string(i) + "]");
      } else {
        add(label + "." + f);
      }
    }
  }
  if (d.topics.empty()) {
    for (const auto& c : spec.channels) {
      if (c.column.find('.') != std::string::npos) add(c.column);
    }
    if (channels.empty()) {
      throw InputError(spec.path, d.line, 0,
                       "data item " + d.name +
                           ": name the topics to read "
                           "from the ULog file " +
                           d.file +
                           " (topics: {vehicle_attitude: [phi, theta, psi], "
                           "sensor_combined: [gyro_rad]}), or map channels to "
                           "its fields (p: sensor_combined.gyro_rad[0])");
    }
  }
  return channels;
}

}  // namespace

std::vector<double> ChannelResolver::Raw(const std::string& model_name) const {
  const ChannelSpec* c = Spec(model_name);
  if (!c) {
    const int col = log_.Find(model_name);
    if (col < 0) {
      throw InputError(spec_.path, 0, 0,
                       "model name '" + model_name +
                           "' has no channel: map it under channels: "
                           "(no column of " +
                           log_.path + " has that name" +
                           DidYouMean(model_name, log_.columns) + ")");
    }
    return log_.data[static_cast<size_t>(col)];
  }
  std::vector<double> v;
  if (!c->column.empty()) {
    const int col = log_.Find(c->column);
    if (col < 0) {
      throw InputError(spec_.path, c->line, 0,
                       "channel " + c->model_name + ": no column '" +
                           c->column + "' in " + log_.path +
                           DidYouMean(c->column, log_.columns));
    }
    v = log_.data[static_cast<size_t>(col)];
  } else {
    TapeBuilder builder(static_cast<int>(log_.columns.size()));
    std::vector<std::string> identifiers;
    for (const auto& column : log_.columns)
      identifiers.push_back(IdentifierOf(column));
    const int out = builder.Compile(
        c->expression, c->expression_where,
        [&](const std::string& name) {
          const int exact = log_.Find(name);
          if (exact >= 0) return exact;
          const auto it =
              std::find(identifiers.begin(), identifiers.end(), name);
          return it == identifiers.end()
                     ? -1
                     : static_cast<int>(it - identifiers.begin());
        },
        identifiers);
    const Tape tape = builder.Finish();
    std::vector<double> slots(static_cast<size_t>(tape.num_slots));
    LoadConstants(tape, slots.data());
    v.resize(log_.rows());
    for (size_t r = 0; r < log_.rows(); ++r) {
      for (size_t k = 0; k < log_.columns.size(); ++k)
        slots[k] = log_.data[k][r];
      Evaluate(tape, slots.data());
      v[r] = slots[static_cast<size_t>(out)];
    }
  }
  for (double& x : v) x *= c->to_si;
  return v;
}

DataItemRecord ReadRecord(const ExperimentSpec& spec,
                          const DataSpec& d,
                          std::map<std::string, io::FlightLog>* logs,
                          std::vector<std::string>* notes) {
  DataItemRecord record;
  uint64_t first_ulog_start = 0;
  bool have_ulog_start = false;
  const std::vector<std::string> files = d.Files();
  if (files.size() == 1 && !IsULogFile(d.file)) {
    // One CSV log: used where it is, not copied.
    if (!logs->count(d.file)) logs->emplace(d.file, io::ReadFlightLog(d.file));
    record.view = &logs->at(d.file);
    record.files = {d.file};
    record.ulog = {false};
    record.time_column = spec.time_column;
    if (record.view->Find(spec.time_column) < 0) {
      throw InputError(spec.path, 0, 0,
                       "no time column '" + spec.time_column + "' in " +
                           d.file +
                           DidYouMean(spec.time_column, record.view->columns) +
                           " (set time: in the experiment)");
    }
    record.file_of_row.assign(record.view->rows(), 0);
    return record;
  }
  for (const std::string& path : files) {
    io::FlightLog log;
    std::string time_column = spec.time_column;
    const bool ulog = IsULogFile(path);
    if (ulog) {
      io::ULogReadOptions read;
      for (const auto& [label, fields] : d.topics)
        read.topics.push_back(label.substr(0, label.find('@')));
      if (d.topics.empty()) {
        for (const auto& c : spec.channels) {
          if (c.column.find('.') != std::string::npos)
            read.topics.push_back(c.column.substr(
                0, std::min(c.column.find('.'), c.column.find('@'))));
        }
      }
      const io::ULogFile file = io::ReadULog(path, read);
      io::ULogChannelOptions options;
      options.channels = ULogChannelNames(spec, d, file);
      options.resample_hz =
          d.resample_hz > 0 ? d.resample_hz : spec.fit.resample_hz;
      io::ULogChannels channels = io::FlightLogFromULog(file, options);
      log = std::move(channels.log);
      time_column = "time_s";
      // Recordings after the first continue its clock.
      if (!have_ulog_start) {
        first_ulog_start = channels.start_timestamp_us;
        have_ulog_start = true;
      }
      const double offset = (static_cast<double>(channels.start_timestamp_us) -
                             static_cast<double>(first_ulog_start)) *
                            1e-6;
      for (double& t : log.data[0]) t += offset;
      for (const auto& n : channels.notes)
        notes->push_back(d.name + " (" + path + "): " + n);
    } else {
      if (!logs->count(path)) logs->emplace(path, io::ReadFlightLog(path));
      log = logs->at(path);
    }
    const int tcol = log.Find(time_column);
    if (tcol < 0) {
      throw InputError(spec.path, 0, 0,
                       "no time column '" + time_column + "' in " + path +
                           DidYouMean(time_column, log.columns) +
                           " (set time: in the experiment)");
    }
    const int index = static_cast<int>(record.files.size());
    record.files.push_back(path);
    record.ulog.push_back(ulog);
    if (index == 0) {
      record.owned = std::move(log);
      record.time_column = time_column;
      record.file_of_row.assign(record.owned.rows(), 0);
      continue;
    }
    // A later recording: the same channels, appended.
    io::FlightLog& all = record.owned;
    for (size_t c = 0; c < all.columns.size(); ++c) {
      const std::string& name =
          c == static_cast<size_t>(all.Find(record.time_column))
              ? time_column
              : all.columns[c];
      const int from = log.Find(name);
      if (from < 0) {
        throw InputError(path, 0, 0,
                         "recording " + std::to_string(index + 1) +
                             " of data item " + d.name + " has no column '" +
                             name + "' (the first, " + record.files.front() +
                             ", has)" + DidYouMean(name, log.columns));
      }
      const auto& v = log.data[static_cast<size_t>(from)];
      all.data[c].insert(all.data[c].end(), v.begin(), v.end());
    }
    all.line_of_row.insert(all.line_of_row.end(), log.line_of_row.begin(),
                           log.line_of_row.end());
    record.file_of_row.resize(all.line_of_row.size(), index);
  }
  if (record.files.size() > 1) {
    std::string list;
    for (const auto& f : record.files) list += (list.empty() ? "" : ", ") + f;
    notes->push_back(d.name + ": " + std::to_string(record.files.size()) +
                     " recordings concatenated (" + list + ")");
  }
  return record;
}

void ReadLogsAhead(const ExperimentSpec& spec,
                   std::map<std::string, io::FlightLog>* logs) {
  std::vector<std::string> paths;
  for (const DataSpec& d : spec.data) {
    for (const std::string& path : d.Files()) {
      if (IsULogFile(path) || logs->count(path) ||
          std::find(paths.begin(), paths.end(), path) != paths.end())
        continue;
      paths.push_back(path);
    }
  }
  // Only where a worker runs already (a fit started it): starting one costs
  // more than it saves on the logs (flightid check of the ATTAS experiment,
  // which starts none, took 10 % longer so).
  if (paths.size() < 2 || !ParallelWorkersStarted()) return;
  for (const std::string& path : paths) NoteInputRead(path);
  const int n = static_cast<int>(paths.size());
  std::vector<std::optional<io::FlightLog>> read(paths.size());
  ParallelFor(n, n, [&](int i) {
    try {
      read[static_cast<size_t>(i)] =
          io::ReadFlightLog(paths[static_cast<size_t>(i)]);
    } catch (...) {
      // Left to ReadRecord, which reads it again in turn and throws there.
    }
  });
  for (size_t i = 0; i < paths.size(); ++i) {
    if (read[i]) logs->emplace(paths[i], std::move(*read[i]));
  }
}

RowPlace PlaceOf(const DataItemRecord& record,
                 const std::vector<size_t>& rows) {
  RowPlace place;
  if (rows.empty()) return place;
  const int f = record.file_of_row[rows.front()];
  place.file = record.files[static_cast<size_t>(f)];
  const bool ulog = record.ulog[static_cast<size_t>(f)];
  std::vector<int> lines;
  for (size_t r : rows) {
    if (record.file_of_row[r] == f)
      lines.push_back(record.log().line_of_row[r]);
  }
  place.line = ulog ? 0 : lines.front();
  place.text = std::string(ulog ? "samples " : "lines ") + Rows(lines);
  return place;
}

}  // namespace flightid::internal

namespace flightid {

using internal::DataItemRecord;
using internal::ReadRecord;

DataRecord ReadDataRecord(const ExperimentSpec& spec, const DataSpec& item) {
  std::map<std::string, io::FlightLog> logs;
  std::vector<std::string> notes;
  DataItemRecord record = ReadRecord(spec, item, &logs, &notes);
  DataRecord out;
  out.log = record.view ? *record.view : std::move(record.owned);
  out.time_column = record.time_column;
  return out;
}

}  // namespace flightid
