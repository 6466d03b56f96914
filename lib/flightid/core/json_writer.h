// A small streaming JSON writer (RFC 8259) for machine-readable outputs.
// Numbers are written as the shortest text that reads back to the same double
// (FormatRoundTrip), so a file read again gives the values it was written
// from; non-finite numbers are written as null, since JSON has no NaN or
// infinity.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace flightid {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& String(const std::string& value);
  JsonWriter& Number(double value);
  JsonWriter& Int(long long value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();
  // Key + value shorthands.
  JsonWriter& Field(const std::string& key, const std::string& value) {
    return Key(key).String(value);
  }
  JsonWriter& Field(const std::string& key, const char* value) {
    return Key(key).String(value);
  }
  JsonWriter& Field(const std::string& key, double value) {
    return Key(key).Number(value);
  }
  JsonWriter& Field(const std::string& key, int value) {
    return Key(key).Int(value);
  }
  JsonWriter& Field(const std::string& key, bool value) {
    return Key(key).Bool(value);
  }
  std::string str() const { return out_.str() + "\n"; }

  static std::string Escape(const std::string& s);

 private:
  void Separate();
  std::ostringstream out_;
  std::vector<bool> first_;  // per open container: no element yet
  bool after_key_ = false;
};

}  // namespace flightid
