// The texts of a ULog file as pyulog prints them (flightid/io/ulog.h;
// pyulog's ulog_info and ulog_messages, github.com/PX4/pyulog): Python's str
// and repr of its info values, the clock "h:mm:ss", the summary of info,
// multi-info and topics, and the logged messages.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flightid/io/internal/ulog_parser.h"
#include "flightid/io/ulog.h"

namespace flightid::io {

using internal::LoadAsDouble;
using internal::LoadUnsigned;
using internal::StartsWith;

namespace {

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

}  // namespace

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

}  // namespace flightid::io
