#include "flightid/core/output_set.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE, RENAME_NOREPLACE (glibc 2.28)
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "flightid/core/cleanup_on_signal.h"
#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/core/sha256.h"

namespace flightid {
namespace {

namespace fs = std::filesystem;
using internal::CleanupGate;
using internal::CleanupKind;
using internal::RegisterForCleanup;
using internal::UnregisterForCleanup;

constexpr const char* kMarker = ".flightid-";  // PARENT/.KEY.flightid-...
constexpr const char* kRecordHeader = "flightid output set 1";

std::string ErrnoText(int error) { return std::strerror(error); }

// Local time, e.g. "2026-01-31 14:02:11".
std::string Now(const char* format = "%Y-%m-%d %H:%M:%S") {
  const std::time_t t = std::time(nullptr);
  std::tm local{};
  localtime_r(&t, &local);
  char text[32];
  std::strftime(text, sizeof text, format, &local);
  return text;
}

std::string RandomHex() {
  unsigned char bytes[4];
  if (::getrandom(bytes, sizeof bytes, 0) !=
      static_cast<ssize_t>(sizeof bytes)) {
    const auto now =
        std::chrono::steady_clock::now().time_since_epoch().count();
    for (int i = 0; i < 4; ++i)
      bytes[i] = static_cast<unsigned char>(now >> (8 * i));
  }
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned char b : bytes) {
    hex += kHex[b >> 4];
    hex += kHex[b & 0xf];
  }
  return hex;
}

std::string KindOf(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

bool Lstat(const std::string& path, struct stat* st) {
  return ::lstat(path.c_str(), st) == 0;
}

bool ProcessIsAlive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// Absolute, "." and ".." removed, symbolic links of the existing prefix (and
// of the last component, when it resolves) followed, no trailing '/'.
std::string ResolveOutput(const std::string& given) {
  std::error_code ec;
  fs::path p = fs::absolute(given, ec).lexically_normal();
  if (ec)
    throw InputError(given, 0, 0, "cannot resolve the path: " + ec.message());
  std::string text = p.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  const fs::path resolved = fs::weakly_canonical(text, ec);
  if (!ec) text = resolved.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

std::string Parent(const std::string& path) {
  return fs::path(path).parent_path().string();
}
std::string BaseName(const std::string& path) {
  return fs::path(path).filename().string();
}

// The name in PARENT/.KEY.flightid-*: the output's own name unless it is too
// long to carry the suffixes within NAME_MAX.
std::string KeyOf(const std::string& name) {
  if (name.size() <= 180) return name;
  return name.substr(0, 100) + "~" + Sha256Hex(name).substr(0, 16);
}

std::string LockPath(const std::string& parent, const std::string& key) {
  return parent + "/." + key + kMarker + "lock";
}

std::string Suffixed(const std::string& parent,
                     const std::string& key,
                     const std::string& what) {
  return parent + "/." + key + kMarker + what + "-" +
         std::to_string(::getpid()) + "-" + RandomHex();
}

std::vector<std::string> ListFolder(const std::string& dir, int* error) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (!d) {
    if (error) *error = errno;
    return names;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  if (error) *error = 0;
  return names;
}

void SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool WriteAll(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return true;
}

bool ReadAll(int fd, std::string* bytes) {
  bytes->clear();
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) return true;
    bytes->append(buffer, static_cast<size_t>(n));
  }
}

// Writes `contents` to a new file at `path` (registered for cleanup before it
// is created). Returns 0 or the errno.
int WriteNewFile(const std::string& path,
                 std::string_view contents,
                 bool sync,
                 int* registration,
                 bool keep_mode = false,
                 unsigned mode = 0) {
  int fd;
  {
    CleanupGate gate;
    if (*registration < 0) {
      *registration = RegisterForCleanup(path, CleanupKind::kFile);
    }
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  }
  if (fd < 0) return errno;
  if (keep_mode) ::fchmod(fd, static_cast<mode_t>(mode));
  bool ok = WriteAll(fd, contents);
  int error = ok ? 0 : errno;
  if (ok && sync && ::fsync(fd) != 0) {
    ok = false;
    error = errno;
  }
  if (::close(fd) != 0 && ok) error = errno;
  return error;
}

// flock(2) on PARENT/.KEY.flightid-lock. The lock file exists while its
// holder writes; the holder unlinks it before it lets go, so a process that
// locked a file that was unlinked meanwhile tries again on the new one.
// Returns the locked descriptor, or -1 when another holds it; throws on other
// failures.
int TryLock(const std::string& path, const std::string& label) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
      throw InputError(label, 0, 0,
                       "cannot create the lock file " + path + ": " +
                           ErrnoText(errno) +
                           "; choose a folder you can write to");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd);
      if (error == EWOULDBLOCK) return -1;
      throw InputError(label, 0, 0,
                       "cannot lock " + path + ": " + ErrnoText(error));
    }
    struct stat held, now;
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &now) == 0 &&
        held.st_dev == now.st_dev && held.st_ino == now.st_ino) {
      return fd;
    }
    ::close(fd);  // unlinked by its previous holder: take the new one
  }
  throw InputError(label, 0, 0, "cannot lock " + path + ": it keeps changing");
}

// Unlinks the lock file, then lets go of it.
void ReleaseLock(const std::string& path, int* fd, int* registration) {
  if (*fd < 0) return;
  CleanupGate gate;
  UnregisterForCleanup(*registration);
  *registration = -1;
  ::unlink(path.c_str());
  ::close(*fd);
  *fd = -1;
}

std::string ReadSmallFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "";
  std::string text;
  ReadAll(fd, &text);
  ::close(fd);
  return text;
}

std::string LockField(const std::string& text, const std::string& field) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, field.size() + 1, field + " ") == 0) {
      return line.substr(field.size() + 1);
    }
  }
  return "";
}

// Takes the lock of an output for a transaction and writes who holds it.
// A lock held by a live writer is refused at once; one held for a moment by
// another writer's sweep, or by a writer that has not yet written its name,
// is waited for (up to a second).
int AcquireLock(const std::string& path,
                const std::string& label,
                const std::string& command,
                bool folder,
                int* registration) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(1);
  for (;;) {
    {
      CleanupGate gate;
      const int fd = TryLock(path, label);
      if (fd >= 0) {
        *registration = RegisterForCleanup(path, CleanupKind::kLockFile);
        std::string text = "pid " + std::to_string(::getpid()) + "\n";
        if (!command.empty()) text += "command " + command + "\n";
        text += "started " + Now() + "\n";
        if (::ftruncate(fd, 0) != 0 ||
            ::pwrite(fd, text.data(), text.size(), 0) !=
                static_cast<ssize_t>(text.size())) {
          // The lock holds without its text; a refused writer then names no
          // process.
        }
        return fd;
      }
    }
    const std::string text = ReadSmallFile(path);
    const std::string pid_text = LockField(text, "pid");
    const long pid =
        pid_text.empty() ? 0 : std::strtol(pid_text.c_str(), nullptr, 10);
    if ((pid > 0 && ProcessIsAlive(pid)) ||
        std::chrono::steady_clock::now() > deadline) {
      std::string who = "another process";
      if (pid > 0) {
        who = "process " + pid_text;
        const std::string cmd = LockField(text, "command");
        const std::string started = LockField(text, "started");
        std::string details;
        if (!cmd.empty()) details = "flightid " + cmd;
        if (!started.empty()) {
          details +=
              (details.empty() ? "" : ", ") + std::string("started ") + started;
        }
        if (pid == ::getpid()) {
          details += std::string(details.empty() ? "" : ", ") + "this process";
        }
        if (!details.empty()) who += " (" + details + ")";
      }
      throw InputError(label + " is being written by " + who +
                       "; wait for it or choose another " +
                       (folder ? "folder" : "path"));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

struct SweepEntry {
  std::string name;
  std::string what;  // "stage", "old", "tmp", "lock"
};

// Splits ".KEY.flightid-WHAT[-PID-HEX]"; false for any other name.
bool ParseTemporary(const std::string& name,
                    std::string* key,
                    std::string* what) {
  if (name.size() < 2 || name[0] != '.') return false;
  const size_t at = name.rfind(kMarker);
  if (at == std::string::npos || at < 2) return false;
  const std::string tail = name.substr(at + std::strlen(kMarker));
  std::string kind;
  if (tail == "lock") {
    kind = "lock";
  } else {
    for (const char* k : {"stage-", "old-", "tmp-"}) {
      if (tail.compare(0, std::strlen(k), k) == 0)
        kind = std::string(k, std::strlen(k) - 1);
    }
    if (kind.empty()) return false;
  }
  *key = name.substr(1, at - 1);
  *what = kind;
  return true;
}

// Removes the temporaries of the dead writers of one key (its lock held);
// a folder's old set that was moved aside by a writer killed between the two
// renames of a commit is renamed back when the folder is missing.
void CleanKey(const std::string& parent,
              const std::string& name,  // the output's name when known, or ""
              const std::vector<SweepEntry>& entries) {
  std::error_code ec;
  if (!name.empty()) {
    struct stat st;
    const std::string target = parent + "/" + name;
    if (!Lstat(target, &st)) {
      for (const SweepEntry& e : entries) {
        if (e.what != "old") continue;
        if (::rename((parent + "/" + e.name).c_str(), target.c_str()) == 0)
          break;
      }
    }
  }
  for (const SweepEntry& e : entries) {
    if (e.what == "lock") continue;
    fs::remove_all(parent + "/" + e.name, ec);
  }
}

// The sweep of a parent folder (see output_set.h). own_keys: the keys whose
// locks this writer holds, with the output names.
void Sweep(const std::string& parent,
           const std::map<std::string, std::string>& own_keys) {
  std::map<std::string, std::vector<SweepEntry>> by_key;
  for (const std::string& name : ListFolder(parent, nullptr)) {
    std::string key, what;
    if (ParseTemporary(name, &key, &what)) by_key[key].push_back({name, what});
  }
  for (const auto& [key, entries] : by_key) {
    const auto own = own_keys.find(key);
    if (own != own_keys.end()) {
      CleanKey(parent, own->second, entries);
      continue;
    }
    const bool only_lock = entries.size() == 1 && entries[0].what == "lock";
    // A lock file alone is left to its holder when it is held, and removed
    // when it is not; so is everything else of the key.
    const std::string lock = LockPath(parent, key);
    int fd = -1;
    int registration = -1;
    try {
      CleanupGate gate;
      fd = TryLock(lock, lock);
      if (fd >= 0)
        registration = RegisterForCleanup(lock, CleanupKind::kLockFile);
    } catch (const InputError&) {
      continue;  // another's folder we cannot lock: leave it
    }
    if (fd < 0) continue;  // a live writer
    if (!only_lock) {
      // Only a name without the hashed suffix is the output's own name.
      CleanKey(parent, key.find('~') == std::string::npos ? key : "", entries);
    }
    ReleaseLock(lock, &fd, &registration);
  }
}

// dev and inode of an existing input, with its canonical path.
struct InputFile {
  std::string given;
  std::string canonical;
  struct stat st;
};

// The inputs of the options and every file the process has read
// (inputs_read.h).
std::vector<InputFile> StatInputs(const std::vector<std::string>& listed) {
  std::vector<std::string> inputs = listed;
  for (std::string& read : InputsRead()) inputs.push_back(std::move(read));
  std::vector<InputFile> found;
  std::set<std::pair<dev_t, ino_t>> seen;
  for (const std::string& given : inputs) {
    InputFile in;
    in.given = given;
    if (::stat(given.c_str(), &in.st) != 0) continue;
    std::error_code ec;
    in.canonical = fs::canonical(given, ec).string();
    if (ec || !seen.insert({in.st.st_dev, in.st.st_ino}).second) continue;
    found.push_back(in);
  }
  return found;
}

bool IsInside(const std::string& path, const std::string& folder) {
  return folder.size() < path.size() &&
         path.compare(0, folder.size(), folder) == 0 &&
         (folder == "/" || path[folder.size()] == '/');
}

bool SameFile(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// The input (listed, or read by the process since the folder was opened) that
// `path` is, or nullptr.
std::optional<InputFile> InputAt(const std::string& path,
                                 const std::vector<std::string>& listed) {
  struct stat st;
  if (!Lstat(path, &st)) return std::nullopt;
  // StatInputs' first input that is this file, with its canonical path made
  // for that one alone (one readlink per path component each).
  std::vector<std::string> inputs = listed;
  for (std::string& read : InputsRead()) inputs.push_back(std::move(read));
  for (const std::string& given : inputs) {
    InputFile in;
    in.given = given;
    if (::stat(given.c_str(), &in.st) != 0 || !SameFile(in.st, st)) continue;
    std::error_code ec;
    in.canonical = fs::canonical(given, ec).string();
    if (!ec) return in;
  }
  return std::nullopt;
}

bool ValidSetName(const std::string& name) {
  return !name.empty() && name[0] != '.' &&
         name.find('/') == std::string::npos &&
         name.find('\n') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

// "NAME.tmp-PID" of a flightid that wrote no record, PID dead: NAME returned.
bool IsEarlierTemporary(const std::string& entry, std::string* name) {
  const size_t at = entry.rfind(".tmp-");
  if (at == std::string::npos || at == 0) return false;
  const std::string pid = entry.substr(at + 5);
  if (pid.empty() || pid.size() > 9 ||
      !std::all_of(pid.begin(), pid.end(),
                   [](char c) { return c >= '0' && c <= '9'; })) {
    return false;
  }
  if (ProcessIsAlive(std::strtol(pid.c_str(), nullptr, 10))) return false;
  *name = entry.substr(0, at);
  return true;
}

// Up to three names for a one-line message (control characters as '?').
std::string JoinSome(const std::vector<std::string>& names) {
  std::string text;
  for (size_t i = 0; i < names.size() && i < 3; ++i) {
    std::string name = names[i];
    for (char& c : name) {
      if (static_cast<unsigned char>(c) < 0x20) c = '?';
    }
    text += (i ? ", " : "") + name;
  }
  if (names.size() > 3)
    text += ", and " + std::to_string(names.size() - 3) + " more";
  return text;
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
  const int error = WriteNewFile(staging_ + "/" + name, contents, options_.sync,
                                 &it->registration);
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
  const int error =
      WriteNewFile(staging_ + "/" + kOutputSetRecordName, record.ToText(),
                   options_.sync, &staged_.back().registration);
  if (error != 0) {
    throw InputError(Label(), 0, 0,
                     std::string("cannot write ") + kOutputSetRecordName +
                         ": " + ErrnoText(error) + "; nothing was replaced");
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
