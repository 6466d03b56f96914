// The paths a process removes when SIGINT, SIGTERM or SIGHUP ends it: the
// staging folders, temporaries and lock files of the output sets it is writing
// (output_set.h). A signal-safe handler unlinks the registered files, removes
// the registered folders, then lock files, restores the signal's previous
// disposition and raises it again, so the process still ends with that signal.
//
// Every change to the file system that a cleanup must see (creating a
// registered path, renaming a staging folder into place) happens while a
// CleanupGate is held: a signal that arrives then is acted on when the last
// gate closes, so the handler never runs between "registered" and "created",
// nor between the two renames of a commit. Paths are registered before they
// are created and unregistered before their name can mean something else.
//
// Signals that were ignored when the first gate opened stay ignored (nohup,
// background jobs). A forked child starts with an empty registry. SIGKILL
// cannot be caught: what it leaves is removed by the next writer of the same
// parent folder (output_set.h, "sweep").
#pragma once

#include <string>

namespace flightid::internal {

enum class CleanupKind {
  kFile,      // unlink(2), first
  kFolder,    // rmdir(2), after the files (the folder is then empty)
  kLockFile,  // unlink(2), last
};

// While one lives, a cleanup waits. Opening the first gate installs the
// handlers. Gates nest and may be held by several threads at once.
class CleanupGate {
 public:
  CleanupGate();
  ~CleanupGate();
  CleanupGate(const CleanupGate&) = delete;
  CleanupGate& operator=(const CleanupGate&) = delete;
};

// Call with a gate held. Returns the registration, or -1 when the path does
// not fit (longer than 4095 bytes, or 1024 paths registered at once); such a
// path is left for the next run's sweep.
int RegisterForCleanup(const std::string& path, CleanupKind kind);
// Call with a gate held; -1 is ignored.
void UnregisterForCleanup(int registration);

}  // namespace flightid::internal
