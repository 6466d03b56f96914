// The transaction of single output files (OutputFiles: each written beside
// its path and renamed into place; see output_set.h) and its one-call forms
// WriteFilesAtomically and WriteOutputFiles.
#include <stdio.h>  // rename
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "flightid/core/cleanup_on_signal.h"
#include "flightid/core/error.h"
#include "flightid/core/internal/output_set_support.h"
#include "flightid/core/output_set.h"

namespace flightid {

using namespace internal::output_set;
namespace fs = std::filesystem;
using internal::CleanupGate;
using internal::UnregisterForCleanup;

OutputFiles::OutputFiles(
    const std::vector<std::pair<std::string, std::string>>& paths,
    const OutputSetOptions& options)
    : options_(options) {
  const std::vector<InputFile> inputs = StatInputs(options_.inputs);
  for (const auto& [given, flag] : paths) {
    Target t;
    t.given = given;
    t.flag = flag.empty() ? options_.flag : flag;
    const std::string label = t.flag.empty() ? given : t.flag + "=" + given;
    if (given.empty()) throw InputError(label + ": the output path is empty");
    if (given.back() == '/') {
      throw InputError(label, 0, 0, "names a folder; choose a file path");
    }
    t.path = ResolveOutput(given);
    t.parent = Parent(t.path);
    t.key = KeyOf(BaseName(t.path));
    struct stat st;
    if (Lstat(t.path, &st)) {
      if (S_ISLNK(st.st_mode)) {
        throw InputError(
            label, 0, 0,
            "is a symbolic link to something missing; fix the link or "
            "choose another path");
      }
      if (!S_ISREG(st.st_mode)) {
        throw InputError(label, 0, 0,
                         "is " + KindOf(st.st_mode) +
                             ", not a regular file; choose a file path");
      }
      t.keep_mode = true;
      t.mode = st.st_mode & 07777;
      for (const InputFile& in : inputs) {
        if (SameFile(in.st, st)) {
          throw InputError(label, 0, 0,
                           "is the input " + in.given +
                               " (the same file); choose another output path");
        }
      }
    }
    for (const InputFile& in : inputs) {
      if (S_ISDIR(in.st.st_mode) && IsInside(t.path, in.canonical)) {
        throw InputError(label, 0, 0,
                         "lies inside the input folder " + in.given +
                             "; choose an output path outside it");
      }
    }
    if (Lstat(t.parent + "/" + kOutputSetRecordName, &st)) {
      throw InputError(
          label, 0, 0,
          "lies inside the flightid output folder " + t.parent +
              ", whose files are written together; choose a path outside "
              "it");
    }
    for (const Target& other : targets_) {
      if (other.path == t.path) {
        throw InputError(label, 0, 0, "is named twice as an output");
      }
    }
    targets_.push_back(t);
  }
  try {
    std::map<std::string, std::map<std::string, std::string>>
        own;  // parent -> keys
    for (Target& t : targets_) {
      const std::string label =
          t.flag.empty() ? t.given : t.flag + "=" + t.given;
      std::error_code ec;
      fs::create_directories(t.parent, ec);
      if (ec) {
        throw InputError(
            label, 0, 0,
            "cannot create the folder " + t.parent + ": " + ec.message());
      }
      t.lock_fd = AcquireLock(LockPath(t.parent, t.key), label,
                              options_.command, false, &t.lock_registration);
      own[t.parent][t.key] = BaseName(t.path);
    }
    for (const auto& [parent, keys] : own) {
      Sweep(parent, keys);
      // The temporaries of a flightid that took no lock: NAME.tmp-PID, PID
      // dead.
      for (const std::string& entry : ListFolder(parent, nullptr)) {
        std::string name;
        struct stat st;
        if (IsEarlierTemporary(entry, &name) && keys.count(KeyOf(name)) &&
            Lstat(parent + "/" + entry, &st) && S_ISREG(st.st_mode)) {
          ::unlink((parent + "/" + entry).c_str());
        }
      }
    }
  } catch (...) {
    Release();
    throw;
  }
}

OutputFiles::~OutputFiles() { Release(); }

void OutputFiles::Release() noexcept {
  for (Target& t : targets_) {
    if (!t.temporary.empty()) {
      CleanupGate gate;
      ::unlink(t.temporary.c_str());
      UnregisterForCleanup(t.temporary_registration);
      t.temporary_registration = -1;
      t.temporary.clear();
    }
    ReleaseLock(LockPath(t.parent, t.key), &t.lock_fd, &t.lock_registration);
  }
}

void OutputFiles::Write(const std::string& path, std::string_view contents) {
  auto it = std::find_if(targets_.begin(), targets_.end(),
                         [&](const Target& t) { return t.given == path; });
  if (it == targets_.end() || committed_) {
    throw std::logic_error("OutputFiles::Write of an undeclared path: " + path);
  }
  if (it->temporary.empty())
    it->temporary = Suffixed(it->parent, it->key, "tmp");
  const int error =
      WriteNewFile(it->temporary, contents, options_.sync,
                   &it->temporary_registration, it->keep_mode, it->mode);
  if (error != 0) {
    const std::string label =
        it->flag.empty() ? it->given : it->flag + "=" + it->given;
    throw InputError(
        label, 0, 0,
        "cannot write: " + ErrnoText(error) + "; nothing was replaced");
  }
  it->written = true;
}

void OutputFiles::Commit() {
  if (committed_) throw std::logic_error("OutputFiles::Commit twice");
  for (const Target& t : targets_) {
    if (!t.written)
      throw std::logic_error("OutputFiles::Commit: " + t.given +
                             " not written");
  }
  {
    CleanupGate gate;
    // What each path is now (something may have appeared since the check),
    // and whether it is a file read since.
    for (const Target& t : targets_) {
      if (const std::optional<InputFile> in =
              InputAt(t.path, options_.inputs)) {
        const std::string label =
            t.flag.empty() ? t.given : t.flag + "=" + t.given;
        throw InputError(label, 0, 0,
                         "is the input " + in->given +
                             " (the same file); choose another output path");
      }
      struct stat st;
      if (Lstat(t.path, &st) && !S_ISREG(st.st_mode)) {
        const std::string label =
            t.flag.empty() ? t.given : t.flag + "=" + t.given;
        throw InputError(label, 0, 0,
                         "became " + KindOf(st.st_mode) +
                             " during the run; nothing was replaced");
      }
    }
    for (Target& t : targets_) {
      if (::rename(t.temporary.c_str(), t.path.c_str()) != 0) {
        const std::string label =
            t.flag.empty() ? t.given : t.flag + "=" + t.given;
        throw InputError(label, 0, 0, "cannot replace: " + ErrnoText(errno));
      }
      UnregisterForCleanup(t.temporary_registration);
      t.temporary_registration = -1;
      t.temporary.clear();
    }
    committed_ = true;
  }
  if (options_.sync) {
    std::set<std::string> parents;
    for (const Target& t : targets_) parents.insert(t.parent);
    for (const std::string& p : parents) SyncPath(p);
  }
  Release();
}

void WriteFilesAtomically(
    const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::pair<std::string, std::string>> paths;
  for (const auto& [path, contents] : files) paths.push_back({path, ""});
  OutputFiles out(paths, OutputSetOptions());
  for (const auto& [path, contents] : files) out.Write(path, contents);
  out.Commit();
}

void WriteOutputFiles(const std::string& command,
                      const std::vector<OutputFileContents>& files) {
  std::vector<std::pair<std::string, std::string>> paths;
  for (const OutputFileContents& f : files) paths.push_back({f.path, f.flag});
  OutputSetOptions options;
  options.command = command;
  OutputFiles out(paths, options);
  for (const OutputFileContents& f : files) out.Write(f.path, f.contents);
  out.Commit();
}

}  // namespace flightid
