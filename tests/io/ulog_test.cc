// The PX4 ULog reader (lib/flightid/io/ulog.h).
//   - Real logs: the info and logged-message text of the reference reader
//     (pyulog) for the logs in ../shared/real-logs/px4-ulog, byte for byte
//     (skipped with a message when ../shared is absent, as in users' clones).
//   - Hand-built logs: every message type, nested and array fields, appended
//     data, multi-instance topics, dropouts, the pyulog value printing, and
//     every malformed case with its one InputError.
//   - Channels for identification: clocks, resampling, Euler angles of known
//     quaternions.
#include "flightid/io/ulog.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

using testing::MessageOf;

// Little-endian bytes, independent of the host.
template <typename U>
std::string Le(U v) {
  std::string s;
  for (size_t i = 0; i < sizeof(U); ++i)
    s += static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff);
  return s;
}
std::string U8(unsigned v) { return Le<uint8_t>(static_cast<uint8_t>(v)); }
std::string U16(unsigned v) { return Le<uint16_t>(static_cast<uint16_t>(v)); }
std::string U32(uint32_t v) { return Le<uint32_t>(v); }
std::string U64(uint64_t v) { return Le<uint64_t>(v); }
std::string F32(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return Le<uint32_t>(bits);
}
std::string F64(double d) {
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

std::string ErrorOf(const std::string& bytes,
                    const ULogReadOptions& options = {}) {
  return MessageOf<InputError>([&] { ParseULog(bytes, "log.ulg", options); });
}

// A topic "att" (uint64 timestamp, float[4] q, float rate) at msg id 1.
Builder AttitudeLog() {
  Builder b;
  b.Format("att:uint64_t timestamp;float[4] q;float rate;")
      .Subscribe(0, 1, "att");
  return b;
}
std::string Attitude(uint64_t t, float w, float x, float y, float z, float r) {
  return U64(t) + F32(w) + F32(x) + F32(y) + F32(z) + F32(r);
}

// ---------------------------------------------------------------------------
// Real logs against the reference reader's output.

std::string SharedLog(const std::string& name) {
  return testing::SharedPath("real-logs/px4-ulog/" + name);
}

#define SKIP_WITHOUT_SHARED(file)                                             \
  if (!std::filesystem::exists(SharedLog(file))) {                            \
    GTEST_SKIP() << "../shared/real-logs/px4-ulog/" file                      \
                    " is absent (it is not part of a user's clone); the "     \
                    "reference tests against pyulog run on developer and CI " \
                    "machines";                                               \
  }

// The expected texts are the shared files pyulog wrote (README.md there):
// `ulog_info -v` and `ulog_messages` of each log.
TEST(ULogReference, SampleInfoAndMessages) {
  SKIP_WITHOUT_SHARED("sample.ulg");
  const ULogFile f = ReadULog(SharedLog("sample.ulg"));
  EXPECT_EQ(FormatULogInfo(f), testing::ReadFile(SharedLog("sample_info.txt")));
  EXPECT_EQ(FormatULogMessages(f),
            testing::ReadFile(SharedLog("sample_messages.txt")));
  EXPECT_TRUE(f.notes.empty()) << f.notes.front();
}

TEST(ULogReference, AppendedDataInfoAndMessages) {
  SKIP_WITHOUT_SHARED("sample_appended_multiple.ulg");
  const ULogFile f = ReadULog(SharedLog("sample_appended_multiple.ulg"));
  EXPECT_EQ(FormatULogInfo(f),
            testing::ReadFile(SharedLog("sample_appended_multiple_info.txt")));
  EXPECT_EQ(
      FormatULogMessages(f),
      testing::ReadFile(SharedLog("sample_appended_multiple_messages.txt")));
  // The three hardfault dumps are the appended data (incompat flag bit 0).
  EXPECT_EQ(f.incompat_flags[0], 1);
  ASSERT_EQ(f.appended_offsets.size(), 3u);
  // One multi-info key, hardfault_plain, with one entry per appended dump.
  ASSERT_EQ(f.multi_info.size(), 1u);
  EXPECT_EQ(f.multi_info[0].entries.size(), 3u);
}

TEST(ULogReference, SmallLogMessages) {
  SKIP_WITHOUT_SHARED("sample_log_small.ulg");
  const ULogFile f = ReadULog(SharedLog("sample_log_small.ulg"));
  EXPECT_EQ(FormatULogMessages(f),
            testing::ReadFile(SharedLog("sample_log_small_messages.txt")));
  EXPECT_GT(f.sync_messages, 0);
}

// The sample's attitude as channels: the sample counts are those of
// sample_info.txt (vehicle_attitude 6461, sensor_combined 17070 points).
TEST(ULogReference, SampleChannels) {
  SKIP_WITHOUT_SHARED("sample.ulg");
  const ULogFile f = ReadULog(SharedLog("sample.ulg"));
  ULogChannelOptions options;
  options.channels = {"vehicle_attitude.phi", "vehicle_attitude.theta",
                      "vehicle_attitude.psi", "vehicle_attitude.rollspeed"};
  const ULogChannels c = FlightLogFromULog(f, options);
  ASSERT_EQ(c.log.rows(), 6461u);
  EXPECT_EQ(c.log.data[0][0], 0.0);
  for (size_t k = 0; k < c.log.rows(); ++k) {
    ASSERT_LE(std::abs(c.log.data[1][k]), M_PI);
    ASSERT_LE(std::abs(c.log.data[2][k]), M_PI / 2);
  }
  // Four dropouts in sample_info.txt.
  EXPECT_EQ(c.notes.size(), 4u);
  options.channels.push_back("sensor_combined.gyro_rad[0]");
  const std::string why =
      MessageOf<InputError>([&] { FlightLogFromULog(f, options); });
  EXPECT_NE(why.find("different clocks: vehicle_attitude ("), std::string::npos)
      << why;
  EXPECT_NE(why.find("6461 samples), sensor_combined ("), std::string::npos);
  EXPECT_NE(why.find("17070 samples); set resample_hz"), std::string::npos);
  options.resample_hz = 100;
  const ULogChannels r = FlightLogFromULog(f, options);
  EXPECT_EQ(r.log.columns.back(), "sensor_combined.gyro_rad[0]");
  // About 68 s at 100 Hz (the duration in sample_info.txt is 0:01:08).
  EXPECT_GT(r.log.rows(), 6000u);
  EXPECT_LT(r.log.rows(), 6900u);
}

// PX4's own Euler angles: the attitude setpoint carries roll_body, pitch_body,
// yaw_body and the quaternion q_d that PX4 made from them (Quatf(Eulerf(roll,
// pitch, yaw)), 3-2-1). With q_d read as q, the derived angles must agree.
TEST(ULogReference, SampleSetpointEulerAnglesAgreeWithPx4) {
  SKIP_WITHOUT_SHARED("sample.ulg");
  ULogFile f = ReadULog(SharedLog("sample.ulg"));
  ULogTopic* setpoint = nullptr;
  for (auto& t : f.topics) {
    if (t.name == "vehicle_attitude_setpoint") setpoint = &t;
  }
  ASSERT_NE(setpoint, nullptr);
  for (auto& field : setpoint->fields) {
    if (field.name.rfind("q_d[", 0) == 0) field.name.replace(0, 3, "q");
  }
  ULogChannelOptions options;
  options.channels = {"vehicle_attitude_setpoint.phi",
                      "vehicle_attitude_setpoint.theta",
                      "vehicle_attitude_setpoint.psi",
                      "vehicle_attitude_setpoint.roll_body",
                      "vehicle_attitude_setpoint.pitch_body",
                      "vehicle_attitude_setpoint.yaw_body",
                      "vehicle_attitude_setpoint.q_d_valid"};
  const ULogChannels c = FlightLogFromULog(f, options);
  size_t compared = 0;
  double worst = 0;
  for (size_t k = 0; k < c.log.rows(); ++k) {
    if (c.log.data[7][k] == 0) continue;
    ++compared;
    for (int a = 0; a < 3; ++a) {
      // Angles as the shortest difference on the circle (yaw wraps at pi).
      const double d =
          std::remainder(c.log.data[static_cast<size_t>(1 + a)][k] -
                             c.log.data[static_cast<size_t>(4 + a)][k],
                         2 * M_PI);
      worst = std::max(worst, std::abs(d));
    }
  }
  ASSERT_GT(compared, 1000u);
  // q_d and the angles are logged as floats (2^-24 relative): 1e-6 rad; the
  // 3272 setpoints of the sample agree to 3.9e-8.
  EXPECT_LT(worst, 1e-6) << compared << " samples compared";
}

// ---------------------------------------------------------------------------
// Hand-built logs: what each message type gives.

TEST(ULog, EveryMessageType) {
  Builder b(5000000);
  b.Flags(0, 0)
      .Format("pos:uint64_t timestamp;float lat;uint8_t[4] _padding0;")
      .Format(
          "trip:uint64_t timestamp;pos current;pos[2] next;float[1] one;"
          "uint8_t n;char[3] tag;uint8_t[4] _padding0;")
      .Info("char[3] ver_hw", "FMU")
      .Info("int32_t answer", U32(static_cast<uint32_t>(-42)))
      .MultiInfo(false, "char[2] dump", "ab")
      .MultiInfo(true, "char[2] dump", "cd")
      .MultiInfo(false, "char[1] dump", "e")
      .Parameter("float MC_ROLL_P", F32(6.5f))
      .Parameter("int32_t SYS_AUTOSTART", U32(4001))
      .Message('Q', U8(3) + Builder::KeyValue("float MC_ROLL_P", F32(7.0f)))
      .Subscribe(0, 7, "trip");
  const std::string pos1 = U64(11) + F32(1.5f) + std::string(4, '\0');
  const std::string pos2 = U64(12) + F32(2.5f) + std::string(4, '\0');
  const std::string pos3 = U64(13) + F32(3.5f) + std::string(4, '\0');
  b.Data(7, U64(6000000) + pos1 + pos2 + pos3 + F32(0.25f) + U8(200) +
                std::string("ok\0", 3));
  b.Log('6', 6100000, "[commander] armed")
      .Message('C', std::string(1, '4') + U16(3) + U64(6200000) + "tagged")
      .Message('S', "\x2f\x73\x13\x20\x25\x0c\xbb\x12")
      .Message('O', U16(40))
      .Message('X', "future")
      .Parameter("float MC_ROLL_P", F32(8.0f))
      .Data(7, U64(7000000) + pos1 + pos2 + pos3 + F32(-1) + U8(1) + "no!")
      .Message('R', U16(7));
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  EXPECT_EQ(f.version, 1);
  EXPECT_EQ(f.start_timestamp_us, 5000000u);
  EXPECT_EQ(f.last_timestamp_us, 7000000u);
  ASSERT_EQ(f.formats.size(), 2u);
  EXPECT_EQ(f.formats[1].fields[2].type, "pos");
  EXPECT_EQ(f.formats[1].fields[2].array_size, 2);
  ASSERT_EQ(f.topics.size(), 1u);
  const ULogTopic& t = f.topics[0];
  // trip: timestamp 8, three pos of 16 (padding inside), one 4, n 1, tag 3,
  // trailing padding 4 dropped: 8 + 48 + 4 + 1 + 3 = 64.
  EXPECT_EQ(t.message_size, 64);
  std::vector<std::string> names;
  std::vector<int> offsets;
  for (const auto& field : t.fields) {
    names.push_back(field.name);
    offsets.push_back(field.offset);
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{
                "timestamp", "current.timestamp", "current.lat",
                "next[0].timestamp", "next[0].lat", "next[1].timestamp",
                "next[1].lat", "one", "n", "tag[0]", "tag[1]", "tag[2]"}));
  EXPECT_EQ(offsets,
            (std::vector<int>{0, 8, 16, 24, 32, 40, 48, 56, 60, 61, 62, 63}));
  EXPECT_EQ(t.fields[2].type, ULogBasicType::kFloat);
  ASSERT_EQ(t.points(), 2u);
  EXPECT_EQ(t.timestamps_us, (std::vector<uint64_t>{6000000, 7000000}));
  EXPECT_EQ(t.values[t.Find("next[1].lat")], (std::vector<double>{3.5, 3.5}));
  EXPECT_EQ(t.values[t.Find("next[0].timestamp")][0], 12.0);
  EXPECT_EQ(t.values[t.Find("one")], (std::vector<double>{0.25, -1.0}));
  EXPECT_EQ(t.values[t.Find("n")], (std::vector<double>{200, 1}));
  EXPECT_EQ(t.Text("tag", 0), "ok");
  EXPECT_EQ(t.Text("tag", 1), "no!");
  ASSERT_EQ(f.info.size(), 2u);
  EXPECT_EQ(f.FindInfo("ver_hw")->bytes, "FMU");
  EXPECT_TRUE(f.FindInfo("ver_hw")->IsText());
  EXPECT_EQ(f.FindInfo("answer")->Number(), -42.0);
  ASSERT_EQ(f.multi_info.size(), 1u);
  ASSERT_EQ(f.multi_info[0].entries.size(), 2u);
  EXPECT_EQ(f.multi_info[0].entries[0].size(), 2u);
  EXPECT_EQ(f.multi_info[0].entries[0][1].bytes, "cd");
  ASSERT_EQ(f.parameters.size(), 2u);
  EXPECT_EQ(f.parameters[0].value.Number(), 6.5);
  EXPECT_EQ(f.parameters[1].value.Number(), 4001.0);
  ASSERT_EQ(f.parameter_defaults.size(), 1u);
  EXPECT_EQ(f.parameter_defaults[0].default_types, 3);
  EXPECT_EQ(f.parameter_defaults[0].value.Number(), 7.0);
  // A 'P' in the data section is a change at the last data timestamp.
  ASSERT_EQ(f.parameter_changes.size(), 1u);
  EXPECT_EQ(f.parameter_changes[0].timestamp_us, 6000000u);
  EXPECT_EQ(f.parameter_changes[0].value.Number(), 8.0);
  ASSERT_EQ(f.messages.size(), 2u);
  EXPECT_EQ(f.messages[0].level, '6');
  EXPECT_EQ(f.messages[0].text, "[commander] armed");
  EXPECT_FALSE(f.messages[0].tagged);
  EXPECT_TRUE(f.messages[1].tagged);
  EXPECT_EQ(f.messages[1].tag, 3);
  EXPECT_EQ(f.messages[1].timestamp_us, 6200000u);
  EXPECT_EQ(f.sync_messages, 1);
  ASSERT_EQ(f.dropouts.size(), 1u);
  EXPECT_EQ(f.dropouts[0].duration_ms, 40);
  EXPECT_EQ(f.dropouts[0].timestamp_us, 6000000u);
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_NE(f.notes[0].find("1 message(s) of unknown type 'X' skipped"),
            std::string::npos);
  // 6.1 s and 6.2 s: int(t / 1e6) = 6 -> 0:00:06; levels '6' INFO, '4' WARNING.
  EXPECT_EQ(FormatULogMessages(f),
            "0:00:06 INFO: [commander] armed\n"
            "0:00:06 WARNING [tag 3]: tagged\n");
}

// The expected text follows pyulog's ulog_info (show_info) line by line: start
// int(5.0) s, duration int((7.0e6 - 5.0e6) / 1e6) = 2 s; dropouts count, sum
// / 1000 with {:.1f}, max, int(mean); the SW version from ver_sw_release
// 0x010B02FF (release: no suffix); info sorted by key, str() of each value;
// multi-info as the repr of lists of lists; the topic table with
// "{:<41} {:7}, {:10}" and " {:<40} {:7d} {:10d}".
TEST(ULog, InfoTextAsPyulogPrintsIt) {
  Builder ok(5000000);
  ok.Format("att:uint64_t timestamp;float[4] q;float rate;")
      .Format("idle:uint64_t timestamp;")
      .Info("uint32_t ver_sw_release", U32(0x010B02FF))
      .Info("char[5] sys_name", "PX4 x")
      .Info("float f32", F32(0.1f))
      .Info("double small", F64(1e-05))
      .Info("bool armed", U8(1))
      .Info("uint8_t[2] raw",
            "\x01"
            "A")
      .Info("char c", "z")
      .Info("char[4] perf_x", "1 ms")
      .MultiInfo(false, "char[4] dump", "it's")
      .MultiInfo(true, "char[3] dump", "a\nb")
      .MultiInfo(false, "char[1] dump", "\\")
      .MultiInfo(false, "int32_t n", U32(3))
      .Subscribe(0, 1, "att")
      .Subscribe(1, 2, "att")
      .Subscribe(0, 3, "idle")
      .Data(1, Attitude(6000000, 1, 0, 0, 0, 0))
      .Message('O', U16(30))
      .Data(1, Attitude(7000000, 1, 0, 0, 0, 0))
      .Data(2, Attitude(6500000, 1, 0, 0, 0, 0))
      .Message('O', U16(15));
  const ULogFile f = ParseULog(ok.bytes(), "log.ulg");
  // repr(struct.unpack('<f', 0.1f)[0]) = 0.10000000149011612; repr(1e-05) =
  // 1e-05; str(True); str(b'\x01A'); str(b'z'); the repr of "it's" takes
  // double quotes; a 24-byte att message: 30 + 15 ms, mean int(22.5) = 22.
  const std::string expected =
      "Logging start time: 0:00:05, duration: 0:00:02\n"
      "Dropouts: count: 2, total duration: 0.0 s, max: 30 ms, mean: 22 ms\n"
      "SW Version: v1.11.2\n"
      "Info Messages:\n"
      " armed: True\n"
      " c: b'z'\n"
      " f32: 0.10000000149011612\n"
      " perf_x: 1 ms\n"
      " raw: b'\\x01A'\n"
      " small: 1e-05\n"
      " sys_name: PX4 x\n"
      " ver_sw_release: 17498879\n"
      "Info Multiple Messages:\n"
      " dump: [[\"it's\", 'a\\nb'], ['\\\\']]\n"
      " n: [[3]]\n"
      "\n"
      "Name (multi id, message size in bytes)    number of data points, "
      "total bytes\n"
      " att (0, 28)                                    2         56\n"
      " att (1, 28)                                    1         28\n";
  EXPECT_EQ(FormatULogInfo(f), expected);
  // Without -v: perf_* left out, multi-info counted.
  std::string brief = expected;
  brief.replace(brief.find(" perf_x: 1 ms\n"), 14, "");
  const size_t m = brief.find("Info Multiple Messages:\n");
  brief.replace(m, brief.find("\n\n") - m,
                "Info Multiple Messages: [dump: 2], [n: 1]");
  EXPECT_EQ(FormatULogInfo(f, false), brief);
}

// Python's float repr, as pyulog prints a double info value: the shortest
// digits that read back, fixed for decimal exponents -4 .. 15, else
// d.ddde+XX (values from CPython's repr()).
TEST(ULog, FloatValuesPrintAsPythonRepr) {
  const std::pair<double, const char*> kCases[] = {
      {0.0, "0.0"},
      {-0.0, "-0.0"},
      {2.5, "2.5"},
      {123.0, "123.0"},
      {0.0001, "0.0001"},
      {0.00001, "1e-05"},
      {1.5e-7, "1.5e-07"},
      {1e15, "1000000000000000.0"},
      {1e16, "1e+16"},
      {1.2345e22, "1.2345e+22"},
      {123456789.125, "123456789.125"},
      {-0.3, "-0.3"},
      {1.7976931348623157e308, "1.7976931348623157e+308"},
      {5e-324, "5e-324"},
      {std::numeric_limits<double>::infinity(), "inf"},
      {std::numeric_limits<double>::quiet_NaN(), "nan"},
  };
  for (const auto& [value, text] : kCases) {
    Builder b;
    b.Info("double x", F64(value));
    const std::string info = FormatULogInfo(ParseULog(b.bytes(), "log.ulg"));
    EXPECT_NE(info.find(std::string("\n x: ") + text + "\n"), std::string::npos)
        << text << "\n"
        << info;
  }
}

TEST(ULog, MultiInstanceTopics) {
  Builder b = AttitudeLog();
  b.Subscribe(1, 9, "att")
      .Data(9, Attitude(2000000, 1, 0, 0, 0, 7))
      .Data(1, Attitude(2000100, 1, 0, 0, 0, 1))
      .Data(9, Attitude(2000200, 1, 0, 0, 0, 8));
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  ASSERT_EQ(f.topics.size(), 2u);
  const ULogTopic* first = f.FindTopic("att", 1);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->Label(), "att@1");
  EXPECT_EQ(f.FindTopic("att")->Label(), "att");
  EXPECT_EQ(first->values[first->Find("rate")], (std::vector<double>{7, 8}));
  EXPECT_EQ(f.FindTopic("att")->points(), 1u);
  EXPECT_EQ(f.FindTopic("att", 2), nullptr);
}

// 'R' ends a subscription; the topic subscribed again (a new msg id)
// continues its data, and the old msg id may serve another topic.
TEST(ULog, RemovedAndSubscribedAgain) {
  Builder b = AttitudeLog();
  b.Format("other:uint64_t timestamp;uint8_t v;")
      .Data(1, Attitude(1, 1, 0, 0, 0, 1))
      .Message('R', U16(1))
      .Subscribe(0, 1, "other")
      .Data(1, U64(2) + U8(5))
      .Subscribe(0, 4, "att")
      .Data(4, Attitude(3, 1, 0, 0, 0, 2));
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  ASSERT_EQ(f.topics.size(), 2u);
  EXPECT_EQ(f.FindTopic("att")->timestamps_us, (std::vector<uint64_t>{1, 3}));
  EXPECT_EQ(f.FindTopic("other")->values[1], (std::vector<double>{5}));
}

// Appended data (incompat flag bit 0): the log proper ends where the first
// appended part begins, and a message the crash cut there is dropped.
TEST(ULog, AppendedData) {
  Builder b;
  b.Flags(1, 0).Format("att:uint64_t timestamp;float[4] q;float rate;");
  b.Subscribe(0, 1, "att").Data(1, Attitude(10, 1, 0, 0, 0, 1));
  const size_t cut = b.size();
  b.Data(1, Attitude(20, 1, 0, 0, 0, 2));
  std::string bytes = b.bytes().substr(0, cut + 10);  // 10 of its 33 bytes
  const uint64_t first = bytes.size();
  Builder part;
  part.Message('M', U8(0) + Builder::KeyValue("char[5] hardfault", "crash"))
      .Data(1, Attitude(30, 1, 0, 0, 0, 3));
  const std::string appended = part.bytes().substr(16);
  bytes += appended;
  const uint64_t second = bytes.size();
  bytes += appended;
  // The offsets go into the flag bits message (after the header, the 3-byte
  // message header and the 16 flag bytes).
  bytes.replace(16 + 3 + 16, 16, U64(first) + U64(second));
  const ULogFile f = ParseULog(bytes, "log.ulg");
  EXPECT_EQ(f.appended_offsets, (std::vector<uint64_t>{first, second}));
  EXPECT_EQ(f.FindTopic("att")->timestamps_us,
            (std::vector<uint64_t>{10, 30, 30}));
  ASSERT_EQ(f.multi_info.size(), 1u);
  EXPECT_EQ(f.multi_info[0].entries.size(), 2u);
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_EQ(f.notes[0], "byte " + std::to_string(cut) +
                            ": message of type 'D' is cut by the data appended "
                            "at byte " +
                            std::to_string(first) +
                            " (size 30, 7 bytes left); "
                            "dropped");
  // Offsets past the end or not increasing.
  std::string past = bytes;
  past.replace(16 + 3 + 16, 8, U64(bytes.size() + 1));
  EXPECT_EQ(ErrorOf(past), "log.ulg: byte 16: appended-data offset " +
                               std::to_string(bytes.size() + 1) +
                               " is not within the file (" +
                               std::to_string(bytes.size()) +
                               " bytes) and after the previous offset");
  // The flag bits message itself ends at 16 + 3 + 40 = 59.
  Builder inside;
  inside.Flags(1, 30).Format("att:uint64_t timestamp;");
  EXPECT_EQ(ErrorOf(inside.bytes()),
            "log.ulg: byte 16: appended-data offset 30 lies inside the flag "
            "bits message");
  std::string backwards = bytes;
  backwards.replace(16 + 3 + 16, 16, U64(second) + U64(first));
  EXPECT_NE(ErrorOf(backwards).find("appended-data offset " +
                                    std::to_string(first) + " is not within"),
            std::string::npos);
}

// Offsets without the appended-data flag are ignored (as pyulog does).
TEST(ULog, AppendedOffsetsWithoutTheFlag) {
  Builder b;
  b.Flags(0, 40).Format("att:uint64_t timestamp;float[4] q;float rate;");
  b.Subscribe(0, 1, "att").Data(1, Attitude(10, 1, 0, 0, 0, 1));
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  EXPECT_TRUE(f.appended_offsets.empty());
  EXPECT_EQ(f.FindTopic("att")->points(), 1u);
  EXPECT_EQ(f.notes, (std::vector<std::string>{
                         "appended-data offsets are set but the appended-data "
                         "flag is not; the offsets are ignored"}));
}

TEST(ULog, TopicFilterKeepsTimestampsAndInfo) {
  Builder b = AttitudeLog();
  b.Format("other:uint64_t timestamp;uint8_t v;")
      .Subscribe(0, 2, "other")
      .Data(1, Attitude(1, 1, 0, 0, 0, 1))
      .Data(2, U64(2) + U8(5));
  ULogReadOptions options;
  options.topics = {"other"};
  const ULogFile all = ParseULog(b.bytes(), "log.ulg");
  const ULogFile some = ParseULog(b.bytes(), "log.ulg", options);
  EXPECT_TRUE(some.FindTopic("att")->values.empty());
  EXPECT_EQ(some.FindTopic("att")->points(), 1u);
  EXPECT_EQ(some.FindTopic("other")->values[1], (std::vector<double>{5}));
  EXPECT_EQ(FormatULogInfo(some), FormatULogInfo(all));
  ULogChannelOptions channels;
  channels.channels = {"att.rate"};
  EXPECT_EQ(MessageOf<InputError>([&] { FlightLogFromULog(some, channels); }),
            "log.ulg: channel 'att.rate': topic att was not decoded (it is not "
            "in ULogReadOptions::topics)");
}

// ---------------------------------------------------------------------------
// Malformed files: one InputError naming the file and the byte offset of the
// message (the offsets are where the builder put it).

TEST(ULogMalformed, HeaderAndFraming) {
  EXPECT_EQ(ErrorOf(""),
            "log.ulg: byte 0: the file has 0 bytes, fewer than the 16 of a "
            "ULog header");
  EXPECT_EQ(ErrorOf(Builder().bytes().substr(0, 10)),
            "log.ulg: byte 0: the file has 10 bytes, fewer than the 16 of a "
            "ULog header");
  std::string magic = Builder().bytes();
  magic[3] = 'X';
  EXPECT_EQ(ErrorOf(magic),
            "log.ulg: byte 0: not a ULog file (the magic bytes 'ULog' 01 12 35 "
            "are missing)");
  Builder b = AttitudeLog();
  const size_t at = b.size();
  b.Data(1, Attitude(1, 1, 0, 0, 0, 0));
  // 16-byte header, then a message of 3 + 30 bytes cut to 3 + 12.
  EXPECT_EQ(ErrorOf(b.bytes().substr(0, at + 15)),
            "log.ulg: byte " + std::to_string(at) +
                ": message of type 'D' runs past the end of the file (size 30, "
                "12 bytes left)");
  EXPECT_EQ(ErrorOf(b.bytes().substr(0, at + 2)),
            "log.ulg: byte " + std::to_string(at) +
                ": message header runs past the end of the file (size 3, 2 "
                "bytes left)");
  // The logger stopped while writing: accepted on request, with a note.
  ULogReadOptions cut;
  cut.allow_cut_end = true;
  const ULogFile f = ParseULog(b.bytes().substr(0, at + 15), "log.ulg", cut);
  EXPECT_EQ(f.FindTopic("att")->points(), 0u);
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_NE(f.notes[0].find("is cut by the end of the file"),
            std::string::npos);
  Builder zero;
  zero.Message('I', "");
  EXPECT_EQ(ErrorOf(zero.bytes()),
            "log.ulg: byte 16: message of type 'I' has size 0 (no ULog message "
            "is empty: the file is corrupt)");
  Builder control;
  control.Message('\x07', "");
  EXPECT_NE(ErrorOf(control.bytes()).find("message of type 0x07 has size 0"),
            std::string::npos);
}

// Where the 'A' message lands after the header and these 'F' messages.
std::string At(const std::vector<std::string>& formats) {
  size_t offset = 16;
  for (const auto& f : formats) offset += 3 + f.size();
  return "log.ulg: byte " + std::to_string(offset) + ": ";
}

TEST(ULogMalformed, Formats) {
  auto error = [](const std::vector<std::string>& formats,
                  const std::string& topic) {
    Builder b;
    for (const auto& f : formats) b.Format(f);
    if (!topic.empty()) b.Subscribe(0, 1, topic);
    return ErrorOf(b.bytes());
  };
  std::vector<std::string> f = {"a:uint64_t timestamp;"};
  EXPECT_EQ(error(f, "b"), At(f) + "subscription to the unknown format 'b'");
  f = {"a:uint64_t timestamp;b x;", "b:a y;"};
  EXPECT_EQ(error(f, "a"), At(f) + "format 'a' contains itself (a -> b -> a)");
  f = {"a:uint64_t timestamp;a self;"};
  EXPECT_EQ(error(f, "a"), At(f) + "format 'a' contains itself (a -> a)");
  f = {"a:uint64_t timestamp;vec3 v;"};
  EXPECT_EQ(error(f, "a"),
            At(f) + "format 'a' (a): field 'v' has the unknown type 'vec3'");
  f = {"a:uint64_t timestamp;uint8_t[65535] big;"};
  EXPECT_EQ(error(f, "a"),
            At(f) +
                "format 'a' (a) is larger than 65533 bytes, the most a "
                "data message holds");
  // b[300] of c[9000] of 8 bytes: caught while summing b, before any
  // flattening (which would make 2.7 million fields).
  f = {"a:uint64_t timestamp;b[300] x;", "b:c[9000] y;", "c:uint64_t z;"};
  EXPECT_EQ(error(f, "a"),
            At(f) +
                "format 'b' (a -> b) is larger than 65533 bytes, the most "
                "a data message holds");
  f = {"n0:uint64_t timestamp;n1 x;"};
  for (int i = 1; i <= 40; ++i) {
    f.push_back("n" + std::to_string(i) + ":n" + std::to_string(i + 1) + " x;");
  }
  const std::string deep = error(f, "n0");
  EXPECT_EQ(deep.rfind(At(f) + "formats nest deeper than 32 levels (n0 -> n1 "
                               "-> n2 -> "),
            0u)
      << deep;
  f = {"a:float x;"};
  EXPECT_EQ(error(f, "a"), At(f) +
                               "format 'a' has no top-level field "
                               "'uint64_t timestamp', which every logged "
                               "topic has");
  EXPECT_EQ(error({"a:uint64_t timestamp;", "a:uint64_t timestamp;"}, ""),
            "log.ulg: byte 40: format 'a' is defined twice (first at byte 16)");
  EXPECT_EQ(error({"a:uint64_t timestamp;float x;float x;"}, ""),
            "log.ulg: byte 16: format 'a' has two fields 'x'");
  EXPECT_EQ(error({"a:uint64_t timestamp;floatx;"}, ""),
            "log.ulg: byte 16: format 'a': field 'floatx' is not \"type "
            "name\"");
  EXPECT_EQ(error({"a:float[0] x;"}, ""),
            "log.ulg: byte 16: format 'a': field 'float[0] x' has a malformed "
            "array size (1 .. 65535)");
  EXPECT_EQ(error({"a:float x[2];"}, ""),
            "log.ulg: byte 16: format 'a': field 'float x[2]': an array size "
            "goes on the type (\"float[4] q\"), not on the name");
  EXPECT_EQ(error({"a:float[x] x;"}, ""),
            "log.ulg: byte 16: format 'a': field 'float[x] x' has a malformed "
            "array size (1 .. 65535)");
  EXPECT_EQ(error({"no colon"}, ""),
            "log.ulg: byte 16: format message 'F' has no \"name:\" before its "
            "fields");
  EXPECT_EQ(error({"a:;;"}, ""), "log.ulg: byte 16: format 'a' has no fields");
}

// A few bytes must not make millions of fields: subscriptions expand to at
// most max(file size, 2^20) fields. Here the format costs 60001 once to
// flatten and 60001 per topic: 60001 (k + 1) > 2^20 = 1048576 at the 17th.
TEST(ULogMalformed, FieldBudget) {
  Builder b;
  b.Format("big:uint64_t timestamp;uint8_t[60000] x;");
  size_t seventeenth = 0;
  for (unsigned k = 1; k <= 20; ++k) {
    if (k == 17) seventeenth = b.size();
    b.Subscribe(k, k, "big");
  }
  EXPECT_EQ(ErrorOf(b.bytes()),
            "log.ulg: byte " + std::to_string(seventeenth) +
                ": the subscriptions so far expand to more fields than a file "
                "of " +
                std::to_string(b.size()) +
                " bytes can carry data for (the limit is the larger of its "
                "size and 2^20)");
  // Padding costs nothing: 256 instances of a 60000-byte padded message.
  Builder padded;
  padded.Format("pad:uint64_t timestamp;uint8_t[60000] _padding0;");
  for (unsigned k = 0; k < 256; ++k) padded.Subscribe(k, k, "pad");
  const ULogFile f = ParseULog(padded.bytes(), "log.ulg");
  ASSERT_EQ(f.topics.size(), 256u);
  EXPECT_EQ(f.topics[255].fields.size(), 1u);
  EXPECT_EQ(f.topics[255].message_size, 8);
}

TEST(ULogMalformed, Subscriptions) {
  auto error = [](const std::string& message) {
    Builder b = AttitudeLog();
    const std::string at = "log.ulg: byte " + std::to_string(b.size()) + ": ";
    b.Raw(message);
    return std::make_pair(ErrorOf(b.bytes()), at);
  };
  const auto subscribe = [](unsigned msg_id) {
    return U16(6) + "A" + U8(0) + U16(msg_id) + "att";
  };
  auto [twice, at] = error(subscribe(1));
  EXPECT_EQ(twice, at + "subscription of 'att' with msg id 1, which 'att' "
                        "holds (no 'R' message removed it)");
  EXPECT_EQ(error(subscribe(2)).first,
            at + "'att' is subscribed twice (msg ids 1 and 2)");
  const std::string data = Attitude(1, 1, 0, 0, 0, 0);
  EXPECT_EQ(error(U16(30) + "D" + U16(5) + data).first,
            at + "data message for msg id 5, which no 'A' message subscribed");
  EXPECT_EQ(error(U16(31) + "D" + U16(1) + data + "x").first,
            at + "data message of 'att' has 29 bytes, its format 28");
}

// Each message shorter (or longer) than its type allows.
TEST(ULogMalformed, MessageSizes) {
  const std::pair<std::string, const char*> kCases[] = {
      {std::string("A") + U8(0) + U16(1),
       "subscription message 'A' has 3 bytes, fewer than 4"},
      {"D\x01", "data message 'D' is shorter than its 2-byte msg id"},
      {"R\x01", "removal message 'R' has 1 bytes, not 2"},
      {"O\x01\x02\x03", "dropout message 'O' has 3 bytes, not 2"},
      {"S12345678", "sync message 'S' is not the 8 sync bytes"},
      {"L6\x01", "logged string message 'L' has 2 bytes, fewer than 9"},
      {"C6123456789", "logged string message 'C' has 10 bytes, fewer than 11"},
      {"Q\x01", "parameter default message 'Q' is shorter than 2 bytes"},
      {"M\x01", "multi-info message 'M' is shorter than 2 bytes"},
      {"I\x09"
       "abc",
       "info message: its key (9 bytes) runs past the message"},
      {"I\x03"
       "abc",
       "info key 'abc' is not \"type name\""},
      {"I\x0b"
       "int32_t abc\x01\x02\x03",
       "info 'abc' of type int32_t has 3 bytes, not 4"},
      {"P\x0d"
       "float[2] gain\x01\x02\x03\x04",
       "parameter 'gain' of type float[2] has 4 bytes, not 8"},
      {"B" + std::string(39, '\0'),
       "flag bits message 'B' has 39 bytes, fewer than 40"},
      {"B" + std::string(9, '\0') + "\x02" + std::string(30, '\0'),
       "unknown incompatible flag bits (incompat_flags 00 02 00 00 00 00 00 "
       "00)"},
  };
  for (const auto& [message, what] : kCases) {
    Builder b;
    b.Message(message[0], message.substr(1));
    const std::string why = ErrorOf(b.bytes());
    EXPECT_EQ(why.rfind(std::string("log.ulg: byte 16: ") + what, 0), 0u)
        << why;
  }
  Builder late;
  late.Info("char[1] a", "b").Flags(0, 0);
  EXPECT_EQ(ErrorOf(late.bytes()),
            "log.ulg: byte 30: flag bits message 'B' after the first message "
            "(it must follow the header)");
}

// ---------------------------------------------------------------------------
// ReadULog: what is not a regular file, the size limit.

class ULogFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("flightid_ulog_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ULogFiles, ReadsRegularFilesOnly) {
  Builder b = AttitudeLog();
  b.Data(1, Attitude(1, 1, 0, 0, 0, 2));
  const std::string path = Write("a.ulg", b.bytes());
  EXPECT_EQ(ReadULog(path).FindTopic("att")->values[5],
            (std::vector<double>{2}));
  EXPECT_NE(MessageOf<InputError>([&] {
              ReadULog(path + ".none");
            }).find("cannot open the log"),
            std::string::npos);
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& p : {fifo, std::string("/dev/zero"), dir_.string()}) {
    EXPECT_EQ(MessageOf<InputError>([&] { ReadULog(p); }),
              p + ": not a regular file (a FIFO, device or directory is not "
                  "read as a log)");
  }
  ULogReadOptions small;
  small.max_file_bytes = 64;
  EXPECT_EQ(MessageOf<InputError>([&] { ReadULog(path, small); }),
            path + ": the file has " + std::to_string(b.size()) +
                " bytes, over the limit of 64 "
                "(ULogReadOptions::max_file_bytes)");
  small.max_file_bytes = 8;
  EXPECT_EQ(MessageOf<InputError>([&] { ReadULog(path, small); }),
            "ULog read options: max_file_bytes must be at least 16 (the ULog "
            "header)");
}

// ---------------------------------------------------------------------------
// Channels for identification.

TEST(ULogChannels, OneClockTimeFromFirstSample) {
  Builder b = AttitudeLog();
  b.Subscribe(2, 3, "att")
      .Data(1, Attitude(2000000, 1, 0, 0, 0, 0.5f))
      .Data(3, Attitude(2000000, 1, 0, 0, 0, 1.5f))
      .Message('O', U16(62))
      .Data(1, Attitude(2020000, 1, 0, 0, 0, 0.75f))
      .Data(3, Attitude(2020000, 1, 0, 0, 0, 1.75f));
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  ULogChannelOptions options;
  // att and att@2 carry identical timestamps: one clock.
  options.channels = {"att.rate", "att@2.rate", "att@0.q[0]"};
  const ULogChannels c = FlightLogFromULog(f, options);
  EXPECT_EQ(c.log.columns,
            (std::vector<std::string>{"time_s", "att.rate", "att@2.rate",
                                      "att.q[0]"}));
  EXPECT_EQ(c.log.data[0], (std::vector<double>{0.0, 0.02}));
  EXPECT_EQ(c.log.data[1], (std::vector<double>{0.5, 0.75}));
  EXPECT_EQ(c.log.data[2], (std::vector<double>{1.5, 1.75}));
  EXPECT_EQ(c.log.line_of_row, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.start_timestamp_us, 2000000u);
  // The dropout came after the first att sample (2.0 s), 0 s into the log.
  EXPECT_EQ(c.notes, (std::vector<std::string>{
                         "time_s = 0.000: the logger lost 62 ms of data "
                         "(dropout)"}));
}

TEST(ULogChannels, DifferentClocksNeedResampling) {
  Builder b = AttitudeLog();
  b.Format("imu:uint64_t timestamp;float gyro;").Subscribe(0, 2, "imu");
  // att at 10 Hz (0 .. 1 s), rate = t; imu at 20 Hz (0.25 .. 1.25 s), gyro =
  // 2 t. Linear in t, so linear interpolation is exact.
  for (int k = 0; k <= 10; ++k) {
    b.Data(1, Attitude(100000u * k, 1, 0, 0, 0, 0.1f * k));
  }
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.25 + 0.05 * k;
    b.Data(2, U64(static_cast<uint64_t>(std::llround(t * 1e6))) +
                  F32(static_cast<float>(2 * t)));
  }
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  ULogChannelOptions options;
  options.channels = {"att.rate", "imu.gyro"};
  EXPECT_EQ(MessageOf<InputError>([&] { FlightLogFromULog(f, options); }),
            "log.ulg: channels from topics with different clocks: att (10.0 "
            "Hz, 11 samples), imu (20.0 Hz, 21 samples); set resample_hz > 0 "
            "to interpolate them onto one uniform grid");
  options.resample_hz = 40;
  const ULogChannels c = FlightLogFromULog(f, options);
  // The common span 0.25 .. 1.0 s at 40 Hz: 31 samples.
  ASSERT_EQ(c.log.rows(), 31u);
  EXPECT_EQ(c.start_timestamp_us, 250000u);
  for (size_t k = 0; k < c.log.rows(); ++k) {
    const double t = 0.25 + 0.025 * static_cast<double>(k);
    EXPECT_NEAR(c.log.data[0][k], 0.025 * static_cast<double>(k), 1e-12);
    // float samples: 1e-6 covers their rounding (2^-24 relative, |x| < 3).
    EXPECT_NEAR(c.log.data[1][k], t, 1e-6);
    EXPECT_NEAR(c.log.data[2][k], 2 * t, 1e-6);
  }
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0],
            "resampled to 40 Hz by linear interpolation over the span common "
            "to att (10.0 Hz, 11 samples), imu (20.0 Hz, 21 samples): 31 "
            "samples");
}

TEST(ULogChannels, ResamplingChecksTime) {
  Builder b = AttitudeLog();
  b.Format("imu:uint64_t timestamp;float gyro;").Subscribe(0, 2, "imu");
  b.Data(1, Attitude(0, 1, 0, 0, 0, 0))
      .Data(1, Attitude(100, 1, 0, 0, 0, 0))
      .Data(2, U64(200) + F32(0))
      .Data(2, U64(300) + F32(0));
  ULogChannelOptions options;
  options.channels = {"att.rate", "imu.gyro"};
  options.resample_hz = 1000;
  EXPECT_EQ(MessageOf<InputError>([&] {
              FlightLogFromULog(ParseULog(b.bytes(), "log.ulg"), options);
            }),
            "log.ulg: the topics do not overlap in time: att (10000.0 Hz, 2 "
            "samples), imu (10000.0 Hz, 2 samples)");
  Builder single = b;
  single.Format("gps:uint64_t timestamp;double lat;")
      .Subscribe(0, 3, "gps")
      .Data(3, U64(50) + F64(48.1));
  options.channels.push_back("gps.lat");
  EXPECT_EQ(MessageOf<InputError>([&] {
              FlightLogFromULog(ParseULog(single.bytes(), "log.ulg"), options);
            }),
            "log.ulg: topic gps has one sample; interpolation needs two");
  options.channels.pop_back();
  Builder far = b;
  far.Data(1, U64(200000000000) + std::string(20, '\0'))
      .Data(2, U64(200000000000) + F32(0));
  // Common span 200 us .. 2e11 us (199999.9998 s); at 100 Hz, steps of 1e4
  // us: floor(19999999.98) + 1 = 2e7 samples.
  options.resample_hz = 100;
  EXPECT_EQ(MessageOf<InputError>([&] {
              FlightLogFromULog(ParseULog(far.bytes(), "log.ulg"), options);
            }),
            "log.ulg: resampling at 100 Hz over 200000.0 s gives 20000000 "
            "samples, over the limit of 10^7; choose a lower rate");
  options.resample_hz = 1000;
  b.Data(2, U64(300) + F32(0));
  EXPECT_EQ(MessageOf<InputError>([&] {
              FlightLogFromULog(ParseULog(b.bytes(), "log.ulg"), options);
            }),
            "log.ulg: topic imu: timestamps do not increase at sample 3 (300 "
            "us, then 300 us), so it cannot be interpolated");
}

TEST(ULogChannels, UnknownNamesAndOptions) {
  Builder b = AttitudeLog();
  b.Format("imu:uint64_t timestamp;float gyro;")
      .Subscribe(0, 2, "imu")
      .Data(1, Attitude(0, 1, 0, 0, 0, 0))
      .Data(2, U64(0) + F32(0));
  const ULogFile f = ParseULog(b.bytes(), "log.ulg");
  auto error = [&](std::vector<std::string> channels, double hz = 0) {
    ULogChannelOptions options;
    options.channels = std::move(channels);
    options.resample_hz = hz;
    return MessageOf<InputError>([&] { FlightLogFromULog(f, options); });
  };
  EXPECT_EQ(error({"gps.lat"}),
            "log.ulg: channel 'gps.lat': the log has no topic gps (topics with "
            "data: att, imu)");
  EXPECT_EQ(error({"att@1.rate"}),
            "log.ulg: channel 'att@1.rate': the log has no topic att with "
            "multi id 1 (topics with data: att, imu)");
  EXPECT_EQ(error({"att.yaw"}),
            "log.ulg: channel 'att.yaw': topic att has no field yaw (fields: "
            "timestamp, q[0], q[1], q[2], q[3], rate)");
  EXPECT_EQ(error({"imu.phi"}),
            "log.ulg: channel 'imu.phi': topic imu has no field phi and no "
            "quaternion q[0..3] to derive it from");
  EXPECT_EQ(error({"rate"}),
            "log.ulg: channel 'rate': not \"topic.field\" or "
            "\"topic@N.field\"");
  EXPECT_EQ(error({"att@x.rate"}),
            "log.ulg: channel 'att@x.rate': the multi id after '@' is not 0 .. "
            "255");
  EXPECT_EQ(error({"att.rate", "att@0.rate"}),
            "log.ulg: channel 'att.rate' is asked twice");
  EXPECT_EQ(error({}), "log.ulg: ULog channels: no channels asked");
  EXPECT_EQ(error({"att.rate"}, -1),
            "log.ulg: ULog channels: resample_hz must be 0 (off) or a positive "
            "rate");
}

// q = q_z(psi) q_y(theta) q_x(phi), Hamilton products written out here, is
// ned_from_body of the 3-2-1 angles (PX4's vehicle_attitude.q: FRD body to
// NED); the reader must give the angles back.
Eigen::Vector4d Hamilton(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return Eigen::Vector4d(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                         a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                         a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                         a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}
Eigen::Vector4d FromEuler(double phi, double theta, double psi) {
  const Eigen::Vector4d qx(std::cos(phi / 2), std::sin(phi / 2), 0, 0);
  const Eigen::Vector4d qy(std::cos(theta / 2), 0, std::sin(theta / 2), 0);
  const Eigen::Vector4d qz(std::cos(psi / 2), 0, 0, std::sin(psi / 2));
  return Hamilton(qz, Hamilton(qy, qx));
}

TEST(ULogChannels, EulerAnglesOfKnownQuaternions) {
  struct Case {
    Eigen::Vector4d q;
    double phi, theta, psi;
  };
  const double h = std::sqrt(0.5);
  const std::vector<Case> cases = {
      {{1, 0, 0, 0}, 0, 0, 0},
      // 90 deg of yaw about NED down: nose east.
      {{h, 0, 0, h}, 0, 0, M_PI / 2},
      // 30 deg of roll, right wing down; 20 deg of pitch, nose up.
      {{std::cos(M_PI / 12), std::sin(M_PI / 12), 0, 0}, M_PI / 6, 0, 0},
      {{std::cos(M_PI / 18), 0, std::sin(M_PI / 18), 0}, 0, M_PI / 9, 0},
      // The same attitude as -q, and scaled (normalized before use).
      {-FromEuler(0.4, -0.3, 2.5), 0.4, -0.3, 2.5},
      {2.0 * FromEuler(-1.2, 0.7, -3.0), -1.2, 0.7, -3.0},
  };
  Builder b = AttitudeLog();
  uint64_t t = 0;
  for (const Case& c : cases) {
    b.Data(1, Attitude(t += 1000, static_cast<float>(c.q[0]),
                       static_cast<float>(c.q[1]), static_cast<float>(c.q[2]),
                       static_cast<float>(c.q[3]), 0));
  }
  b.Data(1, Attitude(t + 1000, 0, 0, 0, 0, 0));
  ULogChannelOptions options;
  options.channels = {"att.phi", "att.theta", "att.psi"};
  const ULogChannels out =
      FlightLogFromULog(ParseULog(b.bytes(), "log.ulg"), options);
  ASSERT_EQ(out.log.rows(), cases.size() + 1);
  for (size_t k = 0; k < cases.size(); ++k) {
    // float quaternion components: 1e-6 rad covers their rounding.
    EXPECT_NEAR(out.log.data[1][k], cases[k].phi, 1e-6) << k;
    EXPECT_NEAR(out.log.data[2][k], cases[k].theta, 1e-6) << k;
    EXPECT_NEAR(out.log.data[3][k], cases[k].psi, 1e-6) << k;
  }
  // A zero quaternion (an estimator not yet running) has no angles.
  EXPECT_TRUE(std::isnan(out.log.data[1].back()));
}

// Resampling interpolates the quaternion, with the sign of the later sample
// matched to the earlier one: yaw 170 deg then -170 deg (stored with the sign
// far from the first, w > 0 both) gives 180 deg halfway, not 0.
TEST(ULogChannels, ResampledEulerAnglesAcrossTheWrap) {
  Builder b = AttitudeLog();
  b.Format("imu:uint64_t timestamp;float gyro;").Subscribe(0, 2, "imu");
  const Eigen::Vector4d a = FromEuler(0, 0, 170 * M_PI / 180);
  const Eigen::Vector4d c = FromEuler(0, 0, -170 * M_PI / 180);
  b.Data(1, Attitude(0, float(a[0]), float(a[1]), float(a[2]), float(a[3]), 0))
      .Data(1, Attitude(2000, float(c[0]), float(c[1]), float(c[2]),
                        float(c[3]), 0))
      .Data(2, U64(0) + F32(0))
      .Data(2, U64(2000) + F32(0));
  ULogChannelOptions options;
  options.channels = {"att.psi", "imu.gyro"};
  options.resample_hz = 1000;
  const ULogChannels out =
      FlightLogFromULog(ParseULog(b.bytes(), "log.ulg"), options);
  ASSERT_EQ(out.log.rows(), 3u);
  EXPECT_NEAR(std::abs(out.log.data[1][1]), M_PI, 1e-6);
  EXPECT_NEAR(out.log.data[1][0], 170 * M_PI / 180, 1e-6);
}

}  // namespace
}  // namespace flightid::io
