#include "flightid/core/cleanup_on_signal.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>

namespace flightid::internal {
namespace {

constexpr int kSlots = 1024;
constexpr int kPathBytes = 4096;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

// A slot's state and its path are kept in separate arrays, both zero and
// constant-initialized: the registry costs nothing at start-up, and a scan
// reads 4 KiB of states rather than touching every page of the 4 MiB of paths.
// g_kind[i] is 0 when slot i is free, -1 while it is being filled, and
// otherwise 1 + CleanupKind.
std::atomic<int> g_kind[kSlots] = {};
char g_path[kSlots][kPathBytes] = {};

// > 0: gates open; 0: none; -1: a cleanup has begun and the process is ending.
std::atomic<int> g_gate{0};
// The signal that arrived while a gate was open (0: none).
std::atomic<int> g_pending_signal{0};
struct sigaction g_previous[65];
std::atomic<bool> g_installed[65];

void RemoveRegistered() {
  for (int kind : {1 + static_cast<int>(CleanupKind::kFile),
                   1 + static_cast<int>(CleanupKind::kFolder),
                   1 + static_cast<int>(CleanupKind::kLockFile)}) {
    for (int i = 0; i < kSlots; ++i) {
      if (g_kind[i].load(std::memory_order_acquire) != kind) continue;
      if (kind == 1 + static_cast<int>(CleanupKind::kFolder)) {
        ::rmdir(g_path[i]);
      } else {
        ::unlink(g_path[i]);
      }
      g_kind[i].store(0, std::memory_order_release);
    }
  }
}

// Async-signal-safe: unlink, rmdir, sigaction and raise only.
void CleanUpAndRaise(int signal_number) {
  const int saved_errno = errno;
  RemoveRegistered();
  if (signal_number > 0 && signal_number < 65 &&
      g_installed[signal_number].load()) {
    ::sigaction(signal_number, &g_previous[signal_number], nullptr);
  }
  g_pending_signal.store(0);
  ::raise(signal_number);
  // Only reached when the previous disposition does not end the process:
  // writers may go on (their staging is gone, so their next write fails).
  g_gate.store(0);
  errno = saved_errno;
}

void OnSignal(int signal_number) {
  g_pending_signal.store(signal_number);
  int expected = 0;
  if (g_gate.compare_exchange_strong(expected, -1)) {
    CleanUpAndRaise(signal_number);
  }
  // Otherwise a gate is open: the thread that closes the last one cleans up.
}

void ClearInChild() {
  for (std::atomic<int>& kind : g_kind) kind.store(0);
  g_gate.store(0);
  g_pending_signal.store(0);
}

void Install() {
  for (int s : kSignals) {
    struct sigaction current;
    if (::sigaction(s, nullptr, &current) != 0) continue;
    if (current.sa_handler == SIG_IGN) continue;  // nohup, background jobs
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = &OnSignal;
    sigemptyset(&action.sa_mask);
    for (int other : kSignals) sigaddset(&action.sa_mask, other);
    action.sa_flags = SA_RESTART;
    // The disposition to restore is known before the handler can run: a
    // signal that arrived between the handler's installation and a later
    // g_installed = true found nothing to restore, raised itself into its own
    // handler again, and the process spun in that handler instead of ending
    // (tests/core/output_set_kill_test: a writer killed with SIGINT just as it
    // installed its handler ran on at full CPU until the test's timeout).
    g_previous[s] = current;
    g_installed[s] = true;
    if (::sigaction(s, &action, nullptr) != 0) g_installed[s] = false;
  }
  ::pthread_atfork(nullptr, nullptr, &ClearInChild);
}

}  // namespace

CleanupGate::CleanupGate() {
  static std::once_flag installed;
  std::call_once(installed, &Install);
  for (;;) {
    int open = g_gate.load();
    if (open < 0) {
      // Another thread is cleaning up before the process ends.
      ::pause();
      continue;
    }
    if (g_gate.compare_exchange_weak(open, open + 1)) return;
  }
}

CleanupGate::~CleanupGate() {
  if (g_gate.fetch_sub(1) != 1) return;
  const int pending = g_pending_signal.load();
  if (pending == 0) return;
  int expected = 0;
  if (g_gate.compare_exchange_strong(expected, -1)) CleanUpAndRaise(pending);
}

int RegisterForCleanup(const std::string& path, CleanupKind kind) {
  if (path.size() >= static_cast<size_t>(kPathBytes)) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    // Claimed with a value the handler skips, filled, then published.
    if (!g_kind[i].compare_exchange_strong(expected, -1)) continue;
    std::memcpy(g_path[i], path.c_str(), path.size() + 1);
    g_kind[i].store(1 + static_cast<int>(kind), std::memory_order_release);
    return i;
  }
  return -1;
}

void UnregisterForCleanup(int registration) {
  if (registration < 0 || registration >= kSlots) return;
  g_kind[registration].store(0, std::memory_order_release);
}

}  // namespace flightid::internal
