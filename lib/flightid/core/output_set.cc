// The transaction of an output folder (OutputFolder) and the text of its
// record DIR/.flightid-set (OutputSetRecord); see output_set.h. The single
// files are in output_files.cc, the readers' side in output_folder_reader.cc,
// the helpers they share in internal/output_set_support.h.
#include "flightid/core/output_set.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE, RENAME_NOREPLACE (glibc 2.28)
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "flightid/core/cleanup_on_signal.h"
#include "flightid/core/error.h"
#include "flightid/core/internal/output_set_support.h"
#include "flightid/core/sha256.h"

namespace flightid {

using namespace internal::output_set;

namespace {

namespace fs = std::filesystem;
using internal::CleanupGate;
using internal::CleanupKind;
using internal::RegisterForCleanup;
using internal::UnregisterForCleanup;

constexpr const char* kRecordHeader = "flightid output set 1";

bool ValidSetName(const std::string& name) {
  return !name.empty() && name[0] != '.' &&
         name.find('/') == std::string::npos &&
         name.find('\n') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

}  // namespace

bool OutputSetRecord::Has(const std::string& name) const {
  return std::any_of(files.begin(), files.end(),
                     [&](const OutputSetFile& f) { return f.name == name; });
}

std::string OutputSetRecord::ToText() const {
  std::string text = std::string(kRecordHeader) + "\n";
  text += "command " + command + "\n";
  text += "written " + written + "\n";
  for (const OutputSetFile& f : files) {
    text +=
        "file " + f.sha256 + " " + std::to_string(f.size) + " " + f.name + "\n";
  }
  text += "end " + std::to_string(files.size()) + "\n";
  return text;
}

bool OutputSetRecord::Parse(const std::string& text,
                            OutputSetRecord* record,
                            std::string* why) {
  *record = OutputSetRecord();
  std::istringstream in(text);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& what) {
    *why = "line " + std::to_string(number) + ": " + what;
    return false;
  };
  bool ended = false;
  while (std::getline(in, line)) {
    ++number;
    if (ended) return fail("text after the end line");
    if (number == 1) {
      if (line != kRecordHeader)
        return fail("expected '" + std::string(kRecordHeader) + "'");
    } else if (line.compare(0, 8, "command ") == 0) {
      record->command = line.substr(8);
    } else if (line.compare(0, 8, "written ") == 0) {
      record->written = line.substr(8);
    } else if (line.compare(0, 5, "file ") == 0) {
      OutputSetFile f;
      const size_t hash_end = line.find(' ', 5);
      const size_t size_end = hash_end == std::string::npos
                                  ? hash_end
                                  : line.find(' ', hash_end + 1);
      if (size_end == std::string::npos)
        return fail("expected 'file SHA256 SIZE NAME'");
      f.sha256 = line.substr(5, hash_end - 5);
      const std::string size =
          line.substr(hash_end + 1, size_end - hash_end - 1);
      f.name = line.substr(size_end + 1);
      if (f.sha256.size() != 64 ||
          f.sha256.find_first_not_of("0123456789abcdef") != std::string::npos) {
        return fail("the SHA-256 is not 64 hex digits");
      }
      if (size.empty() ||
          size.find_first_not_of("0123456789") != std::string::npos) {
        return fail("the size is not a number");
      }
      f.size = std::stoull(size);
      if (!ValidSetName(f.name))
        return fail("'" + f.name + "' is not a file name");
      if (record->Has(f.name)) return fail(f.name + " is listed twice");
      record->files.push_back(f);
    } else if (line.compare(0, 4, "end ") == 0) {
      if (line.substr(4) != std::to_string(record->files.size())) {
        return fail("the end line counts " + line.substr(4) +
                    " files, the record lists " +
                    std::to_string(record->files.size()));
      }
      ended = true;
    } else {
      return fail("unknown line '" + line + "'");
    }
  }
  if (number == 0) {
    *why = "empty";
    return false;
  }
  if (!ended) return fail("no end line (the record is cut short)");
  std::sort(record->files.begin(), record->files.end(),
            [](const OutputSetFile& a, const OutputSetFile& b) {
              return a.name < b.name;
            });
  return true;
}

OutputFolder::OutputFolder(const std::string& dir,
                           const OutputSetOptions& options,
                           Mode mode)
    : options_(options), mode_(mode), given_(dir) {
  if (dir.empty()) throw InputError(Label() + ": the output folder is empty");
  dir_ = ResolveOutput(dir);
  parent_ = Parent(dir_);
  if (dir_ == "/" || parent_.empty() || BaseName(dir_).empty()) {
    throw InputError(Label(), 0, 0,
                     "cannot be the root folder; choose a folder inside it");
  }
  key_ = KeyOf(BaseName(dir_));
  std::error_code cwd_error;
  const std::string cwd = fs::current_path(cwd_error).string();
  if (!cwd_error && (cwd == dir_ || IsInside(cwd, dir_))) {
    // Replacing it would leave this process in a removed folder.
    throw InputError(Label(), 0, 0,
                     "is the current folder or holds it; choose another output "
                     "folder");
  }
  struct stat st;
  const bool exists = Lstat(dir_, &st);
  if (exists && S_ISLNK(st.st_mode)) {
    throw InputError(
        Label(), 0, 0,
        "is a symbolic link to something missing; fix the link or choose "
        "another folder");
  }
  if (exists && !S_ISDIR(st.st_mode)) {
    throw InputError(
        Label(), 0, 0,
        "is " + KindOf(st.st_mode) + ", not a folder; choose a folder path");
  }
  std::vector<std::string> inside;
  for (const InputFile& in : StatInputs(options_.inputs)) {
    if (exists && SameFile(in.st, st)) {
      if (mode_ == Mode::kAmend && S_ISDIR(in.st.st_mode)) continue;
      throw InputError(Label(), 0, 0,
                       "is the input " + in.given + " (the same " +
                           (S_ISDIR(in.st.st_mode) ? "folder" : "file") +
                           "); choose another output folder");
    }
    if (IsInside(in.canonical, dir_)) {
      if (mode_ == Mode::kAmend && S_ISREG(in.st.st_mode) &&
          Parent(in.canonical) == dir_) {
        inside.push_back(BaseName(in.canonical));
        continue;
      }
      throw InputError(
          Label(), 0, 0,
          "holds the input " + in.given +
              ", which replacing the folder would delete; choose another "
              "output folder");
    }
    if (S_ISDIR(in.st.st_mode) && IsInside(dir_, in.canonical)) {
      throw InputError(Label(), 0, 0,
                       "lies inside the input folder " + in.given +
                           "; choose an output folder outside it");
    }
  }
  std::error_code ec;
  fs::create_directories(parent_, ec);
  if (ec) {
    throw InputError(
        Label(), 0, 0,
        "cannot create the folder " + parent_ + ": " + ec.message());
  }
  lock_fd_ = AcquireLock(LockPath(parent_, key_), Label(), options_.command,
                         true, &lock_registration_);
  try {
    Sweep(parent_, {{key_, BaseName(dir_)}});
    // What DIR holds now (the sweep may have put an old set back).
    if (Lstat(dir_, &st)) {
      if (!S_ISDIR(st.st_mode)) {
        throw InputError(Label(), 0, 0,
                         "is " + KindOf(st.st_mode) +
                             ", not a folder; choose a folder path");
      }
      int error = 0;
      const std::vector<std::string> entries = ListFolder(dir_, &error);
      if (error != 0) {
        throw InputError(Label(), 0, 0,
                         "cannot read the folder: " + ErrnoText(error));
      }
      std::set<std::string> allowed;
      const bool has_record = std::find(entries.begin(), entries.end(),
                                        kOutputSetRecordName) != entries.end();
      if (has_record) {
        OutputSetRecord record;
        std::string why;
        if (!OutputSetRecord::Parse(
                ReadSmallFile(dir_ + "/" + kOutputSetRecordName), &record,
                &why)) {
          throw InputError(Label(), 0, 0,
                           std::string("has a damaged ") +
                               kOutputSetRecordName + " record (" + why +
                               "); remove the folder or choose another");
        }
        allowed.insert(kOutputSetRecordName);
        for (const OutputSetFile& f : record.files) {
          allowed.insert(f.name);
          if (std::binary_search(entries.begin(), entries.end(), f.name)) {
            existing_.push_back(f.name);
          }
        }
      } else {
        for (const std::string& name : options_.earlier_names) {
          allowed.insert(name);
          if (std::binary_search(entries.begin(), entries.end(), name)) {
            existing_.push_back(name);
          }
        }
      }
      std::vector<std::string> foreign;
      for (const std::string& e : entries) {
        std::string earlier;
        if (allowed.count(e) ||
            (!has_record && IsEarlierTemporary(e, &earlier) &&
             std::find(options_.earlier_names.begin(),
                       options_.earlier_names.end(),
                       earlier) != options_.earlier_names.end())) {
          known_.push_back(e);
        } else {
          foreign.push_back(e);
        }
      }
      if (!foreign.empty()) {
        throw InputError(Label(), 0, 0,
                         "holds files flightid did not write (" +
                             JoinSome(foreign) +
                             "); move them away or choose another folder");
      }
      std::sort(existing_.begin(), existing_.end());
    }
    for (const std::string& name : inside) {
      if (!std::binary_search(existing_.begin(), existing_.end(), name)) {
        throw InputError(
            Label(), 0, 0,
            "holds the input " + name +
                ", which is not a file of its set; choose another output "
                "folder");
      }
    }
    inputs_inside_ = inside;
    // The staging folder: mkdir(2) applies the umask like any new folder; a
    // folder that replaces DIR keeps DIR's permissions.
    for (int attempt = 0;; ++attempt) {
      const std::string candidate = Suffixed(parent_, key_, "stage");
      CleanupGate gate;
      staging_registration_ =
          RegisterForCleanup(candidate, CleanupKind::kFolder);
      if (::mkdir(candidate.c_str(), 0777) == 0) {
        staging_ = candidate;
        break;
      }
      const int error = errno;
      UnregisterForCleanup(staging_registration_);
      staging_registration_ = -1;
      if (error != EEXIST || attempt > 10) {
        throw InputError(Label(), 0, 0,
                         "cannot create the staging folder " + candidate +
                             ": " + ErrnoText(error));
      }
    }
    if (Lstat(dir_, &st)) ::chmod(staging_.c_str(), st.st_mode & 07777);
  } catch (...) {
    RemoveStaging();
    ReleaseLock(LockPath(parent_, key_), &lock_fd_, &lock_registration_);
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) RemoveStaging();
  ReleaseLock(LockPath(parent_, key_), &lock_fd_, &lock_registration_);
}

std::string OutputFolder::Label() const {
  return options_.flag.empty() ? given_ : options_.flag + "=" + given_;
}

void OutputFolder::RemoveStaging() noexcept {
  if (staging_.empty()) return;
  CleanupGate gate;
  for (Staged& s : staged_) {
    CloseUnsynced(&s.fd);
    ::unlink((staging_ + "/" + s.name).c_str());
    UnregisterForCleanup(s.registration);
    s.registration = -1;
  }
  staged_.clear();
  std::error_code ec;
  fs::remove_all(staging_, ec);
  UnregisterForCleanup(staging_registration_);
  staging_registration_ = -1;
  staging_.clear();
}

void OutputFolder::Write(const std::string& name, std::string_view contents) {
  if (committed_ || staging_.empty()) {
    throw std::logic_error("OutputFolder::Write after Commit");
  }
  if (!ValidSetName(name)) {
    throw InputError(Label(), 0, 0,
                     "'" + name +
                         "' cannot be a file of an output set (a plain name, "
                         "not starting with '.')");
  }
  if (std::find(inputs_inside_.begin(), inputs_inside_.end(), name) !=
          inputs_inside_.end() ||
      InputAt(dir_ + "/" + name, options_.inputs)) {
    throw InputError(Label(), 0, 0,
                     "writing " + name + " would replace the input " + name +
                         "; choose another output folder");
  }
  auto it = std::find_if(staged_.begin(), staged_.end(),
                         [&](const Staged& s) { return s.name == name; });
  if (it == staged_.end()) {
    staged_.push_back({name, 0, "", -1});
    it = staged_.end() - 1;
  }
  CloseUnsynced(&it->fd);  // written again
  const std::string path = staging_ + "/" + name;
  const int error =
      options_.sync
          ? WriteNewFileStartSync(path, contents, &it->registration, &it->fd)
          : WriteNewFile(path, contents, false, &it->registration);
  if (error != 0) {
    throw InputError(Label(), 0, 0,
                     "cannot write " + name + " (in " + staging_ +
                         "): " + ErrnoText(error) + "; nothing was replaced");
  }
  it->size = contents.size();
  it->sha256 = Sha256Hex(contents);
}

void OutputFolder::Drop(const std::string& name) {
  if (mode_ != Mode::kAmend) {
    throw std::logic_error("OutputFolder::Drop needs Mode::kAmend");
  }
  if (std::find(inputs_inside_.begin(), inputs_inside_.end(), name) !=
          inputs_inside_.end() ||
      InputAt(dir_ + "/" + name, options_.inputs)) {
    throw InputError(Label(), 0, 0,
                     "dropping " + name + " would delete the input " + name +
                         "; choose another output folder");
  }
  dropped_.push_back(name);
  auto it = std::find_if(staged_.begin(), staged_.end(),
                         [&](const Staged& s) { return s.name == name; });
  if (it != staged_.end()) {
    CloseUnsynced(&it->fd);
    CleanupGate gate;
    ::unlink((staging_ + "/" + name).c_str());
    UnregisterForCleanup(it->registration);
    staged_.erase(it);
  }
}

void OutputFolder::Commit() {
  if (committed_ || staging_.empty()) {
    throw std::logic_error("OutputFolder::Commit twice");
  }
  // Kept files of an amended set: hard links into the staging folder (a
  // copy where the file system has none).
  if (mode_ == Mode::kAmend) {
    for (const std::string& name : existing_) {
      const bool dropped =
          std::find(dropped_.begin(), dropped_.end(), name) != dropped_.end();
      const bool rewritten =
          std::any_of(staged_.begin(), staged_.end(),
                      [&](const Staged& s) { return s.name == name; });
      if (dropped || rewritten) continue;
      const std::string from = dir_ + "/" + name;
      const std::string to = staging_ + "/" + name;
      Staged s{name, 0, "", -1};
      bool linked;
      {
        CleanupGate gate;
        s.registration = RegisterForCleanup(to, CleanupKind::kFile);
        linked = ::link(from.c_str(), to.c_str()) == 0;
      }
      staged_.push_back(s);
      const int fd = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
      std::string bytes;
      const bool read = fd >= 0 && ReadAll(fd, &bytes);
      if (fd >= 0) ::close(fd);
      if (!read) {
        throw InputError(Label(), 0, 0,
                         "cannot read " + name + " of its set: " +
                             ErrnoText(errno) + "; nothing was replaced");
      }
      if (!linked) {
        const int error = WriteNewFile(to, bytes, options_.sync,
                                       &staged_.back().registration);
        if (error != 0) {
          throw InputError(Label(), 0, 0,
                           "cannot copy " + name + " into " + staging_ + ": " +
                               ErrnoText(error) + "; nothing was replaced");
        }
      }
      staged_.back().size = bytes.size();
      staged_.back().sha256 = Sha256Hex(bytes);
    }
  }
  OutputSetRecord record;
  record.command = options_.command;
  record.written = Now() + " by process " + std::to_string(::getpid());
  for (const Staged& s : staged_)
    record.files.push_back({s.name, s.size, s.sha256});
  std::sort(record.files.begin(), record.files.end(),
            [](const OutputSetFile& a, const OutputSetFile& b) {
              return a.name < b.name;
            });
  staged_.push_back({kOutputSetRecordName, 0, "", -1});
  const std::string record_path = staging_ + "/" + kOutputSetRecordName;
  const int error = options_.sync
                        ? WriteNewFileStartSync(record_path, record.ToText(),
                                                &staged_.back().registration,
                                                &staged_.back().fd)
                        : WriteNewFile(record_path, record.ToText(), false,
                                       &staged_.back().registration);
  if (error != 0) {
    throw InputError(Label(), 0, 0,
                     std::string("cannot write ") + kOutputSetRecordName +
                         ": " + ErrnoText(error) + "; nothing was replaced");
  }
  // The written files and the record on the disk, each fsynced, before the
  // folder that lists them. Their write-back began as each was written, and
  // the record is written before the first fsync: the file system commits
  // all of their creations at that fsync, where a record written after the
  // files' fsyncs needed a commit of its own (0.8 ms of the 2 ms of a
  // command-line fit's commit on the VM of bench/RESULTS.md).
  for (Staged& s : staged_) {
    const int sync_error = FinishSync(&s.fd);
    if (sync_error != 0) {
      throw InputError(Label(), 0, 0,
                       "cannot write " + s.name + " (in " + staging_ + "): " +
                           ErrnoText(sync_error) + "; nothing was replaced");
    }
  }
  if (options_.sync) SyncPath(staging_);

  // The step that makes the set visible. No cleanup runs in between (a
  // signal waits for the gate).
  std::string swapped_out;  // the folder now holding the old set
  std::vector<int> swapped_registrations;
  std::vector<std::string> swapped_names;
  {
    CleanupGate gate;
    auto unregister_staged = [&] {
      for (Staged& s : staged_) {
        UnregisterForCleanup(s.registration);
        s.registration = -1;
      }
      UnregisterForCleanup(staging_registration_);
      staging_registration_ = -1;
    };
    struct stat st;
    if (!Lstat(dir_, &st)) {
      int result = ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD,
                               dir_.c_str(), RENAME_NOREPLACE);
      if (result != 0 && (errno == EINVAL || errno == ENOSYS)) {
        result = ::rename(staging_.c_str(), dir_.c_str());
      }
      if (result != 0) {
        throw InputError(Label(), 0, 0,
                         "cannot create the folder: " + ErrnoText(errno) +
                             (errno == EEXIST || errno == ENOTEMPTY
                                  ? " (it appeared during the run); run again"
                                  : ""));
      }
      unregister_staged();
    } else {
      if (!S_ISDIR(st.st_mode)) {
        throw InputError(Label(), 0, 0,
                         "became " + KindOf(st.st_mode) +
                             " during the run; nothing was replaced");
      }
      int list_error = 0;
      swapped_names = ListFolder(dir_, &list_error);
      std::vector<std::string> foreign;
      for (const std::string& e : swapped_names) {
        if (std::find(known_.begin(), known_.end(), e) == known_.end())
          foreign.push_back(e);
      }
      if (list_error != 0 || !foreign.empty()) {
        throw InputError(
            Label(), 0, 0,
            "files flightid did not write appeared in it during the run (" +
                JoinSome(foreign) + "); nothing was replaced");
      }
      bool exchanged = false;
      if (options_.use_exchange) {
        // After the exchange the staging name holds the old set: register its
        // names there first.
        for (const std::string& e : swapped_names) {
          swapped_registrations.push_back(
              RegisterForCleanup(staging_ + "/" + e, CleanupKind::kFile));
        }
        if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(),
                        RENAME_EXCHANGE) == 0) {
          exchanged = true;
          swapped_out = staging_;
          // The staging folder's registration now stands for the old set's
          // folder; the staged names may name old files there too: kept.
          for (Staged& s : staged_)
            swapped_registrations.push_back(s.registration);
          swapped_registrations.push_back(staging_registration_);
          staging_registration_ = -1;
          for (Staged& s : staged_) s.registration = -1;
        } else {
          const int exchange_error = errno;
          for (int r : swapped_registrations) UnregisterForCleanup(r);
          swapped_registrations.clear();
          if (exchange_error != EINVAL && exchange_error != ENOSYS &&
              exchange_error != EOPNOTSUPP) {
            throw InputError(
                Label(), 0, 0,
                "cannot replace the folder: " + ErrnoText(exchange_error) +
                    "; nothing was replaced");
          }
        }
      }
      if (!exchanged) {
        // Two renames: DIR aside, the staging folder in its place.
        const std::string old = Suffixed(parent_, key_, "old");
        swapped_registrations.push_back(
            RegisterForCleanup(old, CleanupKind::kFolder));
        for (const std::string& e : swapped_names) {
          swapped_registrations.push_back(
              RegisterForCleanup(old + "/" + e, CleanupKind::kFile));
        }
        if (::rename(dir_.c_str(), old.c_str()) != 0) {
          const int rename_error = errno;
          for (int r : swapped_registrations) UnregisterForCleanup(r);
          throw InputError(
              Label(), 0, 0,
              "cannot move the old set aside: " + ErrnoText(rename_error) +
                  "; nothing was replaced");
        }
        if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
          const int rename_error = errno;
          ::rename(old.c_str(), dir_.c_str());
          for (int r : swapped_registrations) UnregisterForCleanup(r);
          throw InputError(
              Label(), 0, 0,
              "cannot move the new set into place: " + ErrnoText(rename_error) +
                  "; the old set was kept");
        }
        unregister_staged();
        swapped_out = old;
      }
    }
    committed_ = true;
  }
  if (options_.sync) SyncPath(parent_);
  staged_.clear();
  staging_.clear();

  // The old set: only the names it was known to hold are removed.
  if (!swapped_out.empty()) {
    std::error_code ec;
    for (const std::string& e : swapped_names)
      fs::remove_all(swapped_out + "/" + e, ec);
    if (::rmdir(swapped_out.c_str()) != 0 && errno != ENOENT) {
      const std::string kept = dir_ + ".kept-" + Now("%Y%m%d-%H%M%S");
      ::rename(swapped_out.c_str(), kept.c_str());
    }
    CleanupGate gate;
    for (int r : swapped_registrations) UnregisterForCleanup(r);
  }
  ReleaseLock(LockPath(parent_, key_), &lock_fd_, &lock_registration_);
}

}  // namespace flightid
