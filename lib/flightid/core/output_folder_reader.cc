// The readers' side of an output folder (OutputFolderReader, OpenOutputFolder;
// see output_set.h): the folder checked against its record and held open.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>

#include "flightid/core/error.h"
#include "flightid/core/internal/output_set_support.h"
#include "flightid/core/output_set.h"
#include "flightid/core/sha256.h"

namespace flightid {

using namespace internal::output_set;

OutputFolderReader::OutputFolderReader(const std::string& dir,
                                       const std::vector<std::string>& required,
                                       bool verify_checksums)
    : dir_(dir) {
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0) {
    const std::string resolved = ResolveOutput(dir);
    for (const std::string& e : ListFolder(Parent(resolved), nullptr)) {
      std::string key, what;
      if (ParseTemporary(e, &key, &what) && what == "old" &&
          key == KeyOf(BaseName(resolved))) {
        throw InputError(
            dir, 0, 0,
            "is being replaced, or its writer was stopped while replacing "
            "it (the next run that writes it puts the old set back); run "
            "again in a moment");
      }
    }
    throw InputError(dir, 0, 0, "no such folder");
  }
  if (!S_ISDIR(st.st_mode)) {
    throw InputError(dir, 0, 0, "is " + KindOf(st.st_mode) + ", not a folder");
  }
  dir_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd_ < 0)
    throw InputError(dir, 0, 0, "cannot open: " + ErrnoText(errno));
  try {
    const int fd =
        ::openat(dir_fd_, kOutputSetRecordName, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      std::vector<std::string> temporaries;
      for (const std::string& e : ListFolder(dir, nullptr)) {
        std::string key, what;
        if (e.find(".tmp-") != std::string::npos ||
            ParseTemporary(e, &key, &what)) {
          temporaries.push_back(e);
        }
      }
      throw InputError(
          dir, 0, 0,
          std::string("is not a complete flightid output folder: it has no ") +
              kOutputSetRecordName + " record" +
              (temporaries.empty() ? " (written by another program, or by a "
                                     "flightid that wrote none)"
                                   : " and holds " + JoinSome(temporaries) +
                                         ", left by an interrupted run") +
              "; write it again with the command that makes it");
    }
    std::string text;
    ReadAll(fd, &text);
    ::close(fd);
    std::string why;
    if (!OutputSetRecord::Parse(text, &record_, &why)) {
      throw InputError(dir, 0, 0,
                       std::string("has a damaged ") + kOutputSetRecordName +
                           " record (" + why +
                           "); write it again with the command that makes it");
    }
    for (const OutputSetFile& f : record_.files) {
      struct stat fst;
      if (::fstatat(dir_fd_, f.name.c_str(), &fst, AT_SYMLINK_NOFOLLOW) != 0 ||
          !S_ISREG(fst.st_mode)) {
        throw InputError(
            dir, 0, 0,
            "is incomplete: " + f.name +
                " of its set is missing; write it again with the command "
                "that makes it");
      }
      if (static_cast<std::uint64_t>(fst.st_size) != f.size) {
        throw InputError(dir, 0, 0,
                         "is not the set that was written: " + f.name +
                             " has " + std::to_string(fst.st_size) +
                             " bytes, its record says " +
                             std::to_string(f.size));
      }
      if (verify_checksums) ReadFile(f.name);
    }
    for (const std::string& name : required) {
      if (!record_.Has(name)) {
        std::vector<std::string> names;
        for (const OutputSetFile& f : record_.files) names.push_back(f.name);
        throw InputError(dir, 0, 0,
                         "has no " + name + " (its set, written by flightid " +
                             record_.command + ": " + JoinSome(names) + ")");
      }
    }
  } catch (...) {
    ::close(dir_fd_);
    throw;
  }
}

OutputFolderReader::OutputFolderReader(OutputFolderReader&& other) noexcept
    : dir_(std::move(other.dir_)),
      dir_fd_(other.dir_fd_),
      record_(std::move(other.record_)) {
  other.dir_fd_ = -1;
}

OutputFolderReader::~OutputFolderReader() {
  if (dir_fd_ >= 0) ::close(dir_fd_);
}

std::string OutputFolderReader::ReadFile(const std::string& name) const {
  const auto it =
      std::find_if(record_.files.begin(), record_.files.end(),
                   [&](const OutputSetFile& f) { return f.name == name; });
  if (it == record_.files.end()) {
    throw InputError(dir_, 0, 0, "has no " + name + " in its set");
  }
  const int fd =
      ::openat(dir_fd_, name.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  std::string bytes;
  const bool read = fd >= 0 && ReadAll(fd, &bytes);
  if (fd >= 0) ::close(fd);
  if (!read) {
    throw InputError(
        dir_ + "/" + name, 0, 0,
        "cannot read: " + ErrnoText(errno) +
            " (the folder may have been replaced meanwhile; run again)");
  }
  if (bytes.size() != it->size || Sha256Hex(bytes) != it->sha256) {
    throw InputError(
        dir_ + "/" + name, 0, 0,
        "is not the file its set's record lists (changed since it was "
        "written); write the folder again with the command that makes it");
  }
  return bytes;
}

OutputSetRecord OpenOutputFolder(const std::string& dir,
                                 const std::vector<std::string>& required,
                                 bool verify_checksums) {
  return OutputFolderReader(dir, required, verify_checksums).record();
}

}  // namespace flightid
