// Hand-built PX4 ULog files for the reader's tests (ulog_test.cc,
// ulog_malformed_test.cc): little-endian fields, a Builder that writes a log
// message by message as the format describes it (lib/flightid/io/ulog.h), the
// InputError of parsing bytes, and a topic "att" with its samples.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "flightid/core/error.h"
#include "flightid/io/ulog.h"
#include "test_util.h"

namespace flightid::io::ulog_test {

using testing::MessageOf;

// Little-endian bytes, independent of the host.
template <typename U>
inline std::string Le(U v) {
  std::string s;
  for (size_t i = 0; i < sizeof(U); ++i)
    s += static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff);
  return s;
}
inline std::string U8(unsigned v) {
  return Le<uint8_t>(static_cast<uint8_t>(v));
}
inline std::string U16(unsigned v) {
  return Le<uint16_t>(static_cast<uint16_t>(v));
}
inline std::string U32(uint32_t v) { return Le<uint32_t>(v); }
inline std::string U64(uint64_t v) { return Le<uint64_t>(v); }
inline std::string F32(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return Le<uint32_t>(bits);
}
inline std::string F64(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  return Le<uint64_t>(bits);
}

// A ULog file written message by message as the format describes it (ulog.h).
class Builder {
 public:
  explicit Builder(uint64_t start_us = 1000000) {
    bytes_ = std::string("ULog\x01\x12\x35", 7) + U8(1) + U64(start_us);
  }
  Builder& Message(char type, const std::string& payload) {
    bytes_ += U16(static_cast<unsigned>(payload.size())) + type + payload;
    return *this;
  }
  Builder& Flags(unsigned incompat0, uint64_t o0, uint64_t o1 = 0) {
    return Message('B', std::string(8, '\0') + U8(incompat0) +
                            std::string(7, '\0') + U64(o0) + U64(o1) + U64(0));
  }
  Builder& Format(const std::string& text) { return Message('F', text); }
  static std::string KeyValue(const std::string& type_key,
                              const std::string& value) {
    return U8(static_cast<unsigned>(type_key.size())) + type_key + value;
  }
  Builder& Info(const std::string& type_key, const std::string& value) {
    return Message('I', KeyValue(type_key, value));
  }
  Builder& MultiInfo(bool continued,
                     const std::string& type_key,
                     const std::string& value) {
    return Message('M', U8(continued) + KeyValue(type_key, value));
  }
  Builder& Parameter(const std::string& type_key, const std::string& value) {
    return Message('P', KeyValue(type_key, value));
  }
  Builder& Subscribe(unsigned multi_id, unsigned msg_id, const std::string& n) {
    return Message('A', U8(multi_id) + U16(msg_id) + n);
  }
  Builder& Data(unsigned msg_id, const std::string& fields) {
    return Message('D', U16(msg_id) + fields);
  }
  Builder& Log(char level, uint64_t t, const std::string& text) {
    return Message('L', std::string(1, level) + U64(t) + text);
  }
  Builder& Raw(const std::string& bytes) {
    bytes_ += bytes;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }
  size_t size() const { return bytes_.size(); }

 private:
  std::string bytes_;
};

inline std::string ErrorOf(const std::string& bytes,
                           const ULogReadOptions& options = {}) {
  return MessageOf<InputError>([&] { ParseULog(bytes, "log.ulg", options); });
}

// A topic "att" (uint64 timestamp, float[4] q, float rate) at msg id 1.
inline Builder AttitudeLog() {
  Builder b;
  b.Format("att:uint64_t timestamp;float[4] q;float rate;")
      .Subscribe(0, 1, "att");
  return b;
}
inline std::string Attitude(
    uint64_t t, float w, float x, float y, float z, float r) {
  return U64(t) + F32(w) + F32(x) + F32(y) + F32(z) + F32(r);
}

}  // namespace flightid::io::ulog_test
