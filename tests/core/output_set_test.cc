#include "flightid/core/output_set.h"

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
#include "test_util.h"

namespace flightid {
namespace {

namespace fs = std::filesystem;
using testing::MessageOf;
using testing::ReadFile;

// A fresh folder of this test and process.
std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "output_set_" + name + "_" +
                          std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::set<std::string> Entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
  }
  return names;
}

void Put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

OutputSetOptions FitOptions() {
  OutputSetOptions o;
  o.command = "fit";
  o.flag = "--out";
  o.earlier_names = {"fit.json",    "estimates.csv", "timehistories.csv",
                     "report.html", "report.md",     "validation.json"};
  return o;
}

void WriteSet(const std::string& dir,
              const std::vector<std::pair<std::string, std::string>>& files,
              const OutputSetOptions& options = FitOptions()) {
  OutputFolder out(dir, options);
  for (const auto& [name, text] : files) out.Write(name, text);
  out.Commit();
}

// Runs f in a child process; its exit code is f's result.
pid_t Child(const std::function<int()>& f) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 1;
    try {
      code = f();
    } catch (...) {
      code = 99;
    }
    ::_exit(code);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 1000 + WTERMSIG(status);
  return -1;
}

// A pipe for "go on" between a test and its child.
struct Pipe {
  int fds[2];
  Pipe() { EXPECT_EQ(::pipe(fds), 0); }
  ~Pipe() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
  void Send() { EXPECT_EQ(::write(fds[1], "x", 1), 1); }
  bool Receive() {
    char c;
    return ::read(fds[0], &c, 1) == 1;
  }
};

// The set's file names as its record lists them.
std::set<std::string> RecordNames(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& f : OpenOutputFolder(dir).files) names.insert(f.name);
  return names;
}

// The two schemes of Commit(): RENAME_EXCHANGE and the two renames.
class OutputFolderScheme : public ::testing::TestWithParam<bool> {
 protected:
  OutputSetOptions Options() const {
    OutputSetOptions o = FitOptions();
    o.use_exchange = GetParam();
    return o;
  }
};

TEST_P(OutputFolderScheme, CommitMakesTheSetVisibleWithItsRecord) {
  const std::string parent = Fresh("commit");
  const std::string dir = parent + "/fit";
  {
    OutputFolder out(dir, Options());
    out.Write("fit.json", "{}\n");
    out.Write("estimates.csv", "name,value\nMq,-1.2\n");
    // Staged, not visible: the folder does not exist before Commit().
    EXPECT_FALSE(fs::exists(dir));
    EXPECT_EQ(ReadFile(out.staging_path() + "/fit.json"), "{}\n");
    out.Commit();
  }
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "{}\n");
  EXPECT_EQ(Entries(dir), (std::set<std::string>{".flightid-set",
                                                 "estimates.csv", "fit.json"}));
  const OutputSetRecord record = OpenOutputFolder(dir, {"fit.json"}, true);
  EXPECT_EQ(record.command, "fit");
  ASSERT_EQ(record.files.size(), 2u);
  EXPECT_EQ(record.files[0].name, "estimates.csv");
  EXPECT_EQ(record.files[0].size, 19u);
  EXPECT_EQ(record.files[1].sha256,  // SHA-256 of "{}\n"
            "ca3d163bab055381827226140568f3bef7eaac187cebd76878e0b63e9e442356");
  // No staging folder, old set or lock file is left in the parent.
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
}

TEST_P(OutputFolderScheme, ReplacingTakesTheWholeOldSetAway) {
  const std::string parent = Fresh("replace");
  const std::string dir = parent + "/fit";
  WriteSet(dir,
           {{"fit.json", "old\n"},
            {"report.html", "old\n"},
            {"validation.json", "old\n"}},
           Options());
  ::chmod(dir.c_str(), 0750);
  WriteSet(dir, {{"fit.json", "new\n"}, {"estimates.csv", "new\n"}}, Options());
  // The earlier report and validation do not survive beside new results.
  EXPECT_EQ(Entries(dir), (std::set<std::string>{".flightid-set",
                                                 "estimates.csv", "fit.json"}));
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "new\n");
  EXPECT_EQ(RecordNames(dir),
            (std::set<std::string>{"estimates.csv", "fit.json"}));
  EXPECT_EQ(
      fs::status(dir).permissions() & fs::perms::all,
      fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
}

TEST_P(OutputFolderScheme, AbortLeavesTheOldSetIntactAndNoTemporaries) {
  const std::string parent = Fresh("abort");
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "old\n"}, {"estimates.csv", "old\n"}}, Options());
  {
    OutputFolder out(dir, Options());
    out.Write("fit.json", "new\n");
    out.Write("timehistories.csv", std::string(1 << 20, 'x'));
  }  // no Commit()
  EXPECT_THROW(
      {
        OutputFolder out(dir, Options());
        out.Write("fit.json", "new\n");
        throw InputError("the fit failed half way");
      },
      InputError);
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "old\n");
  EXPECT_EQ(Entries(dir), (std::set<std::string>{".flightid-set",
                                                 "estimates.csv", "fit.json"}));
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
  // A fresh folder that is aborted is not created.
  { OutputFolder out(parent + "/never", Options()); }
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
}

INSTANTIATE_TEST_SUITE_P(Schemes,
                         OutputFolderScheme,
                         ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "Exchange" : "TwoRenames";
                         });

TEST(OutputFolder, ExchangeIsUsedWhereTheFileSystemHasIt) {
  // ext4 and tmpfs support RENAME_EXCHANGE: after the commit the old set's
  // folder (under the staging name) is gone and the folder's inode is the
  // staging folder's.
  const std::string parent = Fresh("exchange");
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "1\n"}});
  struct stat before, staged, after;
  ASSERT_EQ(::stat(dir.c_str(), &before), 0);
  OutputFolder out(dir, FitOptions());
  ASSERT_EQ(::stat(out.staging_path().c_str(), &staged), 0);
  out.Write("fit.json", "2\n");
  out.Commit();
  ASSERT_EQ(::stat(dir.c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, staged.st_ino);
  EXPECT_NE(after.st_ino, before.st_ino);
}

TEST(OutputFolder, RefusesAFolderWithFilesFlightidDidNotWrite) {
  const std::string parent = Fresh("foreign");
  const std::string dir = parent + "/results";
  WriteSet(dir, {{"fit.json", "old\n"}});
  Put(dir + "/notes.txt", "mine\n");
  const std::string message =
      MessageOf<InputError>([&] { OutputFolder out(dir, FitOptions()); });
  EXPECT_NE(message.find("--out=" + dir +
                         ": holds files flightid did not write (notes.txt)"),
            std::string::npos)
      << message;
  EXPECT_EQ(ReadFile(dir + "/notes.txt"), "mine\n");
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "old\n");
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"results"}));
  // A folder of someone else's files, without a record, likewise.
  const std::string theirs = parent + "/theirs";
  fs::create_directories(theirs + "/data");
  Put(theirs + "/fit.json", "theirs\n");
  const std::string second =
      MessageOf<InputError>([&] { OutputFolder out(theirs, FitOptions()); });
  EXPECT_NE(second.find("did not write (data)"), std::string::npos) << second;
  EXPECT_EQ(ReadFile(theirs + "/fit.json"), "theirs\n");
  // An empty folder is taken.
  fs::create_directories(parent + "/empty");
  WriteSet(parent + "/empty", {{"fit.json", "new\n"}});
  EXPECT_EQ(ReadFile(parent + "/empty/fit.json"), "new\n");
}

TEST(OutputFolder, ReplacesTheFolderOfAFlightidThatWroteNoRecord) {
  // The folders of the flightid before output sets: known names and the
  // temporaries NAME.tmp-PID of dead processes (the 54 MB half
  // timehistories.csv).
  const std::string parent = Fresh("earlier");
  const std::string dir = parent + "/fit";
  fs::create_directories(dir);
  Put(dir + "/fit.json", "old\n");
  Put(dir + "/report.html", "old\n");
  const pid_t dead = Child([] { return 0; });
  Wait(dead);
  Put(dir + "/timehistories.csv.tmp-" + std::to_string(dead), "half");
  WriteSet(dir, {{"fit.json", "new\n"}});
  EXPECT_EQ(Entries(dir), (std::set<std::string>{".flightid-set", "fit.json"}));
  // The temporary of a live process is not flightid's to remove.
  fs::remove_all(dir);
  fs::create_directories(dir);
  Put(dir + "/fit.json.tmp-" + std::to_string(::getpid()), "live");
  EXPECT_NE(MessageOf<InputError>([&] {
              OutputFolder out(dir, FitOptions());
            }).find("did not write (fit.json.tmp-"),
            std::string::npos);
}

TEST(OutputFolder, RefusesAnOutputThatIsNotAFolder) {
  const std::string parent = Fresh("notafolder");
  Put(parent + "/file", "x\n");
  ASSERT_EQ(::mkfifo((parent + "/fifo").c_str(), 0600), 0);
  EXPECT_NE(
      MessageOf<InputError>([&] {
        OutputFolder out(parent + "/file", FitOptions());
      }).find("--out=" + parent + "/file: is a regular file, not a folder"),
      std::string::npos);
  EXPECT_NE(MessageOf<InputError>([&] {
              OutputFolder out(parent + "/fifo", FitOptions());
            }).find("is a FIFO (named pipe), not a folder"),
            std::string::npos);
  EXPECT_EQ(ReadFile(parent + "/file"), "x\n");
  EXPECT_TRUE(fs::is_fifo(parent + "/fifo"));
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fifo", "file"}));
}

TEST(OutputFiles, RefusesDevicesFifosSocketsAndFolders) {
  const std::string parent = Fresh("special");
  ASSERT_EQ(::mkfifo((parent + "/fifo").c_str(), 0600), 0);
  fs::create_directories(parent + "/folder");
  const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string socket_path = parent + "/socket";
  std::strncpy(address.sun_path, socket_path.c_str(),
               sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&address), sizeof address),
            0);
  fs::create_symlink("/dev/null", parent + "/to_null");
  const std::set<std::string> before = Entries(parent);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/null", "is a character device, not a regular file"},
      {parent + "/to_null", "is a character device, not a regular file"},
      {parent + "/fifo", "is a FIFO (named pipe), not a regular file"},
      {parent + "/socket", "is a socket, not a regular file"},
      {parent + "/folder", "is a folder, not a regular file"},
      {parent + "/folder/", "names a folder"},
  };
  for (const auto& [path, why] : cases) {
    const std::string message = MessageOf<InputError>([&, p = path] {
      OutputFiles out({{p, "--html"}}, OutputSetOptions());
    });
    EXPECT_NE(message.find("--html=" + path + ": " + why), std::string::npos)
        << path << ": " << message;
    EXPECT_NE(message.find("choose a file path"), std::string::npos) << message;
  }
  EXPECT_EQ(Entries(parent), before);  // nothing written, nothing replaced
  EXPECT_TRUE(fs::is_fifo(parent + "/fifo"));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  ::close(sock);
}

TEST(OutputFiles, RefusesAnOutputThatIsAnInput) {
  const std::string parent = Fresh("input");
  Put(parent + "/x.csv", "input\n");
  fs::create_symlink(parent + "/x.csv", parent + "/link.csv");
  fs::create_hard_link(parent + "/x.csv", parent + "/hard.csv");
  OutputSetOptions options;
  options.command = "simulate";
  options.inputs = {parent + "/x.csv"};
  for (const std::string& output :
       {parent + "/x.csv", parent + "/link.csv", parent + "/hard.csv",
        parent + "/./x.csv",
        parent + "/../" + fs::path(parent).filename().string() + "/x.csv"}) {
    const std::string message = MessageOf<InputError>([&] {
      OutputFiles out({{output, "--log"}}, options);
    });
    EXPECT_NE(message.find("--log=" + output + ": is the input " + parent +
                           "/x.csv (the same file)"),
              std::string::npos)
        << message;
  }
  // Relative names: ./x.csv against x.csv, from the folder.
  const fs::path cwd = fs::current_path();
  fs::current_path(parent);
  options.inputs = {"x.csv"};
  const std::string message = MessageOf<InputError>([&] {
    OutputFiles out({{"./x.csv", "--log"}}, options);
  });
  options.inputs = {"./link.csv"};
  const std::string through_link = MessageOf<InputError>([&] {
    OutputFiles out({{"x.csv", "--log"}}, options);
  });
  fs::current_path(cwd);
  EXPECT_NE(
      message.find(
          "--log=./x.csv: is the input x.csv (the same file); choose another "
          "output path"),
      std::string::npos)
      << message;
  EXPECT_NE(through_link.find("--log=x.csv: is the input ./link.csv"),
            std::string::npos)
      << through_link;
  EXPECT_EQ(ReadFile(parent + "/x.csv"), "input\n");
  EXPECT_EQ(Entries(parent),
            (std::set<std::string>{"hard.csv", "link.csv", "x.csv"}));
}

TEST(OutputFolder, RefusesAFolderThatIsOrHoldsAnInput) {
  const std::string parent = Fresh("folderinput");
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "old\n"}});
  Put(parent + "/experiment.yaml", "x\n");
  OutputSetOptions options = FitOptions();
  options.inputs = {dir};
  EXPECT_NE(MessageOf<InputError>([&] {
              OutputFolder out(dir, options);
            }).find("is the input " + dir + " (the same folder)"),
            std::string::npos);
  options.inputs = {dir + "/fit.json"};
  EXPECT_NE(MessageOf<InputError>([&] { OutputFolder out(dir, options); })
                .find("holds the input " + dir +
                      "/fit.json, which replacing the folder "
                      "would delete"),
            std::string::npos);
  options.inputs = {dir};
  EXPECT_NE(MessageOf<InputError>([&] {
              OutputFolder out(dir + "/sub", options);
            }).find("lies inside the input folder " + dir),
            std::string::npos);
  // Through a symbolic link to the folder.
  fs::create_symlink(dir, parent + "/link");
  options.inputs = {parent + "/link/fit.json"};
  EXPECT_NE(MessageOf<InputError>([&] {
              OutputFolder out(dir, options);
            }).find("holds the input"),
            std::string::npos);
  // The current folder (`--out=.`), whose replacement would leave the
  // process in a removed folder.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const std::string here =
      MessageOf<InputError>([&] { OutputFolder out(".", FitOptions()); });
  fs::current_path(cwd);
  EXPECT_NE(here.find("--out=.: is the current folder or holds it"),
            std::string::npos)
      << here;
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "old\n");
  EXPECT_EQ(Entries(parent),
            (std::set<std::string>{"experiment.yaml", "fit", "link"}));
}

TEST(OutputFolder, AmendKeepsChosenFilesOfTheSet) {
  // `validate` adds validation.json to a fit's folder, reading its fit.json;
  // the report made before is dropped.
  const std::string parent = Fresh("amend");
  const std::string dir = parent + "/fit";
  WriteSet(dir, {{"fit.json", "fit\n"},
                 {"estimates.csv", "estimates\n"},
                 {"report.html", "report\n"}});
  struct stat fit_before;
  ASSERT_EQ(::stat((dir + "/fit.json").c_str(), &fit_before), 0);
  OutputSetOptions options = FitOptions();
  options.command = "validate";
  options.flag = "--estimates";
  options.inputs = {dir, dir + "/fit.json"};
  {
    OutputFolder out(dir, options, OutputFolder::Mode::kAmend);
    EXPECT_EQ(
        out.existing_files(),
        (std::vector<std::string>{"estimates.csv", "fit.json", "report.html"}));
    EXPECT_THROW(out.Write("fit.json", "replaced\n"), InputError);
    EXPECT_THROW(out.Drop("fit.json"), InputError);
    out.Drop("report.html");
    out.Write("validation.json", "validation\n");
    out.Commit();
  }
  EXPECT_EQ(
      RecordNames(dir),
      (std::set<std::string>{"estimates.csv", "fit.json", "validation.json"}));
  EXPECT_EQ(Entries(dir),
            (std::set<std::string>{".flightid-set", "estimates.csv", "fit.json",
                                   "validation.json"}));
  EXPECT_EQ(ReadFile(dir + "/fit.json"), "fit\n");
  struct stat fit_after;
  ASSERT_EQ(::stat((dir + "/fit.json").c_str(), &fit_after), 0);
  EXPECT_EQ(fit_after.st_ino, fit_before.st_ino);  // carried by a hard link
  OpenOutputFolder(dir, {"validation.json"}, true);
  EXPECT_EQ(Entries(parent), (std::set<std::string>{"fit"}));
}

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
