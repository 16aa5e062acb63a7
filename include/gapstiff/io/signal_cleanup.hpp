/// @file
/// Files that must not outlive a run stopped by SIGINT, SIGTERM or SIGHUP: named staging files
/// (atomic_file.hpp) and lock files (file_lock.hpp) are registered while they exist, and the
/// handler that remove_registered_files_on_signals() installs unlinks every registered path, then
/// ends the process by the same signal (the shell sees 128 + its number). The handler does only
/// async-signal-safe work: it reads a fixed table of paths (no allocation, no lock) and calls
/// unlink, sigaction and raise.
///
/// A commit of several outputs (output_set.hpp) is a `SignalDeferral`: a signal that arrives
/// while its files are renamed into place waits until the last rename, so the outputs are
/// committed all or none whichever thread the signal reaches.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstddef>
#include <cstring>
#include <string>

namespace gapstiff::io {

namespace detail {

/// One registered path. state: 0 free, 1 being written or cleared, 2 registered.
struct CleanupSlot {
  std::atomic<int> state{0};
  char path[PATH_MAX]{};
};

inline constexpr std::size_t cleanup_slot_count = 64;
/// The table the handler reads (constant-initialised: no guard, usable from the handler).
inline CleanupSlot cleanup_slots[cleanup_slot_count];
/// Commits in progress (SignalDeferral) and the signal that arrived during one.
inline std::atomic<int> commits_in_progress{0};
inline std::atomic<int> deferred_signal{0};
inline constexpr int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP};

/// Unlinks every registered path (async-signal-safe).
inline void unlink_registered() noexcept {
  for (CleanupSlot& s : cleanup_slots) {
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  }
}

/// Removes the registered files and ends the process by `sig` (async-signal-safe).
inline void end_by_signal(int sig) noexcept {
  unlink_registered();
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);  // blocked while the handler runs: delivered, with the default action, on return
}

inline void on_cleanup_signal(int sig) noexcept {
  const int saved = errno;
  deferred_signal.store(sig);
  if (commits_in_progress.load() == 0) end_by_signal(sig);
  errno = saved;
}

}  // namespace detail

/// Installs the handler for SIGINT, SIGTERM and SIGHUP, each where its disposition is the
/// default (an ignored signal stays ignored, a handler of the program's own stays; a second call
/// finds the handler in place and changes nothing).
inline void remove_registered_files_on_signals() {
  for (const int sig : detail::cleanup_signals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = detail::on_cleanup_signal;
    ::sigemptyset(&sa.sa_mask);
    for (const int other : detail::cleanup_signals) ::sigaddset(&sa.sa_mask, other);
    sa.sa_flags = SA_RESTART;
    ::sigaction(sig, &sa, nullptr);
  }
}

/// A path registered for removal on a signal while this object lives (nothing is removed when it
/// ends normally). A path too long for the table, or a full table (64 paths), is not registered.
class RemoveOnSignal {
 public:
  RemoveOnSignal() = default;
  explicit RemoveOnSignal(const std::string& path) {
    if (path.size() >= PATH_MAX) return;
    for (std::size_t k = 0; k < detail::cleanup_slot_count; ++k) {
      int expected = 0;
      detail::CleanupSlot& s = detail::cleanup_slots[k];
      if (!s.state.compare_exchange_strong(expected, 1)) continue;
      std::memcpy(s.path, path.c_str(), path.size() + 1);
      s.state.store(2, std::memory_order_release);
      slot_ = static_cast<int>(k);
      return;
    }
  }
  RemoveOnSignal(const RemoveOnSignal&) = delete;
  RemoveOnSignal& operator=(const RemoveOnSignal&) = delete;
  RemoveOnSignal(RemoveOnSignal&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }
  RemoveOnSignal& operator=(RemoveOnSignal&& other) noexcept {
    if (this != &other) {
      clear();
      slot_ = other.slot_;
      other.slot_ = -1;
    }
    return *this;
  }
  ~RemoveOnSignal() { clear(); }

  /// Whether the path is in the table.
  [[nodiscard]] bool registered() const noexcept { return slot_ >= 0; }

  /// Takes the path out of the table (it is no longer removed on a signal).
  void clear() noexcept {
    if (slot_ < 0) return;
    detail::CleanupSlot& s = detail::cleanup_slots[static_cast<std::size_t>(slot_)];
    s.state.store(1, std::memory_order_release);
    s.path[0] = '\0';
    s.state.store(0, std::memory_order_release);
    slot_ = -1;
  }

 private:
  int slot_ = -1;
};

/// While it lives, SIGINT, SIGTERM and SIGHUP wait: the handler notes the signal and returns, and
/// the last deferral to end removes the registered files and ends the process by it.
class SignalDeferral {
 public:
  SignalDeferral() noexcept { detail::commits_in_progress.fetch_add(1); }
  SignalDeferral(const SignalDeferral&) = delete;
  SignalDeferral& operator=(const SignalDeferral&) = delete;
  SignalDeferral(SignalDeferral&&) = delete;
  SignalDeferral& operator=(SignalDeferral&&) = delete;
  ~SignalDeferral() {
    if (detail::commits_in_progress.fetch_sub(1) != 1) return;
    const int sig = detail::deferred_signal.exchange(0);
    if (sig != 0) detail::end_by_signal(sig);
  }
};

}  // namespace gapstiff::io
