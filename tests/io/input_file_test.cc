#include "flightid/io/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

using testing::MessageOf;

// Sets an environment variable for the life of the object.
class ScopedVariable {
 public:
  ScopedVariable(const char* name, const char* value) : name_(name) {
    ::setenv(name, value, 1);
  }
  ~ScopedVariable() { ::unsetenv(name_); }

 private:
  const char* name_;
};

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/flightid_input_file_" + name;
}

std::string OpenError(const std::string& path, uint64_t max_bytes = 1000) {
  return MessageOf<InputError>([&] {
    InputFile file(path, "flight log", max_bytes, "FLIGHTID_MAX_LOG_BYTES",
                   "max_log_bytes");
  });
}

TEST(ReadLimits, DefaultsAndCheck) {
  const ReadLimits limits;
  EXPECT_EQ(limits.max_log_bytes, uint64_t{4} << 30);
  EXPECT_EQ(limits.max_yaml_bytes, uint64_t{16} << 20);
  EXPECT_EQ(limits.max_columns, 100000u);
  EXPECT_EQ(limits.max_rows, 100000000u);
  std::string why;
  EXPECT_TRUE(limits.Check(&why));
  ReadLimits zero;
  zero.max_rows = 0;
  EXPECT_FALSE(zero.Check(&why));
  EXPECT_EQ(why, "ReadLimits::max_rows must be positive");
  ReadLimits wide;
  wide.max_columns = kMaxColumns + 1;
  EXPECT_FALSE(wide.Check(&why));
  EXPECT_EQ(why, "ReadLimits::max_columns must be at most 4294967294");
  wide.max_columns = kMaxColumns;
  EXPECT_TRUE(wide.Check(&why));
}

TEST(ReadLimits, EnvironmentVariablesReplaceTheDefaults) {
  for (const char* name : {"FLIGHTID_MAX_LOG_BYTES", "FLIGHTID_MAX_YAML_BYTES",
                           "FLIGHTID_MAX_COLUMNS", "FLIGHTID_MAX_ROWS"}) {
    ::unsetenv(name);
  }
  const ReadLimits defaults = ReadLimits::FromEnvironment();
  EXPECT_EQ(defaults.max_log_bytes, ReadLimits().max_log_bytes);
  EXPECT_EQ(defaults.max_rows, ReadLimits().max_rows);
  {
    ScopedVariable log("FLIGHTID_MAX_LOG_BYTES", "16G");
    ScopedVariable yaml("FLIGHTID_MAX_YAML_BYTES", "500k");
    ScopedVariable columns("FLIGHTID_MAX_COLUMNS", "1000000");
    ScopedVariable rows("FLIGHTID_MAX_ROWS", "3M");
    const ReadLimits limits = ReadLimits::FromEnvironment();
    EXPECT_EQ(limits.max_log_bytes, uint64_t{16} << 30);
    EXPECT_EQ(limits.max_yaml_bytes, 500u * 1024u);
    EXPECT_EQ(limits.max_columns, 1000000u);
    EXPECT_EQ(limits.max_rows, 3u << 20);
  }
  for (const char* bad : {"lots", "0", "8X", "", "-1", "1.5G", "8GB",
                          "99999999999999999999", "17179869184T"}) {
    ScopedVariable rows("FLIGHTID_MAX_ROWS", bad);
    EXPECT_EQ(MessageOf<InputError>([] { ReadLimits::FromEnvironment(); }),
              std::string("FLIGHTID_MAX_ROWS='") + bad +
                  "' is not a positive size (an integer, optionally with k, "
                  "M, G or T for powers of 1024)")
        << bad;
  }
}

TEST(InputFile, FormatsSizes) {
  EXPECT_EQ(FormatBytes(1023), "1023 bytes");
  EXPECT_EQ(FormatBytes(227067), "222 KiB (227067 bytes)");
  EXPECT_EQ(FormatBytes(uint64_t{4} << 30), "4 GiB (4294967296 bytes)");
}

TEST(InputFile, MissingFileKeepsTheMessageOfTheReaders) {
  EXPECT_EQ(OpenError(TempPath("no_such_file")),
            TempPath("no_such_file") + ": cannot open flight log for reading");
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  EXPECT_EQ(OpenError("/dev/zero"),
            "/dev/zero: not a regular file (a character device); flightid "
            "reads its inputs only from regular files");
  const std::string dir = TempPath("dir");
  std::filesystem::create_directories(dir);
  EXPECT_EQ(OpenError(dir),
            dir +
                ": not a regular file (a directory); flightid reads its "
                "inputs only from regular files");
  // No one writes to this FIFO: a reader that opened it would wait forever.
  const std::string fifo = TempPath("fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(OpenError(fifo),
            fifo +
                ": not a regular file (a FIFO (named pipe)); flightid reads "
                "its inputs only from regular files");
  std::filesystem::remove(fifo);
}

TEST(InputFile, SizeLimitSaysHowToRaiseIt) {
  const std::string path = TempPath("hundred.csv");
  std::ofstream(path, std::ios::binary) << std::string(100, 'x');
  EXPECT_EQ(OpenError(path, 100), "");
  EXPECT_EQ(OpenError(path, 99),
            path +
                ": the flight log is 100 bytes, over the limit of 99 bytes; "
                "raise it with FLIGHTID_MAX_LOG_BYTES=100 in the environment "
                "(ReadLimits::max_log_bytes in the library)");
  ReadLimits limits;
  limits.max_yaml_bytes = 99;
  EXPECT_EQ(
      MessageOf<InputError>([&] { ReadTextFile(path, "model file", limits); }),
      path +
          ": the model file is 100 bytes, over the limit of 99 bytes; "
          "raise it with FLIGHTID_MAX_YAML_BYTES=100 in the environment "
          "(ReadLimits::max_yaml_bytes in the library)");
}

TEST(InputFile, ReadTextFileReturnsEveryByte) {
  const std::string path = TempPath("bytes.bin");
  std::string bytes;
  for (int i = 0; i < 70000; ++i) bytes += static_cast<char>(i * 7 % 256);
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(ReadTextFile(path, "file", ReadLimits()), bytes);
  std::ofstream(path, std::ios::binary).flush();
  EXPECT_EQ(ReadTextFile(path, "file", ReadLimits()), "");
  // The kernel reports size 0 for this file; it is read to its end anyway.
  struct stat st;
  ASSERT_EQ(::stat("/proc/self/status", &st), 0);
  ASSERT_EQ(st.st_size, 0);
  EXPECT_NE(
      ReadTextFile("/proc/self/status", "file", ReadLimits()).find("VmPeak:"),
      std::string::npos);
}

}  // namespace
}  // namespace flightid::io
