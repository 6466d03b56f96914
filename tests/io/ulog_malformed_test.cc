// The PX4 ULog reader (lib/flightid/io/ulog.h), part 2 (part 1, real logs
// and every message type: ulog_test.cc; the hand-built logs of both:
// ulog_log_builder.h).
//   - Every malformed case with its one InputError.
//   - ReadULog: what is not a regular file, the size limit.
//   - Channels for identification: clocks, resampling, Euler angles of known
//     quaternions.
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
#include "flightid/io/ulog.h"
#include "test_util.h"
#include "ulog_log_builder.h"

namespace flightid::io {
namespace {

using namespace ulog_test;  // NOLINT(build/namespaces): the test logs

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
