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
#include <map>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/frames/rotations.h"

namespace flightid::io {

namespace {

constexpr char kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr size_t kHeaderSize = 16;
constexpr size_t kMessageHeaderSize = 3;
// A 'D' payload is at most 65535 bytes, 2 of them the msg_id.
constexpr int64_t kLargestMessage = 65535 - 2;
// PX4 nests formats two or three deep; the limit bounds the recursion.
constexpr int kMaxNesting = 32;
constexpr unsigned char kSyncMagic[8] = {0x2F, 0x73, 0x13, 0x20,
                                         0x25, 0x0C, 0xBB, 0x12};
constexpr size_t kNoTopic = std::numeric_limits<size_t>::max();

// Little-endian loads, independent of the host's byte order.
template <typename U>
U LoadUnsigned(const char* p) {
  U v = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(&v, p, sizeof v);  // one load
#else
  for (size_t i = 0; i < sizeof(U); ++i)
    v |= static_cast<U>(static_cast<unsigned char>(p[i])) << (8 * i);
#endif
  return v;
}

inline double LoadAsDouble(ULogBasicType type, const char* p) {
  switch (type) {
    case ULogBasicType::kInt8:
    case ULogBasicType::kChar:
      return static_cast<int8_t>(LoadUnsigned<uint8_t>(p));
    case ULogBasicType::kUInt8:
      return LoadUnsigned<uint8_t>(p);
    case ULogBasicType::kBool:
      return LoadUnsigned<uint8_t>(p) != 0 ? 1.0 : 0.0;
    case ULogBasicType::kInt16:
      return static_cast<int16_t>(LoadUnsigned<uint16_t>(p));
    case ULogBasicType::kUInt16:
      return LoadUnsigned<uint16_t>(p);
    case ULogBasicType::kInt32:
      return static_cast<int32_t>(LoadUnsigned<uint32_t>(p));
    case ULogBasicType::kUInt32:
      return LoadUnsigned<uint32_t>(p);
    case ULogBasicType::kInt64:
      return static_cast<double>(
          static_cast<int64_t>(LoadUnsigned<uint64_t>(p)));
    case ULogBasicType::kUInt64:
      return static_cast<double>(LoadUnsigned<uint64_t>(p));
    case ULogBasicType::kFloat: {
      const uint32_t bits = LoadUnsigned<uint32_t>(p);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      return f;
    }
    case ULogBasicType::kDouble: {
      const uint64_t bits = LoadUnsigned<uint64_t>(p);
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The field at `offset` of `count` data messages starting at `starts`.
template <ULogBasicType kType>
void DecodeRows(const char* base,
                const size_t* starts,
                size_t count,
                size_t offset,
                double* out) {
  for (size_t r = 0; r < count; ++r)
    out[r] = LoadAsDouble(kType, base + starts[r] + offset);
}

void DecodeRows(ULogBasicType type,
                const char* base,
                const size_t* starts,
                size_t count,
                size_t offset,
                double* out) {
  switch (type) {
#define FLIGHTID_ULOG_DECODE(T)                                     \
  case ULogBasicType::T:                                            \
    DecodeRows<ULogBasicType::T>(base, starts, count, offset, out); \
    break;
    FLIGHTID_ULOG_DECODE(kInt8)
    FLIGHTID_ULOG_DECODE(kUInt8)
    FLIGHTID_ULOG_DECODE(kInt16)
    FLIGHTID_ULOG_DECODE(kUInt16)
    FLIGHTID_ULOG_DECODE(kInt32)
    FLIGHTID_ULOG_DECODE(kUInt32)
    FLIGHTID_ULOG_DECODE(kInt64)
    FLIGHTID_ULOG_DECODE(kUInt64)
    FLIGHTID_ULOG_DECODE(kFloat)
    FLIGHTID_ULOG_DECODE(kDouble)
    FLIGHTID_ULOG_DECODE(kBool)
    FLIGHTID_ULOG_DECODE(kChar)
#undef FLIGHTID_ULOG_DECODE
  }
}

std::string TypeName(uint8_t type) {
  if (type >= 0x20 && type < 0x7f) return std::string("'") + char(type) + "'";
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02x", type);
  return buffer;
}

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

bool IsPadding(std::string_view name) { return StartsWith(name, "_padding"); }

// "float[4]" -> ("float", 4); "float" -> ("float", 0). False on a malformed
// array size (not 1 .. 65535).
bool SplitArrayType(std::string_view type,
                    std::string_view* base,
                    int* array_size) {
  const size_t open = type.find('[');
  if (open == std::string_view::npos) {
    *base = type;
    *array_size = 0;
    return true;
  }
  if (type.back() != ']' || open == 0) return false;
  const std::string_view digits = type.substr(open + 1, type.size() - open - 2);
  if (digits.empty() || digits.size() > 5) return false;
  int n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    n = 10 * n + (c - '0');
  }
  if (n < 1 || n > 65535) return false;
  *base = type.substr(0, open);
  *array_size = n;
  return true;
}

// Python's repr of a float (the shortest digits that read back to the same
// double; fixed notation for exponents -4 .. 15, else d.ddde+XX), which is
// what pyulog prints for a float or double info value.
std::string PythonFloat(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x,
                               std::chars_format::scientific);
  std::string s(buffer, r.ptr);
  std::string out;
  if (s[0] == '-') {
    out = "-";
    s.erase(0, 1);
  }
  const size_t e = s.find('e');
  std::string digits = s.substr(0, e);
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  const int exponent = std::stoi(s.substr(e + 1));
  // value = 0.d1 d2 ... x 10^decpt, as Python's float_repr_style 'short'.
  const int decpt = exponent + 1;
  const int n = static_cast<int>(digits.size());
  if (decpt > -4 && decpt <= 16) {
    if (decpt <= 0) {
      out += "0." + std::string(static_cast<size_t>(-decpt), '0') + digits;
    } else if (decpt >= n) {
      out += digits + std::string(static_cast<size_t>(decpt - n), '0') + ".0";
    } else {
      out += digits.substr(0, static_cast<size_t>(decpt)) + "." +
             digits.substr(static_cast<size_t>(decpt));
    }
    return out;
  }
  out += digits.substr(0, 1);
  if (n > 1) out += "." + digits.substr(1);
  const int shown = decpt - 1;
  char tail[16];
  std::snprintf(tail, sizeof tail, "e%c%02d", shown < 0 ? '-' : '+',
                std::abs(shown));
  return out + tail;
}

// Python's repr of a str (is_bytes false, the text as UTF-8) or of bytes:
// single quotes unless the text has a ' and no ", backslash escapes for the
// quote, \\, \t, \n, \r, \xNN for other control bytes (and for every byte
// over 0x7f in bytes). In a str, code points U+0080 .. U+00A0 and U+00AD
// print as \xNN and every other one as itself (Python also escapes the rarer
// unprintable code points above U+00FF, as \uNNNN); a byte that is not UTF-8
// prints as \xNN (pyulog would have failed to decode it).
std::string PythonQuote(std::string_view s, bool is_bytes) {
  const bool single = s.find('\'') != std::string_view::npos;
  const bool dbl = s.find('"') != std::string_view::npos;
  const char quote = single && !dbl ? '"' : '\'';
  std::string out = is_bytes ? "b" : "";
  out += quote;
  auto hex = [&out](unsigned v) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\x%02x", v);
    out += buffer;
  };
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == static_cast<unsigned char>(quote) || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      hex(c);
    } else if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (is_bytes) {
      hex(c);
    } else {
      const size_t length = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
      bool valid = length > 0 && c < 0xf5 && i + length <= s.size();
      for (size_t k = 1; valid && k < length; ++k)
        valid = (static_cast<unsigned char>(s[i + k]) & 0xc0) == 0x80;
      if (!valid) {
        hex(c);
        continue;
      }
      const unsigned code =
          length == 2 ? ((c & 0x1fu) << 6) |
                            (static_cast<unsigned char>(s[i + 1]) & 0x3fu)
                      : 0x100;
      if (code <= 0xa0 || code == 0xad) {
        hex(code);
      } else {
        out.append(s.substr(i, length));
      }
      i += length - 1;
    }
  }
  out += quote;
  return out;
}

// How pyulog prints a value: str() in "key: value" lines, repr() inside the
// lists of multi-info.
std::string PythonValue(const ULogValue& v, bool repr) {
  if (v.IsText()) return repr ? PythonQuote(v.bytes, false) : v.bytes;
  ULogBasicType type;
  if (!FromString(v.type, &type) ||
      v.bytes.size() != static_cast<size_t>(SizeOf(type)) ||
      type == ULogBasicType::kChar) {
    return PythonQuote(v.bytes, true);
  }
  const char* p = v.bytes.data();
  switch (type) {
    case ULogBasicType::kBool:
      return p[0] != 0 ? "True" : "False";
    case ULogBasicType::kUInt64:
      return std::to_string(LoadUnsigned<uint64_t>(p));
    case ULogBasicType::kInt64:
      return std::to_string(static_cast<int64_t>(LoadUnsigned<uint64_t>(p)));
    case ULogBasicType::kFloat:
    case ULogBasicType::kDouble:
      return PythonFloat(LoadAsDouble(type, p));
    default:
      return std::to_string(static_cast<int64_t>(LoadAsDouble(type, p)));
  }
}

// "h:mm:ss" of int(t / 1e6) seconds, as pyulog prints times.
std::string Clock(double seconds) {
  const uint64_t s = static_cast<uint64_t>(seconds);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%llu:%02u:%02u",
                static_cast<unsigned long long>(s / 3600),
                static_cast<unsigned>(s / 60 % 60),
                static_cast<unsigned>(s % 60));
  return buffer;
}

std::string PadRight(const std::string& s, size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string PadLeft(const std::string& s, size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

// What the parser keeps about a topic beyond ULogTopic.
struct TopicState {
  std::vector<size_t> starts;  // byte offset of each data message's fields
  int timestamp_offset = 0;
  bool decode = true;
  int msg_id = -1;  // while subscribed
};

class Parser {
 public:
  Parser(std::string_view bytes,
         const std::string& path,
         const ULogReadOptions& options)
      : bytes_(bytes),
        options_(options),
        budget_(std::max<int64_t>(static_cast<int64_t>(bytes.size()),
                                  int64_t{1} << 20)) {
    file_.path = path;
  }

  ULogFile Parse() {
    Header();
    size_t pos = kHeaderSize;
    // Sections: the log up to the first appended offset, then each appended
    // part up to the next offset, the last one up to the end of the file.
    size_t section = 0;  // index of the next appended offset
    size_t section_end = bytes_.size();
    while (pos < bytes_.size()) {
      if (pos == section_end) {
        ++section;
        section_end = section < appended_.size()
                          ? static_cast<size_t>(appended_[section])
                          : bytes_.size();
        continue;
      }
      const size_t left = section_end - pos;
      const bool cut_by_append = section_end != bytes_.size();
      if (left < kMessageHeaderSize) {
        Cut(pos, "message header", kMessageHeaderSize, left, section_end);
        if (!cut_by_append) break;
        pos = section_end;
        continue;
      }
      const size_t size = LoadUnsigned<uint16_t>(bytes_.data() + pos);
      const uint8_t type = static_cast<uint8_t>(bytes_[pos + 2]);
      if (size == 0) {
        Fail(pos, "message of type " + TypeName(type) +
                      " has size 0 (no ULog message is empty: the file is "
                      "corrupt)");
      }
      if (size > left - kMessageHeaderSize) {
        Cut(pos, "message of type " + TypeName(type), size,
            left - kMessageHeaderSize, section_end);
        if (!cut_by_append) break;
        pos = section_end;
        continue;
      }
      Message(type, pos, bytes_.substr(pos + kMessageHeaderSize, size));
      pos += kMessageHeaderSize + size;
      if (type == 'B' && !appended_.empty()) {
        if (pos > appended_.front()) {
          Fail(kHeaderSize, "appended-data offset " +
                                std::to_string(appended_.front()) +
                                " lies inside the flag bits message");
        }
        section_end = static_cast<size_t>(appended_.front());
      }
    }
    for (const auto& [type, count_and_first] : unknown_types_) {
      file_.notes.push_back(std::to_string(count_and_first.first) +
                            " message(s) of unknown type " + TypeName(type) +
                            " skipped (first at byte " +
                            std::to_string(count_and_first.second) + ")");
    }
    Decode();
    return std::move(file_);
  }

 private:
  [[noreturn]] void Fail(size_t offset, const std::string& what) const {
    throw InputError(file_.path, 0, 0,
                     "byte " + std::to_string(offset) + ": " + what);
  }

  // A message (or its header) that runs past `section_end`: the end of the
  // file (an error unless allow_cut_end) or an appended-data offset (a message
  // cut when the data were appended, dropped).
  void Cut(size_t pos,
           const std::string& what,
           size_t size,
           size_t left,
           size_t section_end) {
    const std::string sizes = "(size " + std::to_string(size) + ", " +
                              std::to_string(left) + " bytes left)";
    if (section_end != bytes_.size()) {
      file_.notes.push_back("byte " + std::to_string(pos) + ": " + what +
                            " is cut by the data appended at byte " +
                            std::to_string(section_end) + " " + sizes +
                            "; dropped");
      return;
    }
    if (!options_.allow_cut_end)
      Fail(pos, what + " runs past the end of the file " + sizes);
    file_.notes.push_back("byte " + std::to_string(pos) + ": " + what +
                          " is cut by the end of the file " + sizes +
                          "; dropped");
  }

  void Header() {
    if (bytes_.size() < kHeaderSize) {
      Fail(0, "the file has " + std::to_string(bytes_.size()) +
                  " bytes, fewer than the 16 of a ULog header");
    }
    if (std::memcmp(bytes_.data(), kMagic, sizeof kMagic) != 0)
      Fail(0, "not a ULog file (the magic bytes 'ULog' 01 12 35 are missing)");
    file_.version = static_cast<unsigned char>(bytes_[7]);
    file_.start_timestamp_us = LoadUnsigned<uint64_t>(bytes_.data() + 8);
    file_.last_timestamp_us = file_.start_timestamp_us;
  }

  void Message(uint8_t type, size_t pos, std::string_view payload) {
    switch (type) {
      case 'B':
        FlagBits(pos, payload);
        break;
      case 'F':
        Format(pos, payload);
        break;
      case 'I': {
        ULogInfo info;
        Value(pos, "info", payload, &info.key, &info.value);
        auto it = info_index_.find(info.key);
        if (it == info_index_.end()) {
          info_index_.emplace(info.key, file_.info.size());
          file_.info.push_back(std::move(info));
        } else {
          file_.info[it->second].value = std::move(info.value);
        }
        break;
      }
      case 'M':
        MultiInfo(pos, payload);
        break;
      case 'P': {
        ULogParameter p;
        Value(pos, "parameter", payload, &p.name, &p.value);
        if (in_data_) {
          file_.parameter_changes.push_back(
              {file_.last_timestamp_us, std::move(p.name), std::move(p.value)});
        } else {
          auto it = parameter_index_.find(p.name);
          if (it == parameter_index_.end()) {
            parameter_index_.emplace(p.name, file_.parameters.size());
            file_.parameters.push_back(std::move(p));
          } else {
            file_.parameters[it->second].value = std::move(p.value);
          }
        }
        break;
      }
      case 'Q': {
        if (payload.size() < 2)
          Fail(pos, "parameter default message 'Q' is shorter than 2 bytes");
        ULogParameterDefault d;
        d.default_types = static_cast<unsigned char>(payload[0]);
        Value(pos, "parameter default", payload.substr(1), &d.name, &d.value);
        file_.parameter_defaults.push_back(std::move(d));
        break;
      }
      case 'A':
        in_data_ = true;
        Subscribe(pos, payload);
        break;
      case 'R': {
        if (payload.size() != 2) {
          Fail(pos, "removal message 'R' has " +
                        std::to_string(payload.size()) + " bytes, not 2");
        }
        const uint16_t msg_id = LoadUnsigned<uint16_t>(payload.data());
        const size_t t = TopicOf(msg_id);
        if (t == kNoTopic) {
          file_.notes.push_back(
              "byte " + std::to_string(pos) + ": removal of msg id " +
              std::to_string(msg_id) + ", which is not subscribed; ignored");
        } else {
          state_[t].msg_id = -1;
          SetTopic(msg_id, kNoTopic);
        }
        break;
      }
      case 'D':
        in_data_ = true;
        Data(pos, payload);
        break;
      case 'L':
      case 'C':
        in_data_ = true;
        Logged(type, pos, payload);
        break;
      case 'S':
        if (payload.size() != sizeof kSyncMagic ||
            std::memcmp(payload.data(), kSyncMagic, sizeof kSyncMagic) != 0) {
          Fail(pos,
               "sync message 'S' is not the 8 sync bytes 2f 73 13 20 25 "
               "0c bb 12");
        }
        ++file_.sync_messages;
        break;
      case 'O':
        if (payload.size() != 2) {
          Fail(pos, "dropout message 'O' has " +
                        std::to_string(payload.size()) + " bytes, not 2");
        }
        file_.dropouts.push_back(
            {file_.last_timestamp_us,
             static_cast<int>(LoadUnsigned<uint16_t>(payload.data()))});
        break;
      default: {
        auto& [count, first] = unknown_types_[type];
        if (count++ == 0) first = pos;
      }
    }
  }

  void FlagBits(size_t pos, std::string_view payload) {
    if (pos != kHeaderSize) {
      Fail(pos,
           "flag bits message 'B' after the first message (it must "
           "follow the header)");
    }
    if (payload.size() < 40) {
      Fail(pos, "flag bits message 'B' has " + std::to_string(payload.size()) +
                    " bytes, fewer than 40");
    }
    for (int i = 0; i < 8; ++i) {
      file_.compat_flags[static_cast<size_t>(i)] =
          static_cast<uint8_t>(payload[static_cast<size_t>(i)]);
      file_.incompat_flags[static_cast<size_t>(i)] =
          static_cast<uint8_t>(payload[static_cast<size_t>(8 + i)]);
    }
    bool unknown = (file_.incompat_flags[0] & ~1u) != 0;
    for (size_t i = 1; i < 8; ++i) unknown |= file_.incompat_flags[i] != 0;
    if (unknown) {
      std::string flags;
      for (uint8_t f : file_.incompat_flags) {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, " %02x", f);
        flags += buffer;
      }
      Fail(pos, "unknown incompatible flag bits (incompat_flags" + flags +
                    "): the file needs a reader that knows them");
    }
    std::vector<uint64_t> offsets;
    for (size_t i = 0; i < 3; ++i)
      offsets.push_back(LoadUnsigned<uint64_t>(payload.data() + 16 + 8 * i));
    while (!offsets.empty() && offsets.back() == 0) offsets.pop_back();
    const bool appended = (file_.incompat_flags[0] & 1u) != 0;
    if (!appended) {
      if (!offsets.empty()) {
        file_.notes.push_back(
            "appended-data offsets are set but the appended-data flag is "
            "not; the offsets are ignored");
      }
      return;
    }
    for (size_t i = 0; i < offsets.size(); ++i) {
      if (offsets[i] > bytes_.size() ||
          (i > 0 && offsets[i] <= offsets[i - 1]) || offsets[i] == 0) {
        Fail(pos, "appended-data offset " + std::to_string(offsets[i]) +
                      " is not within the file (" +
                      std::to_string(bytes_.size()) +
                      " bytes) and after the previous offset");
      }
    }
    file_.appended_offsets = offsets;
    appended_ = offsets;
  }

  void Format(size_t pos, std::string_view payload) {
    const size_t colon = payload.find(':');
    if (colon == std::string_view::npos || colon == 0)
      Fail(pos, "format message 'F' has no \"name:\" before its fields");
    ULogFormat format;
    format.name = std::string(payload.substr(0, colon));
    if (format_index_.count(format.name)) {
      Fail(pos,
           "format '" + format.name + "' is defined twice (first at byte " +
               std::to_string(format_pos_[format_index_[format.name]]) + ")");
    }
    std::string_view rest = payload.substr(colon + 1);
    std::unordered_set<std::string> names;
    while (!rest.empty()) {
      size_t end = rest.find(';');
      if (end == std::string_view::npos) end = rest.size();
      const std::string_view field = rest.substr(0, end);
      rest.remove_prefix(std::min(rest.size(), end + 1));
      if (field.empty()) continue;
      const size_t space = field.find(' ');
      const std::string where = "format '" + format.name + "': field '" +
                                std::string(field.substr(0, 80)) + "'";
      if (space == std::string_view::npos || space == 0 ||
          space + 1 == field.size() ||
          field.find(' ', space + 1) != std::string_view::npos) {
        Fail(pos, where + " is not \"type name\"");
      }
      std::string_view base;
      ULogFormatField f;
      if (!SplitArrayType(field.substr(0, space), &base, &f.array_size))
        Fail(pos, where + " has a malformed array size (1 .. 65535)");
      f.type = std::string(base);
      f.name = std::string(field.substr(space + 1));
      if (f.name.find_first_of("[]") != std::string::npos) {
        Fail(pos, where +
                      ": an array size goes on the type (\"float[4] q\"), "
                      "not on the name");
      }
      if (!names.insert(f.name).second) {
        Fail(pos,
             "format '" + format.name + "' has two fields '" + f.name + "'");
      }
      format.fields.push_back(std::move(f));
    }
    if (format.fields.empty())
      Fail(pos, "format '" + format.name + "' has no fields");
    format_index_.emplace(format.name, file_.formats.size());
    format_pos_.push_back(pos);
    file_.formats.push_back(std::move(format));
  }

  // "key_len, type key, value" of 'I', 'M' (after is_continued), 'P', 'Q'
  // (after default_types).
  void Value(size_t pos,
             const std::string& what,
             std::string_view payload,
             std::string* key,
             ULogValue* value) {
    const size_t key_length =
        payload.empty() ? 0 : static_cast<unsigned char>(payload[0]);
    if (payload.empty() || key_length + 1 > payload.size()) {
      Fail(pos, what + " message: its key (" + std::to_string(key_length) +
                    " bytes) runs past the message (" +
                    std::to_string(payload.size()) + " bytes)");
    }
    const std::string_view type_key = payload.substr(1, key_length);
    const size_t space = type_key.find(' ');
    if (space == std::string_view::npos || space == 0 ||
        space + 1 == type_key.size()) {
      Fail(pos,
           what + " key '" + std::string(type_key) + "' is not \"type name\"");
    }
    value->type = std::string(type_key.substr(0, space));
    *key = std::string(type_key.substr(space + 1));
    value->bytes = std::string(payload.substr(1 + key_length));
    if (value->IsText()) return;
    // Numbers must have the size of their type; other types stay bytes.
    std::string_view base;
    int count = 0;
    ULogBasicType basic;
    if (SplitArrayType(value->type, &base, &count) &&
        FromString(base, &basic)) {
      const size_t expected = static_cast<size_t>(SizeOf(basic)) *
                              static_cast<size_t>(std::max(count, 1));
      if (value->bytes.size() != expected) {
        Fail(pos, what + " '" + *key + "' of type " + value->type + " has " +
                      std::to_string(value->bytes.size()) + " bytes, not " +
                      std::to_string(expected));
      }
    }
  }

  void MultiInfo(size_t pos, std::string_view payload) {
    if (payload.size() < 2)
      Fail(pos, "multi-info message 'M' is shorter than 2 bytes");
    const bool continued = payload[0] != 0;
    std::string key;
    ULogValue value;
    Value(pos, "multi-info", payload.substr(1), &key, &value);
    auto it = multi_index_.find(key);
    if (it == multi_index_.end()) {
      multi_index_.emplace(key, file_.multi_info.size());
      file_.multi_info.push_back({key, {{std::move(value)}}});
      return;
    }
    auto& entries = file_.multi_info[it->second].entries;
    if (continued) {
      entries.back().push_back(std::move(value));
    } else {
      entries.push_back({std::move(value)});
    }
  }

  // Size of a format (every field, padding included), with recursion and the
  // size of a data message checked. sizes_: -1 unknown, -2 being computed.
  int64_t FormatSize(size_t pos,
                     size_t format,
                     int depth,
                     std::vector<std::string>* chain) {
    if (sizes_[format] >= 0) return sizes_[format];
    const ULogFormat& f = file_.formats[format];
    chain->push_back(f.name);
    auto path = [chain]() {
      std::string s;
      for (const auto& n : *chain) s += (s.empty() ? "" : " -> ") + n;
      return s;
    };
    if (sizes_[format] == -2)
      Fail(pos, "format '" + f.name + "' contains itself (" + path() + ")");
    if (depth > kMaxNesting) {
      Fail(pos, "formats nest deeper than " + std::to_string(kMaxNesting) +
                    " levels (" + path() + ")");
    }
    sizes_[format] = -2;
    int64_t size = 0;
    for (const auto& field : f.fields) {
      ULogBasicType basic;
      int64_t element;
      if (FromString(field.type, &basic)) {
        element = SizeOf(basic);
      } else {
        auto it = format_index_.find(field.type);
        if (it == format_index_.end()) {
          Fail(pos, "format '" + f.name + "' (" + path() + "): field '" +
                        field.name + "' has the unknown type '" + field.type +
                        "'");
        }
        element = FormatSize(pos, it->second, depth + 1, chain);
      }
      size += element * std::max(field.array_size, 1);
      if (size > kLargestMessage) {
        Fail(pos, "format '" + f.name + "' (" + path() + ") is larger than " +
                      std::to_string(kLargestMessage) +
                      " bytes, the most a data message holds");
      }
    }
    chain->pop_back();
    sizes_[format] = size;
    return size;
  }

  // Flattening costs one unit per field made or nested element visited; the
  // budget is the larger of the file's size and 2^20. A data message holds
  // each of its fields in at least one byte, so a log whose topics carry data
  // stays well within it; a small file subscribing to huge formats does not.
  void Charge(size_t pos, int64_t units) {
    budget_ -= units;
    if (budget_ < 0) {
      Fail(pos,
           "the subscriptions so far expand to more fields than a file "
           "of " +
               std::to_string(bytes_.size()) +
               " bytes can carry data for (the limit is the larger of "
               "its size and 2^20)");
    }
  }

  // Appends the scalars of `format` at `offset`, names prefixed, padding
  // skipped (pyulog's _parse_nested_type).
  void Flatten(size_t pos,
               size_t format,
               const std::string& prefix,
               int64_t offset,
               std::vector<ULogField>* fields) {
    for (const auto& field : file_.formats[format].fields) {
      ULogBasicType basic;
      const bool is_basic = FromString(field.type, &basic);
      const size_t nested = is_basic ? 0 : format_index_.at(field.type);
      const int64_t element = is_basic ? SizeOf(basic) : sizes_[nested];
      const int count = std::max(field.array_size, 1);
      if (is_basic && IsPadding(field.name)) {
        offset += element * count;
        continue;
      }
      Charge(pos, count);
      for (int i = 0; i < count; ++i) {
        const std::string name =
            prefix + field.name +
            (field.array_size > 1 ? "[" + std::to_string(i) + "]" : "");
        if (is_basic) {
          fields->push_back({name, basic, static_cast<int>(offset)});
        } else {
          Flatten(pos, nested, name + ".", offset, fields);
        }
        offset += element;
      }
    }
  }

  // The fields, message size and timestamp offset of a subscribed format,
  // made once per format.
  struct Layout {
    std::vector<ULogField> fields;
    int message_size = 0;
    int timestamp_offset = 0;
  };

  const Layout& LayoutOf(size_t pos, size_t format) {
    auto cached = layouts_.find(format);
    if (cached != layouts_.end()) return cached->second;
    const ULogFormat& f = file_.formats[format];
    bool has_timestamp = false;
    for (const auto& field : f.fields) {
      has_timestamp |= field.name == "timestamp" && field.type == "uint64_t" &&
                       field.array_size == 0;
    }
    if (!has_timestamp) {
      Fail(pos, "format '" + f.name +
                    "' has no top-level field 'uint64_t timestamp', which "
                    "every logged topic has");
    }
    sizes_.resize(file_.formats.size(), -1);
    std::vector<std::string> chain;
    int64_t size = FormatSize(pos, format, 0, &chain);
    Layout layout;
    Flatten(pos, format, "", 0, &layout.fields);
    // pyulog drops the trailing top-level padding; PX4 does not write it.
    for (auto field = f.fields.rbegin();
         field != f.fields.rend() && IsPadding(field->name); ++field) {
      ULogBasicType basic;
      const int64_t element = FromString(field->type, &basic)
                                  ? SizeOf(basic)
                                  : sizes_[format_index_.at(field->type)];
      size -= element * std::max(field->array_size, 1);
    }
    layout.message_size = static_cast<int>(size);
    for (const auto& field : layout.fields) {
      if (field.name == "timestamp") layout.timestamp_offset = field.offset;
    }
    return layouts_.emplace(format, std::move(layout)).first->second;
  }

  void Subscribe(size_t pos, std::string_view payload) {
    if (payload.size() < 4) {
      Fail(pos, "subscription message 'A' has " +
                    std::to_string(payload.size()) +
                    " bytes, fewer than 4 (multi id, msg id, a name)");
    }
    const int multi_id = static_cast<unsigned char>(payload[0]);
    const uint16_t msg_id = LoadUnsigned<uint16_t>(payload.data() + 1);
    const std::string name(payload.substr(3));
    auto format = format_index_.find(name);
    if (format == format_index_.end())
      Fail(pos, "subscription to the unknown format '" + name + "'");
    if (TopicOf(msg_id) != kNoTopic) {
      const ULogTopic& other = file_.topics[TopicOf(msg_id)];
      Fail(pos, "subscription of '" + name + "' with msg id " +
                    std::to_string(msg_id) + ", which '" + other.Label() +
                    "' holds (no 'R' message removed it)");
    }
    const auto key = std::make_pair(name, multi_id);
    auto existing = topic_index_.find(key);
    if (existing != topic_index_.end()) {
      // The same topic subscribed again after an 'R': its data continue.
      TopicState& state = state_[existing->second];
      if (state.msg_id >= 0) {
        Fail(pos, "'" + file_.topics[existing->second].Label() +
                      "' is subscribed twice (msg ids " +
                      std::to_string(state.msg_id) + " and " +
                      std::to_string(msg_id) + ")");
      }
      state.msg_id = msg_id;
      SetTopic(msg_id, existing->second);
      return;
    }
    const Layout& layout = LayoutOf(pos, format->second);
    Charge(pos, static_cast<int64_t>(layout.fields.size()));
    ULogTopic topic;
    topic.name = name;
    topic.multi_id = multi_id;
    topic.fields = layout.fields;
    topic.message_size = layout.message_size;
    TopicState state;
    state.timestamp_offset = layout.timestamp_offset;
    state.decode = options_.topics.empty() ||
                   std::find(options_.topics.begin(), options_.topics.end(),
                             name) != options_.topics.end();
    state.msg_id = msg_id;
    topic_index_.emplace(key, file_.topics.size());
    SetTopic(msg_id, file_.topics.size());
    file_.topics.push_back(std::move(topic));
    state_.push_back(std::move(state));
  }

  size_t TopicOf(uint16_t msg_id) const {
    return msg_id < topic_of_msg_id_.size() ? topic_of_msg_id_[msg_id]
                                            : kNoTopic;
  }
  void SetTopic(uint16_t msg_id, size_t topic) {
    if (msg_id >= topic_of_msg_id_.size())
      topic_of_msg_id_.resize(size_t{msg_id} + 1, kNoTopic);
    topic_of_msg_id_[msg_id] = topic;
  }

  void Data(size_t pos, std::string_view payload) {
    if (payload.size() < 2)
      Fail(pos, "data message 'D' is shorter than its 2-byte msg id");
    const uint16_t msg_id = LoadUnsigned<uint16_t>(payload.data());
    const size_t t = TopicOf(msg_id);
    if (t == kNoTopic) {
      Fail(pos, "data message for msg id " + std::to_string(msg_id) +
                    ", which no 'A' message subscribed");
    }
    ULogTopic& topic = file_.topics[t];
    TopicState& state = state_[t];
    if (payload.size() - 2 != static_cast<size_t>(topic.message_size)) {
      Fail(pos, "data message of '" + topic.Label() + "' has " +
                    std::to_string(payload.size() - 2) + " bytes, its format " +
                    std::to_string(topic.message_size));
    }
    const size_t start = pos + kMessageHeaderSize + 2;
    const uint64_t timestamp = LoadUnsigned<uint64_t>(
        bytes_.data() + start + static_cast<size_t>(state.timestamp_offset));
    topic.timestamps_us.push_back(timestamp);
    if (state.decode) state.starts.push_back(start);
    // pyulog's last_timestamp: the largest non-zero data timestamp.
    if (timestamp != 0 && timestamp > file_.last_timestamp_us)
      file_.last_timestamp_us = timestamp;
  }

  void Logged(uint8_t type, size_t pos, std::string_view payload) {
    const size_t fixed = type == 'L' ? 9 : 11;
    if (payload.size() < fixed) {
      Fail(pos, std::string("logged string message ") + TypeName(type) +
                    " has " + std::to_string(payload.size()) +
                    " bytes, fewer than " + std::to_string(fixed));
    }
    ULogMessage m;
    m.level = static_cast<unsigned char>(payload[0]);
    m.tagged = type == 'C';
    if (m.tagged) m.tag = LoadUnsigned<uint16_t>(payload.data() + 1);
    m.timestamp_us = LoadUnsigned<uint64_t>(payload.data() + fixed - 8);
    m.text = std::string(payload.substr(fixed));
    file_.messages.push_back(std::move(m));
  }

  // Every field of every decoded topic as one column, in blocks of rows whose
  // messages stay in the L1 cache while their fields are read.
  void Decode() {
    constexpr size_t kBlock = 128;
    const char* base = bytes_.data();
    for (size_t t = 0; t < file_.topics.size(); ++t) {
      ULogTopic& topic = file_.topics[t];
      const TopicState& state = state_[t];
      if (!state.decode) continue;
      const size_t n = state.starts.size();
      topic.values.resize(topic.fields.size());
      for (auto& column : topic.values) column.resize(n);
      for (size_t b = 0; b < n; b += kBlock) {
        const size_t count = std::min(kBlock, n - b);
        for (size_t f = 0; f < topic.fields.size(); ++f) {
          DecodeRows(topic.fields[f].type, base, state.starts.data() + b, count,
                     static_cast<size_t>(topic.fields[f].offset),
                     topic.values[f].data() + b);
        }
      }
    }
  }

  std::string_view bytes_;
  const ULogReadOptions& options_;
  ULogFile file_;
  std::vector<uint64_t> appended_;
  bool in_data_ = false;  // after the first 'A', 'D', 'L' or 'C'
  std::unordered_map<std::string, size_t> format_index_;
  std::vector<size_t> format_pos_;
  std::vector<int64_t> sizes_;
  std::unordered_map<size_t, Layout> layouts_;
  int64_t budget_ = 0;
  std::unordered_map<std::string, size_t> info_index_, parameter_index_,
      multi_index_;
  std::map<std::pair<std::string, int>, size_t> topic_index_;
  std::vector<TopicState> state_;
  // The topic of each msg id, as long as the largest msg id subscribed (PX4
  // numbers them from 0).
  std::vector<size_t> topic_of_msg_id_;
  std::map<uint8_t, std::pair<size_t, size_t>> unknown_types_;
};

}  // namespace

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

std::string FormatULogInfo(const ULogFile& file, bool verbose) {
  std::string out;
  const double start = static_cast<double>(file.start_timestamp_us);
  const double duration =
      static_cast<double>(file.last_timestamp_us - file.start_timestamp_us);
  out += "Logging start time: " + Clock(start / 1e6) +
         ", duration: " + Clock(duration / 1e6) + "\n";
  if (file.dropouts.empty()) {
    out += "No Dropouts\n";
  } else {
    int64_t total = 0, largest = 0;
    for (const auto& d : file.dropouts) {
      total += d.duration_ms;
      largest = std::max<int64_t>(largest, d.duration_ms);
    }
    const double count = static_cast<double>(file.dropouts.size());
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "Dropouts: count: %zu, total duration: %.1f s, max: %lld ms, "
                  "mean: %lld ms\n",
                  file.dropouts.size(), static_cast<double>(total) / 1000.0,
                  static_cast<long long>(largest),
                  static_cast<long long>(static_cast<double>(total) / count));
    out += buffer;
  }
  // pyulog's get_version_info_str: ver_sw_release 0xMMmmpptt, printed when
  // the type byte tt marks a release (>= 64: alpha, 128: beta, 192: RC, 255).
  if (const ULogValue* release = file.FindInfo("ver_sw_release")) {
    ULogBasicType basic;
    if (FromString(release->type, &basic) && basic != ULogBasicType::kFloat &&
        basic != ULogBasicType::kDouble && !std::isnan(release->Number())) {
      const int64_t v = static_cast<int64_t>(release->Number());
      const int64_t type = v & 0xff;
      if (type >= 64) {
        const char* suffix = type < 128   ? " (alpha)"
                             : type < 192 ? " (beta)"
                             : type < 255 ? " (RC)"
                                          : "";
        out += "SW Version: v" + std::to_string((v >> 24) & 0xff) + "." +
               std::to_string((v >> 16) & 0xff) + "." +
               std::to_string((v >> 8) & 0xff) + suffix + "\n";
      }
    }
  }
  out += "Info Messages:\n";
  std::vector<const ULogInfo*> info;
  for (const auto& i : file.info) info.push_back(&i);
  std::sort(info.begin(), info.end(), [](const ULogInfo* a, const ULogInfo* b) {
    return a->key < b->key;
  });
  for (const ULogInfo* i : info) {
    if (!verbose && StartsWith(i->key, "perf_")) continue;
    out += " " + i->key + ": " + PythonValue(i->value, false) + "\n";
  }
  if (!file.multi_info.empty()) {
    std::vector<const ULogMultiInfo*> multi;
    for (const auto& m : file.multi_info) multi.push_back(&m);
    std::sort(multi.begin(), multi.end(),
              [](const ULogMultiInfo* a, const ULogMultiInfo* b) {
                return a->key < b->key;
              });
    if (verbose) {
      out += "Info Multiple Messages:\n";
      for (const ULogMultiInfo* m : multi) {
        std::string lists;
        for (const auto& entry : m->entries) {
          std::string list;
          for (const auto& v : entry)
            list += (list.empty() ? "" : ", ") + PythonValue(v, true);
          lists += (lists.empty() ? "[" : ", [") + list + "]";
        }
        out += " " + m->key + ": [" + lists + "]\n";
      }
    } else {
      std::string counts;
      for (const ULogMultiInfo* m : multi) {
        counts += (counts.empty() ? "[" : ", [") + m->key + ": " +
                  std::to_string(m->entries.size()) + "]";
      }
      out += "Info Multiple Messages: " + counts + "\n";
    }
  }
  // Python's "{:<41} {:7}, {:10}" and " {:<40} {:7d} {:10d}".
  out += "\n" + PadRight("Name (multi id, message size in bytes)", 41) + " " +
         PadLeft("number of data points", 7) + ", " +
         PadLeft("total bytes", 10) + "\n";
  // pyulog sorts by name + str(multi_id), stably over its data list, which
  // holds the topics with data in reverse order of subscription.
  std::vector<const ULogTopic*> topics;
  for (auto t = file.topics.rbegin(); t != file.topics.rend(); ++t) {
    if (t->points() > 0) topics.push_back(&*t);
  }
  std::stable_sort(topics.begin(), topics.end(),
                   [](const ULogTopic* a, const ULogTopic* b) {
                     return a->name + std::to_string(a->multi_id) <
                            b->name + std::to_string(b->multi_id);
                   });
  for (const ULogTopic* t : topics) {
    const std::string name = t->name + " (" + std::to_string(t->multi_id) +
                             ", " + std::to_string(t->message_size) + ")";
    const uint64_t points = t->points();
    out +=
        " " + PadRight(name, 40) + " " + PadLeft(std::to_string(points), 7) +
        " " +
        PadLeft(std::to_string(points * static_cast<uint64_t>(t->message_size)),
                10) +
        "\n";
  }
  return out;
}

std::string FormatULogMessages(const ULogFile& file) {
  std::string out;
  for (const auto& m : file.messages) {
    out += Clock(static_cast<double>(m.timestamp_us) / 1e6) + " " +
           ULogLevelName(m.level);
    if (m.tagged) out += " [tag " + std::to_string(m.tag) + "]";
    out += ": " + m.text + "\n";
  }
  return out;
}

namespace {

// One channel asked of FlightLogFromULog.
struct ChannelSource {
  std::string label;  // the FlightLog column
  const ULogTopic* topic = nullptr;
  int field = -1;          // a field of the topic, or -1 for an Euler angle
  int euler = -1;          // 0 phi, 1 theta, 2 psi
  std::array<int, 4> q{};  // the fields q[0] .. q[3] (w, x, y, z)
};

std::string Rate(const ULogTopic& topic) {
  const size_t n = topic.points();
  const double span = n < 2 ? 0.0
                            : static_cast<double>(topic.timestamps_us.back() -
                                                  topic.timestamps_us.front()) *
                                  1e-6;
  const double hz = span > 0 ? static_cast<double>(n - 1) / span : 0.0;
  return topic.Label() + " (" + FormatNumber("%.1f", hz) + " Hz, " +
         std::to_string(n) + " samples)";
}

ChannelSource Resolve(const ULogFile& file, const std::string& channel) {
  auto fail = [&](const std::string& what) {
    throw InputError(file.path, 0, 0, "channel '" + channel + "': " + what);
  };
  const size_t dot = channel.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == channel.size())
    fail("not \"topic.field\" or \"topic@N.field\"");
  std::string name = channel.substr(0, dot);
  const std::string field = channel.substr(dot + 1);
  int multi_id = 0;
  const size_t at = name.find('@');
  if (at != std::string::npos) {
    const std::string digits = name.substr(at + 1);
    int n = 0;
    const auto r =
        std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || r.ec != std::errc() ||
        r.ptr != digits.data() + digits.size() || n < 0 || n > 255)
      fail("the multi id after '@' is not 0 .. 255");
    multi_id = n;
    name = name.substr(0, at);
  }
  ChannelSource source;
  source.topic = file.FindTopic(name, multi_id);
  if (source.topic == nullptr) {
    std::string labels;
    for (const auto& t : file.topics) {
      if (t.points() == 0) continue;
      if (labels.size() > 600) {
        labels += ", ...";
        break;
      }
      labels += (labels.empty() ? "" : ", ") + t.Label();
    }
    fail("the log has no topic " + name +
         (multi_id ? " with multi id " + std::to_string(multi_id) : "") +
         " (topics with data: " + labels + ")");
  }
  const ULogTopic& topic = *source.topic;
  source.label = topic.Label() + "." + field;
  if (topic.points() == 0) fail("topic " + topic.Label() + " has no data");
  if (topic.values.empty()) {
    fail("topic " + topic.Label() +
         " was not decoded (it is not in ULogReadOptions::topics)");
  }
  source.field = topic.Find(field);
  if (source.field >= 0) return source;
  static const char* kAngles[] = {"phi", "theta", "psi"};
  for (int a = 0; a < 3; ++a) {
    if (field != kAngles[a]) continue;
    for (int k = 0; k < 4; ++k) {
      source.q[static_cast<size_t>(k)] =
          topic.Find("q[" + std::to_string(k) + "]");
      if (source.q[static_cast<size_t>(k)] < 0) {
        fail("topic " + topic.Label() + " has no field " + field +
             " and no quaternion q[0..3] to derive it from");
      }
    }
    source.euler = a;
    return source;
  }
  std::string fields;
  for (const auto& f : topic.fields) {
    if (fields.size() > 400) {
      fields += ", ...";
      break;
    }
    fields += (fields.empty() ? "" : ", ") + f.name;
  }
  fail("topic " + topic.Label() + " has no field " + field +
       " (fields: " + fields + ")");
  return source;
}

// phi, theta or psi of the PX4 quaternion (w, x, y, z); NaN when it is zero
// or not finite.
double EulerAngle(double w, double x, double y, double z, int angle) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(norm > 1e-6) || !std::isfinite(norm))
    return std::numeric_limits<double>::quiet_NaN();
  return EulerFromQuaternion(q.normalized())[angle];
}

}  // namespace

bool ULogChannelOptions::Check(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (channels.empty()) return fail("no channels asked");
  if (!std::isfinite(resample_hz) || resample_hz < 0)
    return fail("resample_hz must be 0 (off) or a positive rate");
  if (resample_hz > 1e6)
    return fail("resample_hz over 1 MHz (the ULog clock counts microseconds)");
  return true;
}

ULogChannels FlightLogFromULog(const ULogFile& file,
                               const ULogChannelOptions& options) {
  std::string why;
  if (!options.Check(&why))
    throw InputError(file.path, 0, 0, "ULog channels: " + why);
  std::vector<ChannelSource> sources;
  for (const auto& c : options.channels) {
    sources.push_back(Resolve(file, c));
    for (size_t i = 0; i + 1 < sources.size(); ++i) {
      if (sources[i].label == sources.back().label) {
        throw InputError(
            file.path, 0, 0,
            "channel '" + sources.back().label + "' is asked twice");
      }
    }
  }
  // The clocks: topics in order of first use.
  std::vector<const ULogTopic*> clocks;
  for (const auto& s : sources) {
    if (std::find(clocks.begin(), clocks.end(), s.topic) == clocks.end())
      clocks.push_back(s.topic);
  }
  const bool resample = options.resample_hz > 0;
  bool shared = true;
  for (const ULogTopic* t : clocks)
    shared &= t->timestamps_us == clocks.front()->timestamps_us;
  if (!shared && !resample) {
    std::string rates;
    for (const ULogTopic* t : clocks)
      rates += (rates.empty() ? "" : ", ") + Rate(*t);
    throw InputError(file.path, 0, 0,
                     "channels from topics with different clocks: " + rates +
                         "; set resample_hz > 0 to interpolate them onto one "
                         "uniform grid");
  }
  ULogChannels out;
  FlightLog& log = out.log;
  log.path = file.path;
  log.columns.push_back("time_s");
  for (const auto& s : sources) log.columns.push_back(s.label);
  log.data.resize(log.columns.size());
  if (!resample) {
    const std::vector<uint64_t>& stamps = clocks.front()->timestamps_us;
    const size_t n = stamps.size();
    out.start_timestamp_us = stamps.front();
    log.data[0].resize(n);
    for (size_t k = 0; k < n; ++k) {
      log.data[0][k] = (static_cast<double>(stamps[k]) -
                        static_cast<double>(out.start_timestamp_us)) *
                       1e-6;
    }
    for (size_t c = 0; c < sources.size(); ++c) {
      const ChannelSource& s = sources[c];
      const auto& v = s.topic->values;
      std::vector<double>& column = log.data[c + 1];
      if (s.field >= 0) {
        column = v[static_cast<size_t>(s.field)];
        continue;
      }
      column.resize(n);
      for (size_t k = 0; k < n; ++k) {
        column[k] = EulerAngle(v[static_cast<size_t>(s.q[0])][k],
                               v[static_cast<size_t>(s.q[1])][k],
                               v[static_cast<size_t>(s.q[2])][k],
                               v[static_cast<size_t>(s.q[3])][k], s.euler);
      }
    }
  } else {
    double begin = -std::numeric_limits<double>::infinity();
    double end = std::numeric_limits<double>::infinity();
    for (const ULogTopic* t : clocks) {
      const auto& ts = t->timestamps_us;
      if (ts.size() < 2) {
        throw InputError(
            file.path, 0, 0,
            "topic " + t->Label() + " has one sample; interpolation needs two");
      }
      for (size_t k = 1; k < ts.size(); ++k) {
        if (ts[k] <= ts[k - 1]) {
          throw InputError(file.path, 0, 0,
                           "topic " + t->Label() +
                               ": timestamps do not increase at sample " +
                               std::to_string(k + 1) + " (" +
                               std::to_string(ts[k - 1]) + " us, then " +
                               std::to_string(ts[k]) +
                               " us), so it cannot be interpolated");
        }
      }
      begin = std::max(begin, static_cast<double>(ts.front()));
      end = std::min(end, static_cast<double>(ts.back()));
    }
    std::string rates;
    for (const ULogTopic* t : clocks)
      rates += (rates.empty() ? "" : ", ") + Rate(*t);
    if (!(end > begin)) {
      throw InputError(file.path, 0, 0,
                       "the topics do not overlap in time: " + rates);
    }
    const double step_us = 1e6 / options.resample_hz;
    const double steps = std::floor((end - begin) / step_us + 1e-9);
    // 10^7 samples: 80 MB per channel, 2.7 h at 1 kHz.
    if (steps + 1 > 1e7) {
      throw InputError(
          file.path, 0, 0,
          "resampling at " + FormatNumber("%g", options.resample_hz) +
              " Hz over " + FormatNumber("%.1f", (end - begin) * 1e-6) +
              " s gives " + FormatNumber("%.0f", steps + 1) +
              " samples, over the limit of 10^7; choose a lower rate");
    }
    const size_t n = static_cast<size_t>(steps) + 1;
    out.start_timestamp_us = static_cast<uint64_t>(begin);
    log.data[0].resize(n);
    for (size_t k = 0; k < n; ++k)
      log.data[0][k] = static_cast<double>(k) * step_us * 1e-6;
    // Per clock: the sample before each grid time and the weight of the one
    // after it.
    for (const ULogTopic* t : clocks) {
      const auto& ts = t->timestamps_us;
      std::vector<size_t> index(n);
      std::vector<double> weight(n);
      size_t j = 0;
      for (size_t k = 0; k < n; ++k) {
        const double time = begin + static_cast<double>(k) * step_us;
        while (j + 2 < ts.size() && static_cast<double>(ts[j + 1]) <= time) ++j;
        const double t0 = static_cast<double>(ts[j]);
        const double t1 = static_cast<double>(ts[j + 1]);
        index[k] = j;
        weight[k] = std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
      }
      for (size_t c = 0; c < sources.size(); ++c) {
        const ChannelSource& s = sources[c];
        if (s.topic != t) continue;
        const auto& v = s.topic->values;
        std::vector<double>& column = log.data[c + 1];
        column.resize(n);
        if (s.field >= 0) {
          const auto& x = v[static_cast<size_t>(s.field)];
          for (size_t k = 0; k < n; ++k) {
            column[k] =
                x[index[k]] + weight[k] * (x[index[k] + 1] - x[index[k]]);
          }
          continue;
        }
        // The quaternion interpolated (q and -q are one attitude: the later
        // one is taken with the sign nearer the earlier), then its angles.
        for (size_t k = 0; k < n; ++k) {
          const size_t a = index[k];
          double qa[4], qb[4], dot = 0;
          for (size_t i = 0; i < 4; ++i) {
            qa[i] = v[static_cast<size_t>(s.q[i])][a];
            qb[i] = v[static_cast<size_t>(s.q[i])][a + 1];
            dot += qa[i] * qb[i];
          }
          const double sign = dot < 0 ? -1.0 : 1.0;
          double q[4];
          for (size_t i = 0; i < 4; ++i)
            q[i] = qa[i] + weight[k] * (sign * qb[i] - qa[i]);
          column[k] = EulerAngle(q[0], q[1], q[2], q[3], s.euler);
        }
      }
    }
    out.notes.push_back("resampled to " +
                        FormatNumber("%g", options.resample_hz) +
                        " Hz by linear interpolation over the span common to " +
                        rates + ": " + std::to_string(n) + " samples");
  }
  log.line_of_row.resize(log.data[0].size());
  std::iota(log.line_of_row.begin(), log.line_of_row.end(), 1);
  for (const auto& d : file.dropouts) {
    const double t = (static_cast<double>(d.timestamp_us) -
                      static_cast<double>(out.start_timestamp_us)) *
                     1e-6;
    out.notes.push_back("time_s = " + FormatNumber("%.3f", t) +
                        ": the logger lost " + std::to_string(d.duration_ms) +
                        " ms of data (dropout)");
  }
  return out;
}

}  // namespace flightid::io
