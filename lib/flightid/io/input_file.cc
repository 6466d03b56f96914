#include "flightid/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"

namespace flightid::io {

namespace {

constexpr const char* kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
constexpr char kSuffixes[] = {'\0', 'k', 'M', 'G', 'T', 'P'};

// A positive integer with an optional suffix k, K, M, G, T or P (powers of
// 1024); false if `text` is anything else or overflows.
bool ParseSize(const char* text, uint64_t* value) {
  const char* p = text;
  if (*p < '0' || *p > '9') return false;
  uint64_t v = 0;
  for (; *p >= '0' && *p <= '9'; ++p) {
    const uint64_t digit = static_cast<uint64_t>(*p - '0');
    if (v > (UINT64_MAX - digit) / 10) return false;
    v = v * 10 + digit;
  }
  int shift = 0;
  if (*p) {
    const char suffix = *p == 'K' ? 'k' : *p;
    for (int i = 1; i < 6; ++i) {
      if (suffix == kSuffixes[i]) shift = 10 * i;
    }
    if (shift == 0 || p[1] != '\0') return false;
  }
  if (shift > 0 && v > (UINT64_MAX >> shift)) return false;
  *value = v << shift;
  return *value > 0;
}

void FromVariable(const char* variable, uint64_t* limit) {
  const char* text = std::getenv(variable);
  if (!text) return;
  if (!ParseSize(text, limit)) {
    throw InputError(std::string(variable) + "='" + text +
                     "' is not a positive size (an integer, optionally with "
                     "k, M, G or T for powers of 1024)");
  }
}

// The smallest round value of at least `bytes`, with a suffix: 5.2 GiB -> 6G.
std::string SuggestBytes(uint64_t bytes) {
  int unit = 0;
  while (unit < 5 && (bytes >> (10 * (unit + 1))) > 0) ++unit;
  const uint64_t scale = uint64_t{1} << (10 * unit);
  const uint64_t n = bytes / scale + (bytes % scale ? 1 : 0);
  std::string text = std::to_string(n);
  if (unit > 0) text += kSuffixes[unit];
  return text;
}

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

[[noreturn]] void RefuseKind(const std::string& path, mode_t mode) {
  throw InputError(path, 0, 0,
                   std::string("not a regular file (") + KindOf(mode) +
                       "); flightid reads its inputs only from regular files");
}

}  // namespace

bool ReadLimits::Check(std::string* why) const {
  const char* zero = max_log_bytes == 0    ? "max_log_bytes"
                     : max_yaml_bytes == 0 ? "max_yaml_bytes"
                     : max_columns == 0    ? "max_columns"
                     : max_rows == 0       ? "max_rows"
                                           : nullptr;
  if (zero) {
    if (why) *why = std::string("ReadLimits::") + zero + " must be positive";
    return false;
  }
  if (max_columns > kMaxColumns) {
    if (why)
      *why = "ReadLimits::max_columns must be at most " +
             std::to_string(kMaxColumns);
    return false;
  }
  return true;
}

ReadLimits ReadLimits::FromEnvironment() {
  ReadLimits limits;
  FromVariable("FLIGHTID_MAX_LOG_BYTES", &limits.max_log_bytes);
  FromVariable("FLIGHTID_MAX_YAML_BYTES", &limits.max_yaml_bytes);
  FromVariable("FLIGHTID_MAX_COLUMNS", &limits.max_columns);
  FromVariable("FLIGHTID_MAX_ROWS", &limits.max_rows);
  return limits;
}

std::string HowToRaise(const char* variable,
                       const char* field,
                       const std::string& value) {
  return std::string("raise it with ") + variable + "=" + value +
         " in the environment (ReadLimits::" + field + " in the library)";
}

std::string FormatBytes(uint64_t bytes) {
  int unit = 0;
  while (unit < 5 && (bytes >> (10 * (unit + 1))) > 0) ++unit;
  if (unit == 0) return std::to_string(bytes) + " bytes";
  char scaled[32];
  std::snprintf(scaled, sizeof scaled, "%.3g",
                static_cast<double>(bytes) /
                    static_cast<double>(uint64_t{1} << (10 * unit)));
  return std::string(scaled) + " " + kUnits[unit] + " (" +
         std::to_string(bytes) + " bytes)";
}

InputFile::InputFile(const std::string& path,
                     const std::string& what,
                     uint64_t max_bytes,
                     const char* variable,
                     const char* field)
    : path_(path),
      what_(what),
      max_bytes_(max_bytes),
      variable_(variable),
      field_(field) {
  const std::string cannot_open = "cannot open " + what + " for reading";
  // The kind is checked before the file is opened (opening some devices does
  // something), and again on the open descriptor (the path may have been
  // replaced in between).
  struct stat before;
  if (::stat(path.c_str(), &before) != 0)
    throw InputError(path, 0, 0, cannot_open);
  if (!S_ISREG(before.st_mode)) RefuseKind(path, before.st_mode);
  do {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  } while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0) throw InputError(path, 0, 0, cannot_open);
  struct stat opened;
  if (::fstat(fd_, &opened) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, 0, 0, cannot_open);
  }
  if (!S_ISREG(opened.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    RefuseKind(path, opened.st_mode);
  }
  size_ = static_cast<uint64_t>(opened.st_size);
  NoteInputRead(path);
  if (size_ > max_bytes_) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, 0, 0,
                     "the " + what + " is " + FormatBytes(size_) +
                         ", over the limit of " + FormatBytes(max_bytes_) +
                         "; " +
                         HowToRaise(variable, field, SuggestBytes(size_)));
  }
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

size_t InputFile::Read(char* buffer, size_t capacity) {
  ssize_t got;
  do {
    got = ::read(fd_, buffer, capacity);
  } while (got < 0 && errno == EINTR);
  if (got < 0) {
    throw InputError(path_, 0, 0,
                     "cannot read " + what_ + ": " + std::strerror(errno));
  }
  read_ += static_cast<uint64_t>(got);
  if (read_ > max_bytes_) {
    throw InputError(path_, 0, 0,
                     "the " + what_ + " grew while it was read to more than " +
                         "the limit of " + FormatBytes(max_bytes_) + "; " +
                         HowToRaise(variable_, field_, SuggestBytes(read_)));
  }
  return static_cast<size_t>(got);
}

std::string ReadTextFile(const std::string& path,
                         const std::string& what,
                         const ReadLimits& limits) {
  InputFile file(path, what, limits.max_yaml_bytes, "FLIGHTID_MAX_YAML_BYTES",
                 "max_yaml_bytes");
  try {
    // One byte more than the size, so the read that finds the end of the file
    // needs no second buffer; files of /proc report 0 and grow the buffer.
    std::string text(static_cast<size_t>(file.size()) + 1, '\0');
    size_t used = 0;
    for (;;) {
      if (used == text.size()) text.resize(2 * text.size() + 4096);
      const size_t got = file.Read(&text[used], text.size() - used);
      if (got == 0) break;
      used += got;
    }
    text.resize(used);
    return text;
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, 0,
                     "not enough memory to read the " + what + " (" +
                         FormatBytes(file.size()) + ")");
  }
}

}  // namespace flightid::io
