// PX4 autopilot logs in the ULog binary format ("ULog File Format", PX4 User
// Guide, docs.px4.io/main/en/dev_log/ulog_file_format.html), with the
// reference reader pyulog (github.com/PX4/pyulog) as the definition of what a
// reader reports.
//
// A file is a 16-byte header, then messages, all little-endian:
//
//   header   "ULog" 0x01 0x12 0x35 | uint8 version | uint64 timestamp (us)
//   message  uint16 msg_size | uint8 msg_type | msg_size bytes of payload
//
//   'B' flag bits (first message only): uint8 compat[8], uint8 incompat[8],
//       uint64 appended_offsets[3]; incompat[0] bit 0 = data appended at those
//       offsets (a message cut by an offset is dropped), any other incompat
//       bit: the file cannot be read
//   'F' format: "name:type field;type field;..." where type is a basic type
//       (int8_t .. uint64_t, float, double, bool, char), another format (a
//       nested type), either with an optional "[N]" array size; fields named
//       _padding* are alignment bytes
//   'I' info: uint8 key_len, "type key", value; 'M' multi-info: uint8
//       is_continued first; 'P' parameter (like 'I'); 'Q' parameter default:
//       uint8 default_types first
//   'A' subscription: uint8 multi_id, uint16 msg_id, format name;
//       'R' removal: uint16 msg_id
//   'D' data: uint16 msg_id, the message (its top-level trailing padding not
//       written)
//   'L' logged string: uint8 level ('0' emergency .. '7' debug), uint64
//       timestamp, text; 'C' tagged: uint8 level, uint16 tag, uint64
//       timestamp, text
//   'S' sync: 8 magic bytes; 'O' dropout: uint16 duration (ms)
//
// Fields are flattened as pyulog does: an array "float[4] q" becomes q[0] ..
// q[3] (an array of size 1 stays "q"), a nested "position_setpoint current"
// becomes current.lat, current.lon, ...; padding fields are dropped from the
// field list but keep their bytes. A topic's message size is pyulog's: the
// format's size without its top-level trailing padding, which is the size of
// its 'D' payload after the msg_id.
//
// Errors: a malformed or truncated file throws one InputError "file: byte N:
// what", N the offset of the offending message (or of the header). Every size
// is checked against the bytes left before anything is allocated from it, and
// formats are bounded (nesting 32 deep, a message at most 65533 bytes) before
// they are flattened. Stricter than pyulog, which skips what it cannot read:
// a message of size 0, a data message for a msg id no 'A' message subscribed,
// a data message of the wrong size, and a last message cut by the end of the
// file (unless ULogReadOptions::allow_cut_end) are errors here. Messages of
// unknown types are skipped with a note, as the format asks of readers.
// ReadULog refuses what is not a regular file (a FIFO, /dev/zero, a directory)
// and files over ULogReadOptions::max_file_bytes (default 1 GiB): the decoded
// fields take 8 bytes per field per data point, 7.1 MB for the 4.05 MB
// sample.ulg (9.7 MB of heap at the peak of its parse).
//
// Speed: one pass over the messages records where each topic's data messages
// start, then the fields are decoded into their columns in blocks of rows;
// the 4 MB sample.ulg parses in about 3 ms of CPU time
// (bench/io_benchmark.cc, BM_ParseULogSample).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "flightid/io/flight_log.h"

namespace flightid::io {

enum class ULogBasicType {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kBool,
  kChar,
};
// "int8_t" .. "uint64_t", "float", "double", "bool", "char".
std::string ToString(ULogBasicType type);
// False when `name` is not a basic type (it may be a nested format).
bool FromString(std::string_view name, ULogBasicType* type);
int SizeOf(ULogBasicType type);  // bytes

// One field of an 'F' message as written: "float[4] q" is {"float", 4, "q"}.
struct ULogFormatField {
  std::string type;    // a basic type or the name of a format
  int array_size = 0;  // 0: not an array
  std::string name;
};

struct ULogFormat {
  std::string name;
  std::vector<ULogFormatField> fields;
};

// One scalar of a subscribed message after flattening.
struct ULogField {
  std::string name;  // "timestamp", "q[0]", "current.lat", "esc[3].esc_rpm"
  ULogBasicType type = ULogBasicType::kUInt8;
  int offset = 0;  // bytes from the start of the message (after the msg_id)
};

// One subscription: a topic and its multi id (instance), with its data.
struct ULogTopic {
  std::string name;
  int multi_id = 0;
  int message_size = 0;           // bytes, as pyulog counts them (see above)
  std::vector<ULogField> fields;  // padding dropped; "timestamp" is one of them
  std::vector<uint64_t> timestamps_us;  // one per data point
  // values[field][point], the fields in the order of `fields`, every type as a
  // double (exact for all but 64-bit integers over 2^53). Empty for a topic
  // left out by ULogReadOptions::topics.
  std::vector<std::vector<double>> values;

  size_t points() const { return timestamps_us.size(); }
  // Index of a field or -1.
  int Find(const std::string& field) const;
  // A char array `array` (fields array[0] .. array[N-1]) at one data point as
  // text, up to its first NUL. Empty when the topic has no such array.
  std::string Text(const std::string& array, size_t point) const;
  // "topic" for multi id 0, "topic@N" for multi id N (the channel prefix).
  std::string Label() const;
};

// The value of an 'I', 'M', 'P' or 'Q' message.
struct ULogValue {
  // As written: "char[40]", "int32_t", "float", "uint8_t[16]".
  std::string type;
  std::string bytes;  // the value as logged; for char[N] the text

  bool IsText() const;  // type char[N]
  // The number of a scalar of a basic type (integers, float, double, bool);
  // NaN for text, arrays and other types.
  double Number() const;
};

struct ULogInfo {
  std::string key;
  ULogValue value;
};

// A multi-info key: each entry is one message and the messages continuing it
// (is_continued = 1), as pyulog's msg_info_multiple_dict[key].
struct ULogMultiInfo {
  std::string key;
  std::vector<std::vector<ULogValue>> entries;
};

struct ULogParameter {
  std::string name;
  ULogValue value;
};

// A 'P' message in the data section: a parameter changed in flight.
struct ULogParameterChange {
  uint64_t timestamp_us = 0;  // pyulog's last timestamp when it was logged
  std::string name;
  ULogValue value;
};

struct ULogParameterDefault {
  std::string name;
  ULogValue value;
  int default_types = 0;  // bit 0: system default, bit 1: configuration
};

// An 'L' message, or a 'C' message (tagged).
struct ULogMessage {
  int level = 0;  // the byte as logged: '0' (emergency) .. '7' (debug)
  uint64_t timestamp_us = 0;
  std::string text;
  bool tagged = false;
  int tag = 0;
};
// "EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO",
// "DEBUG" for '0' .. '7', else "UNKNOWN" (pyulog's log_level_str).
std::string ULogLevelName(int level);

// An 'O' message: the logger lost `duration_ms` of data.
struct ULogDropout {
  uint64_t timestamp_us = 0;  // pyulog's last timestamp when it was logged
  int duration_ms = 0;
};

struct ULogFile {
  std::string path;
  int version = 0;
  uint64_t start_timestamp_us = 0;  // the header's timestamp
  // The largest non-zero data timestamp, or the start (pyulog's
  // last_timestamp).
  uint64_t last_timestamp_us = 0;
  std::array<uint8_t, 8> compat_flags{};
  std::array<uint8_t, 8> incompat_flags{};
  std::vector<uint64_t> appended_offsets;  // the non-zero ones, increasing
  std::vector<ULogFormat> formats;         // in file order
  std::vector<ULogTopic> topics;  // in the order of their first 'A' message
  // One per key (a repeated key keeps its last value), in order of first
  // appearance; likewise the multi-info keys.
  std::vector<ULogInfo> info;
  std::vector<ULogMultiInfo> multi_info;
  // The 'P' messages of the definitions: the initial values, one per name.
  std::vector<ULogParameter> parameters;
  std::vector<ULogParameterChange> parameter_changes;
  std::vector<ULogParameterDefault> parameter_defaults;
  std::vector<ULogMessage> messages;  // 'L' and 'C' in file order
  std::vector<ULogDropout> dropouts;
  int sync_messages = 0;
  // What was read but not used: messages of unknown types (skipped, as the
  // format asks of readers), a message cut by an appended-data offset.
  std::vector<std::string> notes;

  const ULogTopic* FindTopic(const std::string& name, int multi_id = 0) const;
  const ULogValue* FindInfo(const std::string& key) const;
};

struct ULogReadOptions {
  // ReadULog refuses larger files before reading them (1 GiB).
  uint64_t max_file_bytes = uint64_t{1} << 30;
  // Decode the fields of these topics only (empty: all). The others keep
  // their fields and timestamps, so FormatULogInfo is unchanged.
  std::vector<std::string> topics;
  // A last message cut by the end of the file (the logger stopped while
  // writing it) is dropped with a note instead of an InputError.
  bool allow_cut_end = false;

  bool Check(std::string* why) const;
};

// Throws InputError "path: byte N: what" (see the file comment).
ULogFile ReadULog(const std::string& path, const ULogReadOptions& options = {});
ULogFile ParseULog(std::string_view bytes,
                   const std::string& path,
                   const ULogReadOptions& options = {});

// pyulog's `ulog_info` text (`ulog_info -v` when verbose: every info message,
// the multi-info values in full; otherwise perf_* info is left out and
// multi-info is counted), byte for byte: start time and duration, dropouts,
// info messages sorted by key, then the topics that have data sorted by name
// and multi id with their message size, number of data points and bytes.
// Values print as Python prints them (str of a str, repr of a float or of
// bytes for arrays and other types).
std::string FormatULogInfo(const ULogFile& file, bool verbose = true);
// pyulog's `ulog_messages` text: "h:mm:ss LEVEL: text" per 'L' message. pyulog
// leaves the tagged 'C' messages out; they are listed here in file order as
// "h:mm:ss LEVEL [tag N]: text".
std::string FormatULogMessages(const ULogFile& file);

// Topic fields as a FlightLog for identification.
struct ULogChannelOptions {
  // "topic.field" (multi id 0) or "topic@N.field" (multi id N), fields as
  // flattened ("vehicle_attitude.q[0]", "sensor_combined.gyro_rad[1]"), and the
  // Euler angles "topic.phi", "topic.theta", "topic.psi" (rad) derived from
  // the topic's q[0..3] when it has no field of that name.
  std::vector<std::string> channels;
  // 0: the channels must share one clock (one topic, or topics with identical
  // timestamps). > 0: every channel is linearly interpolated onto a uniform
  // grid at this rate over the span common to its topics, at most 10^7
  // samples (quaternions are interpolated, with the sign of each sample
  // matched to the one before, and then turned into Euler angles).
  double resample_hz = 0.0;

  bool Check(std::string* why) const;
};

struct ULogChannels {
  // Columns "time_s" (s from the first row), then the channels in the order
  // asked, named "topic.field" or "topic@N.field". line_of_row holds the
  // sample number (1-based), since a ULog has no lines.
  FlightLog log;
  uint64_t start_timestamp_us = 0;  // the ULog timestamp of time_s = 0
  // The dropouts ("time_s = 12.345: the logger lost 62 ms of data") and the
  // resampling.
  std::vector<std::string> notes;
};

// The channels asked, as a FlightLog. The Euler angles come from the PX4
// attitude quaternion q = (w, x, y, z) (Hamilton, the rotation from FRD body
// to NED earth axes, as vehicle_attitude.q): normalized, it is ned_from_body,
// and phi, theta, psi are its 3-2-1 angles (EulerFromQuaternion,
// frames/rotations.h; theta in [-pi/2, pi/2], psi in (-pi, pi]); a zero
// quaternion gives NaN.
// Throws InputError naming the file for an unknown topic or field, topics
// with different clocks without resample_hz (naming the topics and their
// rates), and when resampling for a topic with one sample, timestamps that
// do not increase, no common time span or a grid over 10^7 samples.
ULogChannels FlightLogFromULog(const ULogFile& file,
                               const ULogChannelOptions& options);

}  // namespace flightid::io
