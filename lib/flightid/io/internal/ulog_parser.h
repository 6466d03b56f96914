// Internal to the io layer: the ULog reader of flightid/io/ulog.h ("ULog
// File Format", PX4 User Guide; pyulog, github.com/PX4/pyulog, the reference
// reader) as its parts share it: the format's constants, the little-endian
// loads, and the parser, whose message stream (header, messages, data records,
// decoding into columns) is in ulog_parser.cc and whose formats and
// subscriptions (format definitions, nested sizes, flattened fields, topics)
// are in ulog_formats.cc.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "flightid/io/ulog.h"

namespace flightid::io::internal {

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

inline bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// "float[4]" -> ("float", 4); "float" -> ("float", 0). False on a malformed
// array size (not 1 .. 65535).
bool SplitArrayType(std::string_view type,
                    std::string_view* base,
                    int* array_size);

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

  ULogFile Parse();

 private:
  // The message stream (ulog_parser.cc).
  [[noreturn]] void Fail(size_t offset, const std::string& what) const;
  void Cut(size_t pos,
           const std::string& what,
           size_t size,
           size_t left,
           size_t section_end);
  void Header();
  void Message(uint8_t type, size_t pos, std::string_view payload);
  void FlagBits(size_t pos, std::string_view payload);
  void Value(size_t pos,
             const std::string& what,
             std::string_view payload,
             std::string* key,
             ULogValue* value);
  void MultiInfo(size_t pos, std::string_view payload);
  // Data and Decode are inlined where they are called (once each, in
  // ulog_parser.cc), as they were when the parser was local to one file:
  // Data runs for every message.
  [[gnu::always_inline]] inline void Data(size_t pos, std::string_view payload);
  void Logged(uint8_t type, size_t pos, std::string_view payload);
  [[gnu::always_inline]] inline void Decode();

  // Formats and subscriptions (ulog_formats.cc).
  void Format(size_t pos, std::string_view payload);
  int64_t FormatSize(size_t pos,
                     size_t format,
                     int depth,
                     std::vector<std::string>* chain);
  void Charge(size_t pos, int64_t units);
  void Flatten(size_t pos,
               size_t format,
               const std::string& prefix,
               int64_t offset,
               std::vector<ULogField>* fields);

  // The fields, message size and timestamp offset of a subscribed format,
  // made once per format.
  struct Layout {
    std::vector<ULogField> fields;
    int message_size = 0;
    int timestamp_offset = 0;
  };

  const Layout& LayoutOf(size_t pos, size_t format);
  void Subscribe(size_t pos, std::string_view payload);

  size_t TopicOf(uint16_t msg_id) const {
    return msg_id < topic_of_msg_id_.size() ? topic_of_msg_id_[msg_id]
                                            : kNoTopic;
  }
  void SetTopic(uint16_t msg_id, size_t topic) {
    if (msg_id >= topic_of_msg_id_.size())
      topic_of_msg_id_.resize(size_t{msg_id} + 1, kNoTopic);
    topic_of_msg_id_[msg_id] = topic;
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

}  // namespace flightid::io::internal
