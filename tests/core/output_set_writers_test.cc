// Output sets (lib/flightid/core/output_set.h), part 2: single files through
// the same checks, the temporaries a signal or a dead writer leaves, a second
// writer refused, the sweep of stale locks and stagings, an old set put back,
// reading a set back, the record's round trip. Part 1: output_set_test.cc.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "output_set_test_util.h"
#include "test_util.h"

namespace flightid {
namespace {

using namespace output_set_test;  // NOLINT(build/namespaces): fs, helpers

TEST(OutputFiles, WritesSingleFilesThroughTheSameChecks) {
  const std::string parent = Fresh("files");
  Put(parent + "/report.html", "old\n");
  ::chmod((parent + "/report.html").c_str(), 0640);
  fs::create_symlink(parent + "/report.html", parent + "/latest.html");
  {
    OutputFiles out(
        {{parent + "/latest.html", "--html"}, {parent + "/sub/report.md", ""}},
        OutputSetOptions());
    out.Write(parent + "/latest.html", "new\n");
    out.Write(parent + "/sub/report.md", "md\n");
    out.Commit();
  }
  // Written through the link, which stays a link; the mode is kept.
  EXPECT_TRUE(fs::is_symlink(parent + "/latest.html"));
  EXPECT_EQ(ReadFile(parent + "/report.html"), "new\n");
  EXPECT_EQ(
      fs::status(parent + "/report.html").permissions() & fs::perms::all,
      fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(ReadFile(parent + "/sub/report.md"), "md\n");
  EXPECT_EQ(Entries(parent),
            (std::set<std::string>{"latest.html", "report.html", "sub"}));
  // Aborted: nothing replaced, no temporary.
  {
    OutputFiles out({{parent + "/report.html", "--html"}}, OutputSetOptions());
    out.Write(parent + "/report.html", "never\n");
  }
  EXPECT_EQ(ReadFile(parent + "/report.html"), "new\n");
  EXPECT_EQ(Entries(parent),
            (std::set<std::string>{"latest.html", "report.html", "sub"}));
  // A single file is not put into a flightid output folder behind its set.
  WriteSet(parent + "/fit", {{"fit.json", "{}\n"}});
  EXPECT_NE(
      MessageOf<InputError>([&] {
        OutputFiles out({{parent + "/fit/report.html", "--html"}},
                        OutputSetOptions());
      }).find("lies inside the flightid output folder " + parent + "/fit"),
      std::string::npos);
}

TEST(OutputFiles, RemovesTheTemporariesOfTheFlightidBeforeLocks) {
  const std::string parent = Fresh("legacy");
  const pid_t dead = Child([] { return 0; });
  Wait(dead);
  Put(parent + "/summary.csv.tmp-" + std::to_string(dead), "half");
  Put(parent + "/other.csv.tmp-" + std::to_string(dead), "not ours to judge");
  WriteFilesAtomically({{parent + "/summary.csv", "all\n"}});
  EXPECT_EQ(Entries(parent),
            (std::set<std::string>{"other.csv.tmp-" + std::to_string(dead),
                                   "summary.csv"}));
}

TEST(OutputFiles, ASigtermRemovesTheTemporariesAndEndsTheProcess) {
  const std::string parent = Fresh("sigterm");
  Put(parent + "/x.csv", "old\n");
  Pipe ready;
  const pid_t child = Child([&] {
    OutputFiles out({{parent + "/x.csv", "--log"}, {parent + "/y.csv", ""}},
                    OutputSetOptions());
    out.Write(parent + "/x.csv", std::string(1 << 20, 'n'));
    ready.Send();
    for (;;) ::pause();
    return 0;
  });
  ASSERT_TRUE(ready.Receive());
  EXPECT_EQ(Entries(parent).size(), 4u);  // x.csv, its temporary, two locks
  ::kill(child, SIGTERM);
  EXPECT_EQ(Wait(child), 1000 + SIGTERM);  // ended by the same signal
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"x.csv"}));
  EXPECT_EQ(ReadFile(parent + "/x.csv"), "old\n");
}

TEST(OutputFolder, ASecondWriterIsRefusedAtOnce) {
  const std::string parent = Fresh("lock");
  const std::string dir = parent + "/fit";
  OutputSetOptions options = FitOptions();
  {
    OutputFolder first(dir, options);
    const pid_t me = ::getpid();
    // Another process: refused at once, naming this one.
    const pid_t child = Child([&] {
      const auto start = std::chrono::steady_clock::now();
      const std::string message =
          MessageOf<InputError>([&] { OutputFolder second(dir, options); });
      const double seconds = std::chrono::duration<double>(
                                 std::chrono::steady_clock::now() - start)
                                 .count();
      const bool named =
          message.rfind("--out=" + dir + " is being written by process " +
                            std::to_string(me) + " (flightid fit, started ",
                        0) == 0 &&
          message.find("); wait for it or choose another folder") !=
              std::string::npos;
      if (!named) std::fprintf(stderr, "message: %s\n", message.c_str());
      return named && seconds < 0.5 ? 0 : 1;
    });
    EXPECT_EQ(Wait(child), 0);
    // The same process (another thread of `batch`): refused too.
    EXPECT_NE(MessageOf<InputError>([&] {
                OutputFolder second(dir, options);
              }).find("(flightid fit, started "),
              std::string::npos);
    first.Write("fit.json", "first\n");
    first.Commit();
  }
  // And the other way round: a writer in a child holds the folder.
  Pipe ready, done;
  const pid_t child = Child([&] {
    OutputFolder held(dir, options);
    ready.Send();
    done.Receive();
    held.Write("fit.json", "child\n");
    held.Commit();
    return 0;
  });
  ASSERT_TRUE(ready.Receive());
  EXPECT_NE(MessageOf<InputError>([&] {
              OutputFolder second(dir, options);
            }).find("is being written by process " + std::to_string(child)),
            std::string::npos);
  done.Send();
  EXPECT_EQ(Wait(child), 0);
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "child\n");
  WriteSet(dir, {{"fit.json", "after\n"}});  // free again
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
}

TEST(OutputFolder, AStaleLockAndTheStagingOfADeadWriterAreSwept) {
  const std::string parent = Fresh("stale");
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "old\n"}});
  // A writer killed with SIGKILL half way: its lock file and staging folder
  // stay behind.
  const pid_t killed = Child([&] {
    OutputFolder out(dir, FitOptions());
    out.Write("fit.json", "half\n");
    ::raise(SIGKILL);
    return 0;
  });
  EXPECT_EQ(Wait(killed), 1000 + SIGKILL);
  const std::set<std::string> left = Entries(parent);
  EXPECT_EQ(left.count(".fit.flightid-lock"), 1u);
  EXPECT_EQ(left.size(), 3u);  // fit, the lock, the staging folder
  const auto start = std::chrono::steady_clock::now();
  {
    OutputFolder out(dir, FitOptions());
    EXPECT_LT(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count(),
        0.5);
    // The dead writer's staging folder is gone; this writer's is there.
    std::set<std::string> now = Entries(parent);
    now.erase("fit");
    now.erase(".fit.flightid-lock");
    ASSERT_EQ(now.size(), 1u);
    EXPECT_EQ("/" + *now.begin(),
              "/" + fs::path(out.staging_path()).filename().string());
  }
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "old\n");
}

TEST(OutputFolder, TheSweepLeavesALiveWritersStaging) {
  const std::string parent = Fresh("live");
  Pipe ready, done;
  const pid_t child = Child([&] {
    OutputFolder out(parent + "/a", FitOptions());
    out.Write("fit.json", "a\n");
    ready.Send();
    done.Receive();
    out.Commit();
    return 0;
  });
  ASSERT_TRUE(ready.Receive());
  std::set<std::string> before = Entries(parent);
  ASSERT_EQ(before.size(), 2u);  // a's lock and staging folder
  WriteSet(parent + "/b", {{"fit.json", "b\n"}});  // sweeps the parent
  std::set<std::string> after = Entries(parent);
  after.erase("b");
  EXPECT_EQ(after, before);
  done.Send();
  EXPECT_EQ(Wait(child), 0);
  EXPECT_EQ(ReadFile(parent + "/a/fit.json"), "a\n");
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"a", "b"}));
}

TEST(OutputFolder, AnOldSetMovedAsideByAKilledWriterIsPutBack) {
  // The two-rename scheme killed between its renames: the folder is missing,
  // its set is under .NAME.flightid-old-PID-RANDOM.
  const std::string parent = Fresh("putback");
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "old\n"}});
  const std::string aside = parent + "/.fit.flightid-old-99999999-0badcafe";
  ASSERT_EQ(::rename(dir.c_str(), aside.c_str()), 0);
  EXPECT_NE(MessageOf<InputError>([&] {
              OpenOutputFolder(dir);
            }).find("is being replaced"),
            std::string::npos);
  { OutputFolder out(dir, FitOptions()); }  // starts (puts it back), aborts
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "old\n");
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
  OpenOutputFolder(dir, {"fit.json"}, true);
}

TEST(OutputFolderReader, SaysWhatIsWrongWithAFolder) {
  const std::string parent = Fresh("reader");
  EXPECT_NE(MessageOf<InputError>([&] {
              OpenOutputFolder(parent + "/none");
            }).find("no such folder"),
            std::string::npos);
  // Foreign, and half written by the flightid before output sets.
  fs::create_directories(parent + "/foreign");
  Put(parent + "/foreign/fit.json", "{}\n");
  EXPECT_NE(
      MessageOf<InputError>([&] { OpenOutputFolder(parent + "/foreign"); })
          .find("is not a complete flightid output folder: it has no "
                ".flightid-set "
                "record (written by another program"),
      std::string::npos);
  Put(parent + "/foreign/timehistories.csv.tmp-4242", "half");
  EXPECT_NE(
      MessageOf<InputError>([&] {
        OpenOutputFolder(parent + "/foreign");
      }).find("holds timehistories.csv.tmp-4242, left by an interrupted run"),
      std::string::npos);
  // A set whose files were changed or removed afterwards.
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "{\"a\": 1}\n"}, {"estimates.csv", "x\n"}});
  OutputFolderReader reader(dir, {"fit.json"});
  EXPECT_EQ(reader.ReadFile("fit.json"), "{\"a\": 1}\n");
  EXPECT_NE(
      MessageOf<InputError>([&] { OpenOutputFolder(dir, {"validation.json"}); })
          .find("has no validation.json (its set, written by flightid fit: "
                "estimates.csv, fit.json)"),
      std::string::npos);
  Put(dir + "/fit.json", "{\"a\": 2}\n");  // same size, other bytes
  EXPECT_NE(MessageOf<InputError>([&] {
              reader.ReadFile("fit.json");
            }).find("is not the file its set's record lists"),
            std::string::npos);
  EXPECT_NE(MessageOf<InputError>([&] {
              OpenOutputFolder(dir, {}, true);
            }).find("is not the file its set's record lists"),
            std::string::npos);
  Put(dir + "/fit.json", "{}\n");
  EXPECT_NE(MessageOf<InputError>([&] {
              OpenOutputFolder(dir);
            }).find("fit.json has 3 bytes, its record says 9"),
            std::string::npos);
  fs::remove(dir + "/estimates.csv");
  EXPECT_NE(MessageOf<InputError>([&] {
              OpenOutputFolder(dir);
            }).find("is incomplete: estimates.csv of its set is missing"),
            std::string::npos);
}

TEST(OutputSetRecord, RoundTripsAndRefusesDamage) {
  OutputSetRecord record;
  record.command = "fit";
  record.written = "2026-01-31 14:02:11 by process 1234";
  record.files = {{"a b.csv", 12, std::string(64, 'a')},
                  {"fit.json", 3, std::string(64, '0')}};
  OutputSetRecord parsed;
  std::string why;
  ASSERT_TRUE(OutputSetRecord::Parse(record.ToText(), &parsed, &why)) << why;
  EXPECT_EQ(parsed.ToText(), record.ToText());
  std::string cut = record.ToText();
  cut.resize(cut.rfind("end"));
  EXPECT_FALSE(OutputSetRecord::Parse(cut, &parsed, &why));
  EXPECT_NE(why.find("no end line"), std::string::npos) << why;
  std::string bad = record.ToText();
  bad.replace(bad.find("aaaa"), 1, "g");
  EXPECT_FALSE(OutputSetRecord::Parse(bad, &parsed, &why));
  EXPECT_NE(why.find("line 4: the SHA-256"), std::string::npos) << why;
  EXPECT_FALSE(OutputSetRecord::Parse("", &parsed, &why));
}

TEST(OutputFolder, RefusesNamesThatAreNotPlainFiles) {
  const std::string parent = Fresh("names");
  OutputFolder out(parent + "/fit", FitOptions());
  EXPECT_THROW(out.Write("../escape", "x"), InputError);
  EXPECT_THROW(out.Write(".flightid-set", "x"), InputError);
  EXPECT_THROW(out.Write("", "x"), InputError);
}

}  // namespace
}  // namespace flightid
