// The PX4 ULog reader (lib/flightid/io/ulog.h), part 1 (part 2, the malformed
// logs, files and channels: ulog_malformed_test.cc; the hand-built logs of
// both: ulog_log_builder.h).
//   - Real logs: the info and logged-message text of the reference reader
//     (pyulog) for the logs in ../shared/real-logs/px4-ulog, byte for byte
//     (skipped with a message when ../shared is absent, as in users' clones).
//   - Hand-built logs: every message type, nested and array fields, appended
//     data, multi-instance topics, dropouts, the pyulog value printing.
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
#include "ulog_log_builder.h"

namespace flightid::io {
namespace {

using namespace ulog_test;  // NOLINT(build/namespaces): the test logs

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

}  // namespace
}  // namespace flightid::io
