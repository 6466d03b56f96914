// The helpers of the output-set transactions (internal/output_set_support.h):
// paths and the names of temporaries, whole-file reads and writes, fsync, the
// lock files and their text, the sweep of dead writers' temporaries, and the
// inputs an output is checked against.
#include "flightid/core/internal/output_set_support.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // rename
#include <sys/file.h>
#include <sys/random.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <set>
#include <sstream>
#include <thread>

#include "flightid/core/cleanup_on_signal.h"
#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/core/sha256.h"

namespace flightid::internal::output_set {

namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = ".flightid-";  // PARENT/.KEY.flightid-...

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

bool ProcessIsAlive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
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

struct SweepEntry {
  std::string name;
  std::string what;  // "stage", "old", "tmp", "lock"
};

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

}  // namespace

std::string ErrnoText(int error) { return std::strerror(error); }

std::string Now(const char* format) {
  const std::time_t t = std::time(nullptr);
  std::tm local{};
  localtime_r(&t, &local);
  char text[32];
  std::strftime(text, sizeof text, format, &local);
  return text;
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

namespace {

// Creates the file at `path` (registered for cleanup before it is created),
// writes `contents` and leaves it open in *fd; on an error it is closed (*fd
// -1) and the errno returned.
int CreateAndWrite(const std::string& path,
                   std::string_view contents,
                   int* registration,
                   int* fd,
                   bool keep_mode = false,
                   unsigned mode = 0) {
  {
    CleanupGate gate;
    if (*registration < 0) {
      *registration = RegisterForCleanup(path, CleanupKind::kFile);
    }
    *fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  }
  if (*fd < 0) return errno;
  if (keep_mode) ::fchmod(*fd, static_cast<mode_t>(mode));
  if (!WriteAll(*fd, contents)) {
    const int error = errno;
    ::close(*fd);
    *fd = -1;
    return error;
  }
  return 0;
}

}  // namespace

int WriteNewFile(const std::string& path,
                 std::string_view contents,
                 bool sync,
                 int* registration,
                 bool keep_mode,
                 unsigned mode) {
  int fd = -1;
  int error =
      CreateAndWrite(path, contents, registration, &fd, keep_mode, mode);
  if (error != 0) return error;
  if (sync && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

int WriteNewFileStartSync(const std::string& path,
                          std::string_view contents,
                          int* registration,
                          int* fd) {
  const int error = CreateAndWrite(path, contents, registration, fd);
  // Only a hint: the fsync of FinishSync is what makes the file durable.
  if (error == 0) ::sync_file_range(*fd, 0, 0, SYNC_FILE_RANGE_WRITE);
  return error;
}

int FinishSync(int* fd) {
  if (*fd < 0) return 0;
  int error = ::fsync(*fd) == 0 ? 0 : errno;
  if (::close(*fd) != 0 && error == 0) error = errno;
  *fd = -1;
  return error;
}

void CloseUnsynced(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

void ReleaseLock(const std::string& path, int* fd, int* registration) {
  if (*fd < 0) return;
  CleanupGate gate;
  UnregisterForCleanup(*registration);
  *registration = -1;
  // The text emptied first: on ext4 the last close of an unlinked file that
  // still holds unwritten (delayed-allocation) data took 250 to 290 us, the
  // truncation, unlink and close together about 20 us (50 releases each on
  // the VM of bench/RESULTS.md). A writer refused in between names no
  // process, as one that finds a lock before its text is written.
  if (::ftruncate(*fd, 0) != 0) {
    // Released all the same: the unlink and close below do that.
  }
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

}  // namespace flightid::internal::output_set
