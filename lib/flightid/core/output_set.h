// An output set is one transaction: the files a command writes appear together
// or not at all, a second writer of the same output is refused, an interrupted
// run leaves nothing behind, and an output that is not a plain file (a device,
// a FIFO) or that is one of the command's inputs is refused before anything is
// written.
//
// An output folder (`flightid fit --out=DIR`):
//   1. OutputFolder's constructor resolves DIR (through symbolic links),
//      refuses what must not be replaced (below), takes the lock
//      PARENT/.DIR.flightid-lock (flock(2); its text names the process and
//      when it started, for the refusal of a second writer; a lock of a dead
//      process does not block, flock ends with its holder; the file exists
//      while its holder writes and is unlinked before it lets go), sweeps
//      PARENT (below) and creates the private staging folder
//      PARENT/.DIR.flightid-stage-PID-RANDOM in the same file system (with
//      DIR's permissions when DIR exists).
//   2. Write() puts each file in the staging folder (written, its write-back
//      started; Commit() fsyncs it before anything else).
//   3. Commit() writes the set's record DIR/.flightid-set last (format
//      below: every file with its size and SHA-256), fsyncs, and makes the set
//      visible in one step: rename(2) when DIR does not exist, otherwise
//      renameat2(RENAME_EXCHANGE) of the staging folder with DIR (Linux 3.15,
//      glibc 2.28), after which the staging name holds the old set, which is
//      removed. Where the file system refuses the exchange (EINVAL, ENOSYS,
//      EOPNOTSUPP: some network and FUSE file systems),
//      DIR is renamed to PARENT/.DIR.flightid-old-PID-RANDOM and the staging
//      folder to DIR: between the two renames DIR is absent (a reader is told
//      it is being replaced), never mixed; a writer killed between them leaves
//      the old set under the old- name, and the next writer of DIR renames it
//      back before it starts (the commit point is the second rename).
//   Without Commit() (an exception, an early return) the destructor removes
//   the staging folder: DIR keeps its old set, untouched.
//
// What DIR may hold before it is replaced: the files of its record (the set a
// flightid command wrote) or, without a record, only the names of
// OutputSetOptions::earlier_names (the folder of a flightid that wrote no
// record) and that flightid's temporaries NAME.tmp-PID of dead processes, or
// nothing. Anything else is a file flightid did not write: the folder is
// refused, naming it, and nothing is deleted. The old set goes as a whole: an
// earlier validation.json or report.html does not survive beside new results
// (Mode::kAmend carries chosen files of the old set into the new one). Before
// the old set's folder is removed, only the names it was known to hold are
// unlinked; should something else have appeared in it meanwhile, that folder
// is kept beside DIR as DIR.kept-YYYYMMDD-HHMMSS.
//
// Single files (`--html=report.html`, `--log=x.csv`): OutputFiles writes each
// to PARENT/.NAME.flightid-tmp-PID-RANDOM beside it and renames it into place
// (rename(2) is atomic), under the same lock, refusals, sweep and signal
// cleanup. A symbolic link is written through (the link stays), and a file
// that is replaced keeps its permissions. Several files in different folders
// are renamed one after another (a SIGINT waits for the last rename; only
// SIGKILL can fall between two).
//
// Refusals (InputError, one line naming the path and what to do; nothing is
// written): an output that exists and is not what it should be (a device, a
// FIFO, a socket, a folder where a file is expected, a file where a folder
// is); an output that is one of OutputSetOptions::inputs (same device and
// inode: through symbolic links, hard links, `./x` and `x`), an output folder
// that is or holds an input, or lies inside an input folder; a single file
// placed inside a flightid output folder (its set is written as a whole); an
// output folder that is the current folder or holds it; a second writer of
// the same output (refused at once when its holder is alive; a lock held for
// a moment by another writer's sweep is waited for, up to a second).
//
// Sweep: every writer, before it starts, removes from its parent folder the
// staging folders, old sets and temporaries of writers that are gone: those
// whose lock it can take (a live writer holds its lock until its temporaries
// are gone, so a live process's staging is never removed). SIGINT, SIGTERM and
// SIGHUP remove the temporaries of the interrupted process at once
// (cleanup_on_signal.h) and end it with the same signal.
//
// The record DIR/.flightid-set, text, "\n"-terminated lines:
//   flightid output set 1
//   command fit
//   written 2026-01-31 14:02:11 by process 1234
//   file <sha256 hex> <size in bytes> <name>      (one per file, sorted)
//   end <number of files>
// Readers open a folder with OpenOutputFolder(), which refuses a folder
// without a record (foreign, or half-written by a flightid that wrote none)
// and one whose files do not match it.
//
// Thread safety: separate objects may be used from separate threads (`batch`
// writes many folders at once); one object is not to be shared.
//
// A command, e.g. `flightid fit experiment.yaml --out=DIR --report`:
//
//   OutputSetOptions o;
//   o.command = "fit";
//   o.flag = "--out";
//   o.inputs = {experiment_file, model_file, log_file};  // all it reads
//   o.earlier_names = {"fit.json", "estimates.csv", "timehistories.csv",
//                      "report.html", "report.md", "validation.json",
//                      "prediction.json"};
//   OutputFolder out(dir, o);  // before the fit: a refusal costs nothing
//   ... fit ...
//   out.Write("estimates.csv", EstimatesCsv(summary));
//   out.Write("fit.json", FitJson(experiment, summary));
//   out.Write("timehistories.csv", TimeHistoriesCsv(experiment, summary));
//   // The report read from the staged files (it should then show DIR, not
//   // the staging folder's name, as the folder it describes).
//   const auto report = BuildIdentificationReport(out.staging_path());
//   out.Write("report.html", report.html);
//   out.Write("report.md", report.markdown);
//   out.Commit();  // all five appear at once, an earlier validation.json goes
//
// `flightid validate --estimates=DIR` amends the set instead (as do
// `predict`, adding prediction.json, and `report DIR`, rewriting the report):
//   OutputFolder out(dir, o, OutputFolder::Mode::kAmend);
//   out.Drop("report.html"); out.Drop("report.md");  // they predate it
//   out.Write("validation.json", json); out.Commit();
// and a reader checks the folder first:
//   OutputFolderReader in(dir, {"fit.json"});  // InputError: not complete
//   const std::string fit_json = in.ReadFile("fit.json");
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace flightid {

struct OutputSetOptions {
  // The command that writes, e.g. "fit": in the lock file, the record and the
  // refusal of a second writer ("... process 1234 (flightid fit, started
  // ...)").
  std::string command;
  // The flag the user named the output with, e.g. "--out": messages then say
  // "--out=DIR". Empty: messages name the path alone.
  std::string flag;
  // Files and folders the command reads (as given; missing ones are
  // ignored). An output may not be, hold, or lie inside one of them, nor
  // inside any file the process has read (inputs_read.h), listed or not.
  std::vector<std::string> inputs;
  // Names a folder without a record may hold and still be replaced as the
  // output of an earlier flightid, e.g. {"fit.json", "estimates.csv",
  // "timehistories.csv", "report.html", "report.md", "validation.json"}.
  std::vector<std::string> earlier_names;
  // fsync files and folders before they become visible (power-loss
  // durability). The visibility guarantees above hold either way.
  bool sync = true;
  // false: the two-rename scheme even where RENAME_EXCHANGE works (the scheme
  // used where the file system refuses it; for tests).
  bool use_exchange = true;
};

// The transaction of one output folder (see the top of this file).
class OutputFolder {
 public:
  enum class Mode {
    // The new set is what Write() puts in; the old set goes as a whole.
    kReplace,
    // The new set is the old one, less the files Drop() names, with the
    // files Write() puts in (e.g. `validate` adding validation.json to a
    // fit's folder). Inputs inside DIR are then allowed when they are files
    // of the old set that are neither dropped nor rewritten.
    kAmend,
  };

  // Refuses, locks and sweeps (InputError: nothing written); creates missing
  // parent folders.
  OutputFolder(const std::string& dir,
               const OutputSetOptions& options,
               Mode mode = Mode::kReplace);
  // Without Commit(): the staging folder is removed, DIR is untouched.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Writes `name` (a plain file name: no '/', not starting with '.') into the
  // staging folder now. Writing a name twice replaces the first contents.
  void Write(const std::string& name, std::string_view contents);
  // kAmend: leaves `name` of the old set out of the new set.
  void Drop(const std::string& name);
  // Makes the new set visible in one step and removes the old one. InputError
  // when the set cannot be made visible (the old set then stays as it was).
  void Commit();

  // The folder as resolved (absolute, symbolic links followed).
  const std::string& path() const { return dir_; }
  // The staging folder, for a step that reads the files written so far by
  // path (e.g. a report built from the staged fit.json) before Commit().
  const std::string& staging_path() const { return staging_; }
  // The files of the set DIR holds now (its record, or the earlier_names
  // present), sorted.
  const std::vector<std::string>& existing_files() const { return existing_; }

 private:
  struct Staged {
    std::string name;
    std::uint64_t size = 0;
    std::string sha256;
    int registration = -1;
    // Open while its write-back runs (WriteNewFileStartSync); Commit() waits
    // for it.
    int fd = -1;
  };
  std::string Label() const;
  void RemoveStaging() noexcept;

  OutputSetOptions options_;
  Mode mode_;
  std::string given_;   // as the user named it
  std::string dir_;     // resolved
  std::string parent_;  // resolved parent of dir_
  std::string key_;     // the name used in PARENT/.KEY.flightid-*
  std::string staging_;
  int staging_registration_ = -1;
  int lock_fd_ = -1;
  int lock_registration_ = -1;
  std::vector<std::string> existing_;       // the old set's files
  std::vector<std::string> known_;          // every entry DIR may hold now
  std::vector<std::string> inputs_inside_;  // inputs that are files of DIR
  std::vector<std::string> dropped_;
  std::vector<Staged> staged_;
  bool committed_ = false;
};

// The transaction of single files, each renamed into place (see the top of
// this file). All paths are declared, checked and locked at construction.
class OutputFiles {
 public:
  // paths: each with the flag that names it ("" for none), e.g.
  // {{"x.html", "--html"}, {"x.md", ""}}.
  OutputFiles(const std::vector<std::pair<std::string, std::string>>& paths,
              const OutputSetOptions& options);
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // `path` as declared; written to its temporary now.
  void Write(const std::string& path, std::string_view contents);
  // Renames every temporary into place; each declared path must have been
  // written.
  void Commit();

 private:
  struct Target {
    std::string given, flag, path, parent, key, temporary;
    int temporary_registration = -1;
    int lock_fd = -1;
    int lock_registration = -1;
    bool written = false;
    bool keep_mode = false;
    unsigned mode = 0;
  };
  void Release() noexcept;

  OutputSetOptions options_;
  std::vector<Target> targets_;
  bool committed_ = false;
};

// The one-call form without flags: OutputFiles with default options (the
// inputs are the files the process has read). Creates missing parent folders.
void WriteFilesAtomically(
    const std::vector<std::pair<std::string, std::string>>& files);

// A file a command writes: its path, the flag that named it ("" for none,
// e.g. the truth file beside --log=x.csv) and its contents.
struct OutputFileContents {
  std::string path;
  std::string flag;
  std::string contents;
};

// The files of `command` as one OutputFiles transaction: all paths checked
// (and refused, naming the flag, when one is a device, a FIFO, a file inside a
// flightid output folder, or an input: any file the process has read,
// inputs_read.h) and locked before any is written, then each renamed into
// place. Creates missing parent folders.
void WriteOutputFiles(const std::string& command,
                      const std::vector<OutputFileContents>& files);

struct OutputSetFile {
  std::string name;
  std::uint64_t size = 0;
  std::string sha256;  // 64 lowercase hex digits
};

struct OutputSetRecord {
  std::string command;
  std::string written;               // "2026-01-31 14:02:11 by process 1234"
  std::vector<OutputSetFile> files;  // sorted by name

  bool Has(const std::string& name) const;
  // The record's text (see the top of this file) and its parser; Parse
  // returns false on anything malformed, with why.
  std::string ToText() const;
  static bool Parse(const std::string& text,
                    OutputSetRecord* record,
                    std::string* why);
};

// The readers' side: an output folder checked complete, held open so that the
// files read belong to the set that was checked even if a writer replaces the
// folder meanwhile.
class OutputFolderReader {
 public:
  // InputError naming DIR when it is missing (or being replaced), not a
  // folder, not a flightid output folder (no record: foreign, or from a
  // flightid that wrote none; its temporaries are named), when a file of the
  // record is missing or has another size (and, with verify_checksums,
  // another SHA-256), or when one of `required` is not in the set.
  OutputFolderReader(const std::string& dir,
                     const std::vector<std::string>& required = {},
                     bool verify_checksums = false);
  ~OutputFolderReader();
  OutputFolderReader(OutputFolderReader&& other) noexcept;
  OutputFolderReader& operator=(OutputFolderReader&&) = delete;
  OutputFolderReader(const OutputFolderReader&) = delete;
  OutputFolderReader& operator=(const OutputFolderReader&) = delete;

  const OutputSetRecord& record() const { return record_; }
  const std::string& path() const { return dir_; }
  // A file of the set, checked against the record (size and SHA-256).
  // InputError when it is not in the set or no longer matches.
  std::string ReadFile(const std::string& name) const;

 private:
  std::string dir_;
  int dir_fd_ = -1;
  OutputSetRecord record_;
};

// Checks `dir` as OutputFolderReader does and returns its record, for readers
// that open the files by path themselves.
OutputSetRecord OpenOutputFolder(const std::string& dir,
                                 const std::vector<std::string>& required = {},
                                 bool verify_checksums = false);

// The name of the record inside an output folder.
inline constexpr const char* kOutputSetRecordName = ".flightid-set";

}  // namespace flightid
