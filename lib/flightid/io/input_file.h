// Opening the files flightid reads, with limits checked before anything is
// allocated.
//
// Every reader of io/ opens its file through InputFile: it accepts only a
// regular file (not /dev/zero, a FIFO, a directory or a socket, which would
// block or never end), and refuses a file over its size limit with one
// InputError that names the file, its size, the limit and how to raise it.
// Nothing is allocated before these checks, and the readers turn a failed
// allocation into an InputError, so no std::bad_alloc comes out of them.
//
// The limits and their defaults, generous for flight-test data (4 GiB holds
// 10 hours at 100 Hz of 100 channels printed with 11 characters each; 10^8
// rows are 28 hours at 1 kHz):
//
//   limit            default        environment variable
//   max_log_bytes    4 GiB          FLIGHTID_MAX_LOG_BYTES
//   max_yaml_bytes   16 MiB         FLIGHTID_MAX_YAML_BYTES
//   max_columns      100000         FLIGHTID_MAX_COLUMNS
//   max_rows         100000000      FLIGHTID_MAX_ROWS
//
// A library user passes a ReadLimits to the readers; the readers' default
// argument, ReadLimits::FromEnvironment(), is the table above with each
// variable that is set replacing its default, so a user of the command line
// raises a limit for one run with e.g. `FLIGHTID_MAX_LOG_BYTES=16G flightid
// fit ...`. A value is a positive integer with an optional suffix k, M, G or
// T (powers of 1024): 16G, 500M, 1000000.
#pragma once

#include <cstdint>
#include <string>

namespace flightid::io {

// The most columns a flight log can have whatever the limit: 2^32 - 2.
constexpr uint64_t kMaxColumns = 0xFFFFFFFEu;

struct ReadLimits {
  // Largest flight log (a data file of an experiment, the time histories
  // `flightid report` reads back), in bytes.
  uint64_t max_log_bytes = uint64_t{4} << 30;
  // Largest YAML file (model, experiment, maneuver, and every file a model
  // includes) and derivative or state-space table, in bytes. These are
  // written by hand; the largest bundled one is 10 kB.
  uint64_t max_yaml_bytes = uint64_t{16} << 20;
  // Most columns (channel names in the header) of a flight log; at most
  // kMaxColumns.
  uint64_t max_columns = 100000;
  // Most data rows of a flight log (comment and blank lines not counted).
  uint64_t max_rows = 100000000;

  // Every limit must be positive, and max_columns at most kMaxColumns.
  bool Check(std::string* why) const;

  // The defaults above, each replaced by its environment variable where that
  // is set. Throws InputError naming the variable if a value is not a
  // positive size.
  static ReadLimits FromEnvironment();
};

// "raise it with FLIGHTID_MAX_ROWS=1000000000 in the environment
// (ReadLimits::max_rows in the library)": the end of every message about a
// limit, with `value` the suggested new limit.
std::string HowToRaise(const char* variable,
                       const char* field,
                       const std::string& value);

// A size for a message: "227 kB (227067 bytes)", "4 GiB (4294967296 bytes)".
std::string FormatBytes(uint64_t bytes);

// An open input file. The constructor throws InputError naming the file:
//   "cannot open <what> for reading" if it cannot be opened (the message of
//   the readers before limits existed);
//   "<what> is not a regular file (it is a directory)" for a directory, a
//   FIFO, a character or block device or a socket;
//   "<what> is 5 GiB (...), over the limit of 4 GiB (...); raise it with ..."
//   if it is larger than `max_bytes` (`variable` and `field` name the limit).
// A FIFO is opened without blocking, so even a FIFO no one writes to is
// refused at once.
class InputFile {
 public:
  InputFile(const std::string& path,
            const std::string& what,
            uint64_t max_bytes,
            const char* variable,
            const char* field);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // The size the file system reports (0 for some files of /proc that still
  // have content; Read then continues to the end of the file).
  uint64_t size() const { return size_; }
  // Reads up to `capacity` bytes; returns the number read, 0 at the end of
  // the file. Throws InputError on a read error, and when the bytes read in
  // all exceed the limit (a file that grew after it was opened).
  size_t Read(char* buffer, size_t capacity);

 private:
  std::string path_;
  std::string what_;
  uint64_t max_bytes_;
  const char* variable_;
  const char* field_;
  int fd_ = -1;
  uint64_t size_ = 0;
  uint64_t read_ = 0;
};

// The whole of a text file (a YAML file or a table) within
// limits.max_yaml_bytes. `what` names it in messages ("model file").
std::string ReadTextFile(const std::string& path,
                         const std::string& what,
                         const ReadLimits& limits);

}  // namespace flightid::io
