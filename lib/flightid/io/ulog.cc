// The ULog types' functions and the readers of flightid/io/ulog.h
// ("ULog File Format", PX4 User Guide, and pyulog as the reference reader):
// basic types by name and size, topic and value accessors, ParseULog on bytes
// and ReadULog on a regular file; the parser is in ulog_parser.cc and
// ulog_formats.cc, the info text in ulog_info.cc, the conversion to a
// FlightLog in ulog_channels.cc.
#include "flightid/io/ulog.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/io/internal/ulog_parser.h"

namespace flightid::io {

using internal::kHeaderSize;
using internal::LoadAsDouble;
using internal::Parser;
using internal::StartsWith;

std::string ToString(ULogBasicType type) {
  switch (type) {
    case ULogBasicType::kInt8:
      return "int8_t";
    case ULogBasicType::kUInt8:
      return "uint8_t";
    case ULogBasicType::kInt16:
      return "int16_t";
    case ULogBasicType::kUInt16:
      return "uint16_t";
    case ULogBasicType::kInt32:
      return "int32_t";
    case ULogBasicType::kUInt32:
      return "uint32_t";
    case ULogBasicType::kInt64:
      return "int64_t";
    case ULogBasicType::kUInt64:
      return "uint64_t";
    case ULogBasicType::kFloat:
      return "float";
    case ULogBasicType::kDouble:
      return "double";
    case ULogBasicType::kBool:
      return "bool";
    case ULogBasicType::kChar:
      return "char";
  }
  return "?";
}

bool FromString(std::string_view name, ULogBasicType* type) {
  static const std::pair<std::string_view, ULogBasicType> kTypes[] = {
      {"int8_t", ULogBasicType::kInt8},   {"uint8_t", ULogBasicType::kUInt8},
      {"int16_t", ULogBasicType::kInt16}, {"uint16_t", ULogBasicType::kUInt16},
      {"int32_t", ULogBasicType::kInt32}, {"uint32_t", ULogBasicType::kUInt32},
      {"int64_t", ULogBasicType::kInt64}, {"uint64_t", ULogBasicType::kUInt64},
      {"float", ULogBasicType::kFloat},   {"double", ULogBasicType::kDouble},
      {"bool", ULogBasicType::kBool},     {"char", ULogBasicType::kChar}};
  for (const auto& [n, t] : kTypes) {
    if (n == name) {
      *type = t;
      return true;
    }
  }
  return false;
}

int SizeOf(ULogBasicType type) {
  switch (type) {
    case ULogBasicType::kInt8:
    case ULogBasicType::kUInt8:
    case ULogBasicType::kBool:
    case ULogBasicType::kChar:
      return 1;
    case ULogBasicType::kInt16:
    case ULogBasicType::kUInt16:
      return 2;
    case ULogBasicType::kInt32:
    case ULogBasicType::kUInt32:
    case ULogBasicType::kFloat:
      return 4;
    case ULogBasicType::kInt64:
    case ULogBasicType::kUInt64:
    case ULogBasicType::kDouble:
      return 8;
  }
  return 1;
}

int ULogTopic::Find(const std::string& field) const {
  for (size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == field) return static_cast<int>(i);
  }
  return -1;
}

std::string ULogTopic::Text(const std::string& array, size_t point) const {
  std::string text;
  if (point >= points() || values.empty()) return text;
  auto is_char = [this](int f) {
    return f >= 0 &&
           fields[static_cast<size_t>(f)].type == ULogBasicType::kChar;
  };
  const int single = Find(array);
  if (is_char(single)) {
    const double c = values[static_cast<size_t>(single)][point];
    if (c != 0) text += static_cast<char>(static_cast<int>(c));
    return text;
  }
  // The elements array[0], array[1], ... follow one another in `fields`.
  const int first = Find(array + "[0]");
  if (!is_char(first)) return text;
  for (size_t f = static_cast<size_t>(first), i = 0; f < fields.size();
       ++f, ++i) {
    if (fields[f].type != ULogBasicType::kChar ||
        fields[f].name != array + "[" + std::to_string(i) + "]")
      break;
    const double c = values[f][point];
    if (c == 0) break;
    text += static_cast<char>(static_cast<int>(c));
  }
  return text;
}

std::string ULogTopic::Label() const {
  return multi_id == 0 ? name : name + "@" + std::to_string(multi_id);
}

bool ULogValue::IsText() const { return StartsWith(type, "char["); }

double ULogValue::Number() const {
  ULogBasicType basic;
  if (!FromString(type, &basic) ||
      bytes.size() != static_cast<size_t>(SizeOf(basic)) ||
      basic == ULogBasicType::kChar) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return LoadAsDouble(basic, bytes.data());
}

std::string ULogLevelName(int level) {
  static const char* kNames[] = {"EMERGENCY", "ALERT",  "CRITICAL", "ERROR",
                                 "WARNING",   "NOTICE", "INFO",     "DEBUG"};
  if (level < '0' || level > '7') return "UNKNOWN";
  return kNames[level - '0'];
}

const ULogTopic* ULogFile::FindTopic(const std::string& name,
                                     int multi_id) const {
  for (const auto& t : topics) {
    if (t.name == name && t.multi_id == multi_id) return &t;
  }
  return nullptr;
}

const ULogValue* ULogFile::FindInfo(const std::string& key) const {
  for (const auto& i : info) {
    if (i.key == key) return &i.value;
  }
  return nullptr;
}

bool ULogReadOptions::Check(std::string* why) const {
  if (max_file_bytes < kHeaderSize) {
    if (why) *why = "max_file_bytes must be at least 16 (the ULog header)";
    return false;
  }
  return true;
}

ULogFile ParseULog(std::string_view bytes,
                   const std::string& path,
                   const ULogReadOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw InputError("ULog read options: " + why);
  return Parser(bytes, path, options).Parse();
}

ULogFile ReadULog(const std::string& path, const ULogReadOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw InputError("ULog read options: " + why);
  // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat
  // refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(
        path, 0, 0,
        std::string("cannot open the log: ") + std::strerror(errno));
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  NoteInputRead(path);
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    throw InputError(path, 0, 0,
                     "not a regular file (a FIFO, device or directory is not "
                     "read as a log)");
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > options.max_file_bytes) {
    throw InputError(path, 0, 0,
                     "the file has " + std::to_string(size) +
                         " bytes, over the limit of " +
                         std::to_string(options.max_file_bytes) +
                         " (ULogReadOptions::max_file_bytes)");
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(path, 0, 0,
                       "read " + std::to_string(got) + " of " +
                           std::to_string(size) +
                           " bytes (the file shrank or cannot be read)");
    }
    got += static_cast<size_t>(n);
  }
  return Parser(bytes, path, options).Parse();
}

}  // namespace flightid::io
