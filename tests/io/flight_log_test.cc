#include "flightid/io/flight_log.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

using testing::MessageOf;

std::string ErrorOf(const std::string& text,
                    const ReadLimits& limits = ReadLimits()) {
  try {
    ParseFlightLog(text, "log.csv", limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string WriteLog(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/flightid_log_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Same columns, same line numbers, the same bits in every cell (NaN too).
void ExpectIdentical(const FlightLog& a, const FlightLog& b) {
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.line_of_row, b.line_of_row);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (size_t c = 0; c < a.data.size(); ++c) {
    ASSERT_EQ(a.data[c].size(), b.data[c].size());
    EXPECT_EQ(std::memcmp(a.data[c].data(), b.data[c].data(),
                          a.data[c].size() * sizeof(double)),
              0)
        << "column " << a.columns[c];
  }
}

// "c0,c1,...": `count` distinct column names.
std::string Header(int count) {
  std::string header;
  for (int c = 0; c < count; ++c)
    header += (c ? ",c" : "c") + std::to_string(c);
  return header;
}

TEST(FlightLog, DelimitersQuotesBomCrlfAndComments) {
  for (const std::string& text :
       {std::string("t,alpha\n0,0.1\n0.04,0.2\n"),
        std::string("t;alpha\r\n0;0.1\r\n0.04;0.2\r\n"),
        std::string("t\talpha\n0\t0.1\n0.04\t0.2\n"),
        std::string("\xEF\xBB\xBF# recorder 7\n\"t\",\"alpha\"\n0,\"0.1\"\n# "
                    "pause\n0.04,+0.2\n")}) {
    const FlightLog log = ParseFlightLog(text, "log.csv");
    ASSERT_EQ(log.columns.size(), 2u) << text;
    EXPECT_EQ(log.columns[1], "alpha");
    ASSERT_EQ(log.rows(), 2u);
    EXPECT_DOUBLE_EQ(log.data[1][1], 0.2);
    EXPECT_DOUBLE_EQ(log.data[0][1], 0.04);
  }
}

TEST(FlightLog, MissingSamplesAreNaNWithTheirLines) {
  const FlightLog log = ParseFlightLog("t,a,b\n0,1,\n1,nan,3\n", "log.csv");
  EXPECT_TRUE(std::isnan(log.data[2][0]));
  EXPECT_TRUE(std::isnan(log.data[1][1]));
  EXPECT_EQ(log.line_of_row, (std::vector<int>{2, 3}));
}

TEST(FlightLog, ErrorsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf(""), "log.csv: empty file: no header row of channel names");
  EXPECT_EQ(ErrorOf("t,a\n"),
            "log.csv: the file has a header but no data rows");
  EXPECT_EQ(ErrorOf("t,a\n0,1\n1,x1\n"),
            "log.csv:3:3: cell 'x1' of column 'a' is not a number");
  EXPECT_EQ(ErrorOf("t,a,b\n0,1\n"),
            "log.csv:2:1: row has 2 fields, the header has 3");
  EXPECT_EQ(ErrorOf("t,a,t\n0,1,2\n"),
            "log.csv:1:5: duplicate column 't' in the header");
  EXPECT_EQ(
      ErrorOf("t,a\n0;1\n"),
      "log.csv:2:1: row has 1 fields, the header has 2 (wrong delimiter?)");
}

// A row with the wrong number of fields is refused with that message even
// when one of its cells is not a number either, before or after the missing
// or extra field, with and without quotes.
TEST(FlightLog, FieldCountComesBeforeCellErrors) {
  EXPECT_EQ(ErrorOf("t,a,b\n0,x\n"),
            "log.csv:2:1: row has 2 fields, the header has 3");
  EXPECT_EQ(ErrorOf("t,a\n0,x,1\n"),
            "log.csv:2:1: row has 3 fields, the header has 2");
  EXPECT_EQ(ErrorOf("t,a\nx,1,2\n"),
            "log.csv:2:1: row has 3 fields, the header has 2");
  EXPECT_EQ(ErrorOf("t,a,b\n\"x\",1\n"),
            "log.csv:2:1: row has 2 fields, the header has 3");
  EXPECT_EQ(ErrorOf("t\n1,2\n"),
            "log.csv:2:1: row has 2 fields, the header has 1");
  EXPECT_EQ(ErrorOf("t,a,b\n0,1,2,\n"),
            "log.csv:2:1: row has 4 fields, the header has 3");
  EXPECT_EQ(ErrorOf("t,a,b\n0,1,x\n"),
            "log.csv:2:5: cell 'x' of column 'b' is not a number");
}

// The file read from disk (whole, or in 16 MiB blocks with lines across the
// block ends) gives what the same text parsed in memory gives.
TEST(FlightLog, ReadFromDiskEqualsParseInMemory) {
  std::string small = "\xEF\xBB\xBF# comment\r\ntime;\"a b\";c\r\n";
  for (int r = 0; r < 300; ++r) {
    small += std::to_string(r * 0.04) + ";" + std::to_string(r * 1e-7 - 3) +
             ";" + (r % 7 ? std::to_string(1.0 / (r + 1)) : "nan") + "\r\n";
  }
  small += "12;13;14";  // no line end on the last line
  ExpectIdentical(ReadFlightLog(WriteLog("small.csv", small)),
                  ParseFlightLog(small, "small.csv"));
  // 17.6 MB: a second block, and the block boundary falls inside a line.
  std::string large = "t,x,y\n";
  char cell[64];
  for (int r = 0; large.size() < (size_t{17} << 20) + 123; ++r) {
    std::snprintf(cell, sizeof cell, "%d,%.17g,%.6g\n", r, r * 0.1 + 1e-9,
                  -r / 3.0);
    large += cell;
  }
  const FlightLog read = ReadFlightLog(WriteLog("large.csv", large));
  ExpectIdentical(read, ParseFlightLog(large, "large.csv"));
  EXPECT_GT(read.rows(), 500000u);
}

// A line longer than a block (a 17 MiB comment) grows the buffer.
TEST(FlightLog, ReadsALineLongerThanABlock) {
  const std::string text =
      "# " + std::string(size_t{17} << 20, 'x') + "\nt,a\n0,1\n0.5,2\n";
  const FlightLog log = ReadFlightLog(WriteLog("long_line.csv", text));
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.data[1][1], 2.0);
  EXPECT_EQ(log.line_of_row, (std::vector<int>{3, 4}));
}

// Duplicates are found wherever they are among many columns, and a header of
// exactly the column limit is read.
TEST(FlightLog, DuplicateColumnsAmongManyAndTheColumnLimit) {
  const std::string wide = Header(100000);
  const std::string row = "\n" + std::string(99999, ',') + "7\n";
  const FlightLog log = ParseFlightLog(wide + row, "log.csv");
  ASSERT_EQ(log.columns.size(), 100000u);
  EXPECT_EQ(log.columns[99999], "c99999");
  EXPECT_EQ(log.data[99999][0], 7.0);
  EXPECT_TRUE(std::isnan(log.data[0][0]));
  ReadLimits limits;
  limits.max_columns = 100001;
  EXPECT_EQ(ErrorOf(wide + ",c5" + row, limits),
            "log.csv:1:" + std::to_string(wide.size() + 2) +
                ": duplicate column 'c5' in the header");
  EXPECT_EQ(ErrorOf(wide + ",c100000" + row),
            "log.csv:1: the header has 100001 columns, over the limit of "
            "100000; raise it with FLIGHTID_MAX_COLUMNS=100001 in the "
            "environment (ReadLimits::max_columns in the library)");
}

TEST(FlightLog, ColumnLimitCountsFieldsNotQuotedDelimiters) {
  ReadLimits limits;
  limits.max_columns = 2;
  const FlightLog log =
      ParseFlightLog("\"t, s\",\"a;b,c\"\n0,1\n", "log.csv", limits);
  EXPECT_EQ(log.columns, (std::vector<std::string>{"t, s", "a;b,c"}));
  EXPECT_EQ(ErrorOf("t,a,b\n0,1,2\n", limits),
            "log.csv:1: the header has 3 columns, over the limit of 2; raise "
            "it with FLIGHTID_MAX_COLUMNS=3 in the environment "
            "(ReadLimits::max_columns in the library)");
}

TEST(FlightLog, RowLimitCountsDataRowsOnly) {
  ReadLimits limits;
  limits.max_rows = 2;
  EXPECT_EQ(
      ParseFlightLog("# c\nt,a\n0,1\n\n# c\n1,2\n", "log.csv", limits).rows(),
      2u);
  EXPECT_EQ(ErrorOf("t,a\n0,1\n# c\n1,2\n2,3\n", limits),
            "log.csv:5: more than 2 data rows, the limit; raise it with "
            "FLIGHTID_MAX_ROWS=20 in the environment (ReadLimits::max_rows in "
            "the library)");
}

TEST(FlightLog, LimitsFromTheEnvironment) {
  ::setenv("FLIGHTID_MAX_COLUMNS", "2", 1);
  const std::string message = MessageOf<InputError>(
      [] { ParseFlightLog("t,a,b\n0,1,2\n", "log.csv"); });
  ::unsetenv("FLIGHTID_MAX_COLUMNS");
  EXPECT_EQ(message,
            "log.csv:1: the header has 3 columns, over the limit of 2; raise "
            "it with FLIGHTID_MAX_COLUMNS=3 in the environment "
            "(ReadLimits::max_columns in the library)");
  EXPECT_EQ(ParseFlightLog("t,a,b\n0,1,2\n", "log.csv").columns.size(), 3u);
}

TEST(FlightLog, FileSizeLimitAndFilesThatAreNotRegular) {
  const std::string path = WriteLog("nine.csv", "t,a\n0,12\n");
  ReadLimits limits;
  limits.max_log_bytes = 8;
  EXPECT_EQ(MessageOf<InputError>([&] { ReadFlightLog(path, limits); }),
            path +
                ": the flight log is 9 bytes, over the limit of 8 bytes; raise "
                "it with FLIGHTID_MAX_LOG_BYTES=9 in the environment "
                "(ReadLimits::max_log_bytes in the library)");
  limits.max_log_bytes = 9;
  EXPECT_EQ(ReadFlightLog(path, limits).rows(), 1u);
  EXPECT_EQ(MessageOf<InputError>([] { ReadFlightLog("/dev/zero"); }),
            "/dev/zero: not a regular file (a character device); flightid "
            "reads its inputs only from regular files");
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(MessageOf<InputError>([&] { ReadFlightLog(dir); }),
            dir +
                ": not a regular file (a directory); flightid reads its "
                "inputs only from regular files");
  const std::string fifo = ::testing::TempDir() + "/flightid_log_fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(MessageOf<InputError>([&] { ReadFlightLog(fifo); }),
            fifo +
                ": not a regular file (a FIFO (named pipe)); flightid reads "
                "its inputs only from regular files");
  std::filesystem::remove(fifo);
  EXPECT_EQ(MessageOf<InputError>([&] { ReadFlightLog(dir + "/no.csv"); }),
            dir + "/no.csv: cannot open flight log for reading");
  EXPECT_EQ(
      MessageOf<InputError>([&] { ReadFlightLog(WriteLog("empty.csv", "")); }),
      WriteLog("empty.csv", "") +
          ": empty file: no header row of channel names");
}

// The columns are reserved for the rows the rest of the file can hold: many
// comment lines after a wide header do not reserve a row each per column.
TEST(FlightLog, ReservesNoMoreRowsThanTheBytesCanHold) {
  std::string text = Header(1000) + "\n";
  for (int i = 0; i < 100000; ++i) text += "#\n";
  text += std::string(999, ',') + "1\n";
  for (const FlightLog& log : {ParseFlightLog(text, "log.csv"),
                               ReadFlightLog(WriteLog("comments.csv", text))}) {
    ASSERT_EQ(log.rows(), 1u);
    // 201 kB left after the header, rows of at least 1000 bytes: 201 rows.
    EXPECT_LE(log.data[0].capacity(), text.size() / 1000 + 1);
  }
}

#if defined(__SANITIZE_ADDRESS__)
#define FLIGHTID_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLIGHTID_ASAN 1
#endif
#endif

// Parses `text` with the address space capped at 64 MiB above its current
// size; exits 0 after printing the InputError, 1 if nothing was thrown.
[[noreturn]] void ParseWithMemoryCap(const std::string& text) {
  long pages = 0;
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm || std::fscanf(statm, "%ld", &pages) != 1) std::exit(3);
  std::fclose(statm);
  const rlim_t cap = static_cast<rlim_t>(pages) * 4096 + (64 << 20);
  const rlimit limit{cap, cap};
  if (::setrlimit(RLIMIT_AS, &limit) != 0) std::exit(4);
  try {
    ParseFlightLog(text, "log.csv");
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::exit(0);
  }
  std::exit(1);
}

// Within the limits but beyond the memory of the process: an InputError, not
// std::bad_alloc. 2*10^7 rows need 240 MB, four times the cap.
TEST(FlightLog, OutOfMemoryIsAnInputError) {
#ifdef FLIGHTID_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the cap";
#else
  std::string text = "t\n";
  for (int i = 0; i < 20000000; ++i) text += "0\n";
  EXPECT_EXIT(ParseWithMemoryCap(text), ::testing::ExitedWithCode(0),
              "log.csv: not enough memory to read the flight log \\(38.1 MiB "
              "\\(40000002 bytes\\)\\)");
#endif
}

}  // namespace
}  // namespace flightid::io
