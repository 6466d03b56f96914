// Internal to the core layer: what the output-set transactions
// (flightid/core/output_set.h; OutputFolder in output_set.cc, OutputFiles in
// output_files.cc, OutputFolderReader in output_folder_reader.cc) share: the
// resolved paths and the names of their temporaries PARENT/.KEY.flightid-*,
// whole-file reads and writes with fsync, the lock files, the sweep of the
// temporaries of dead writers, and the checks that an output is not an input.
#pragma once

#include <sys/stat.h>

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flightid::internal::output_set {

// strerror(3) of an errno.
std::string ErrnoText(int error);
// Local time, e.g. "2026-01-31 14:02:11".
std::string Now(const char* format = "%Y-%m-%d %H:%M:%S");
// "a folder", "a FIFO (named pipe)", ... of a file mode, for messages.
std::string KindOf(mode_t mode);
// lstat(2): true when `path` exists (a symbolic link itself).
bool Lstat(const std::string& path, struct stat* st);

// Absolute, "." and ".." removed, symbolic links of the existing prefix (and
// of the last component, when it resolves) followed, no trailing '/'.
std::string ResolveOutput(const std::string& given);
std::string Parent(const std::string& path);
std::string BaseName(const std::string& path);
// The name in PARENT/.KEY.flightid-*: the output's own name unless it is too
// long to carry the suffixes within NAME_MAX.
std::string KeyOf(const std::string& name);
// PARENT/.KEY.flightid-lock.
std::string LockPath(const std::string& parent, const std::string& key);
// PARENT/.KEY.flightid-WHAT-PID-RANDOM, a temporary of this process.
std::string Suffixed(const std::string& parent,
                     const std::string& key,
                     const std::string& what);
// The entries of `dir` but "." and "..", sorted; *error: 0 or the errno of
// opendir(3).
std::vector<std::string> ListFolder(const std::string& dir, int* error);
// fsync(2) of a file or folder by path.
void SyncPath(const std::string& path);

// Reads `fd` to its end.
bool ReadAll(int fd, std::string* bytes);
// Writes `contents` to a new file at `path` (registered for cleanup before it
// is created). Returns 0 or the errno.
int WriteNewFile(const std::string& path,
                 std::string_view contents,
                 bool sync,
                 int* registration,
                 bool keep_mode = false,
                 unsigned mode = 0);
// Writes `contents` to a new file at `path` as WriteNewFile does and starts
// its write-back without waiting for it (sync_file_range(2)); the file stays
// open in *fd for FinishSync. The next file is made and written while this
// one goes to the disk: the three files of `flightid fit --out` on ATTAS were
// durable in about 0.7 ms less than with an fsync after each (the median
// write phase of 31 runs, 5.3-5.8 ms against 4.6-4.9, the 2-core VM of
// bench/RESULTS.md). Returns 0 or the errno.
int WriteNewFileStartSync(const std::string& path,
                          std::string_view contents,
                          int* registration,
                          int* fd);
// fsync(2), then close(2), of a file WriteNewFileStartSync wrote; *fd is -1
// after. Returns 0 or the errno.
int FinishSync(int* fd);
// close(2) without the fsync (the file is written again, dropped or removed);
// *fd is -1 after.
void CloseUnsynced(int* fd);

// Unlinks the lock file, then lets go of it.
void ReleaseLock(const std::string& path, int* fd, int* registration);
// The whole text of a file, "" when it cannot be read.
std::string ReadSmallFile(const std::string& path);
// Takes the lock of an output for a transaction and writes who holds it.
// A lock held by a live writer is refused at once; one held for a moment by
// another writer's sweep, or by a writer that has not yet written its name,
// is waited for (up to a second).
int AcquireLock(const std::string& path,
                const std::string& label,
                const std::string& command,
                bool folder,
                int* registration);

// Splits ".KEY.flightid-WHAT[-PID-HEX]"; false for any other name.
bool ParseTemporary(const std::string& name,
                    std::string* key,
                    std::string* what);
// The sweep of a parent folder (see output_set.h). own_keys: the keys whose
// locks this writer holds, with the output names.
void Sweep(const std::string& parent,
           const std::map<std::string, std::string>& own_keys);

// dev and inode of an existing input, with its canonical path.
struct InputFile {
  std::string given;
  std::string canonical;
  struct stat st;
};

// The inputs of the options and every file the process has read
// (inputs_read.h).
std::vector<InputFile> StatInputs(const std::vector<std::string>& listed);
// `path` lies below `folder` (both resolved).
bool IsInside(const std::string& path, const std::string& folder);
// The same device and inode.
bool SameFile(const struct stat& a, const struct stat& b);
// The input (listed, or read by the process since the folder was opened) that
// `path` is, or nullptr.
std::optional<InputFile> InputAt(const std::string& path,
                                 const std::vector<std::string>& listed);

// "NAME.tmp-PID" of a flightid that wrote no record, PID dead: NAME returned.
bool IsEarlierTemporary(const std::string& entry, std::string* name);
// Up to three names for a one-line message (control characters as '?').
std::string JoinSome(const std::vector<std::string>& names);

}  // namespace flightid::internal::output_set
