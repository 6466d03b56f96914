// Output sets (lib/flightid/core/output_set.h), part 1: a set made visible
// whole with its record by either scheme of Commit(), replaced whole, left
// intact by an abort; the folders and files it refuses; amending a set. Part
// 2 (output_set_writers_test.cc): single files, signals, a second writer,
// the sweep of dead writers, reading a set back, the record.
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
#include "output_set_test_util.h"
#include "test_util.h"

namespace flightid {
namespace {

using namespace output_set_test;  // NOLINT(build/namespaces): fs, helpers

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

}  // namespace
}  // namespace flightid
