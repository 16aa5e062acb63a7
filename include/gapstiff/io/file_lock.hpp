/// @file
/// A lock file that survives its owner's crash: it holds the owner's pid, host name, boot id and
/// start time ("pid 1234 host h boot 0b6c... start 5678\n", the start in clock ticks after boot,
/// /proc/<pid>/stat), is created with its contents in one step (written beside it, then
/// hard-linked into place: no reader ever sees it empty), and is broken by the next process that
/// finds its owner gone (same host, and another boot, or no process with that pid, or one that
/// started at another time: the pid taken again by an unrelated process, or only its zombie).
/// The owner removes it when the lock ends, and on SIGINT, SIGTERM or SIGHUP
/// (signal_cleanup.hpp).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/signal_cleanup.hpp"

namespace gapstiff::io {

/// Who holds a lock, as its file records it.
struct LockOwner {
  long pid = 0;
  std::string host, boot;
  unsigned long long start = 0;  ///< clock ticks after boot; 0: not recorded

  /// "pid 1234 host h boot b start 5678\n"
  [[nodiscard]] std::string text() const {
    return "pid " + std::to_string(pid) + " host " + host + " boot " + boot + " start " +
           std::to_string(start) + "\n";
  }
  /// The owner recorded in `text` (nothing when it is not such a record; a record without the
  /// start time is read with start 0).
  static std::optional<LockOwner> parse(const std::string& text) {
    LockOwner o;
    char host[256] = {}, boot[64] = {};
    const int n = std::sscanf(text.c_str(), "pid %ld host %255s boot %63s start %llu", &o.pid, host,
                              boot, &o.start);
    if (n < 3 || o.pid <= 0) return std::nullopt;
    if (n == 3) o.start = 0;
    o.host = host;
    o.boot = boot;
    return o;
  }
  /// This process.
  static LockOwner self() {
    LockOwner o;
    o.pid = static_cast<long>(::getpid());
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) == 0) o.host = host;
    if (o.host.empty()) o.host = "unknown";
    const int fd = ::open("/proc/sys/kernel/random/boot_id", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      char id[64] = {};
      const ssize_t n = ::read(fd, id, sizeof id - 1);
      ::close(fd);
      for (ssize_t k = 0; k < n && id[k] != '\n'; ++k) o.boot += id[k];
    }
    if (o.boot.empty()) o.boot = "unknown";
    o.start = start_time(o.pid).value_or(0);
    return o;
  }
  /// Whether this owner is certainly gone: on this host, and another boot, or no such process,
  /// or a process of that pid that started at another time than the recorded one.
  [[nodiscard]] bool gone() const {
    const LockOwner me = self();
    if (host != me.host) return false;  // another machine's process: cannot tell
    if (boot != me.boot) return true;   // the machine has restarted since
    if (::kill(static_cast<pid_t>(pid), 0) != 0) return errno == ESRCH;
    const auto stat = ProcessStat::of(pid);
    if (!stat) return false;  // no /proc: the process exists, cannot tell more
    if (start != 0 && stat->start != start) return true;  // the pid was taken again
    return stat->state == 'Z';                            // ended, not yet reaped by its parent
  }

  /// The start time of process `pid` (clock ticks after boot), when /proc tells it.
  static std::optional<unsigned long long> start_time(long pid) {
    const auto stat = ProcessStat::of(pid);
    return stat ? std::optional<unsigned long long>(stat->start) : std::nullopt;
  }

 private:
  /// What /proc/<pid>/stat says of a process: its state (field 3) and start time (field 22).
  struct ProcessStat {
    char state = '?';
    unsigned long long start = 0;

    static std::optional<ProcessStat> of(long pid) {
      const std::string path = "/proc/" + std::to_string(pid) + "/stat";
      const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) return std::nullopt;
      char buf[1024] = {};
      const ssize_t n = ::read(fd, buf, sizeof buf - 1);
      ::close(fd);
      if (n <= 0) return std::nullopt;
      const char* paren = std::strrchr(buf, ')');  // "pid (name) S ...": the name may hold blanks
      if (paren == nullptr || paren[1] != ' ') return std::nullopt;
      ProcessStat s;
      s.state = paren[2];
      const char* p = paren + 2;
      for (int field = 3; field < 22 && p != nullptr; ++field) {
        p = std::strchr(p, ' ');
        if (p != nullptr) ++p;
      }
      if (p == nullptr || std::sscanf(p, "%llu", &s.start) != 1) return std::nullopt;
      return s;
    }
  };
};

namespace detail {

/// The whole (small) file, or nothing when it cannot be opened.
inline std::optional<std::string> read_small_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::string text;
  char buf[512];
  ssize_t n = 0;
  while ((n = ::read(fd, buf, sizeof buf)) > 0 && text.size() < 4096) {
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace detail

/// A lock held by this process: the file at path(), removed when the object ends.
class FileLock {
 public:
  /// Takes the lock at `path`, breaking it first when its owner is gone; nothing when a live
  /// process holds it. Throws output_error when the lock file cannot be made.
  static std::optional<FileLock> try_take(const std::string& path) {
    remove_registered_files_on_signals();
    const LockOwner me = LockOwner::self();
    const std::string staging = path + ".tmp-" + std::to_string(me.pid);
    for (int attempt = 0; attempt < 2; ++attempt) {
      {
        const RemoveOnSignal staging_cleanup(staging);
        const int fd = ::open(staging.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) throw output_error("cannot create the lock '" + path + "': " + error_text());
        const std::string text = me.text();
        const bool written =
            ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
        ::close(fd);
        const int linked = written ? ::link(staging.c_str(), path.c_str()) : -1;
        const int link_errno = errno;
        ::unlink(staging.c_str());
        if (linked == 0) return FileLock(path);
        if (!written || link_errno != EEXIST) {
          errno = link_errno;
          throw output_error("cannot create the lock '" + path + "': " + error_text());
        }
      }
      if (!break_if_stale(path)) return std::nullopt;
    }
    return std::nullopt;
  }

  /// The owner recorded in the lock at `path` (nothing when there is none or it is unreadable).
  static std::optional<LockOwner> owner_of(const std::string& path) {
    const auto text = detail::read_small_file(path);
    return text ? LockOwner::parse(*text) : std::nullopt;
  }

  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  FileLock(FileLock&& other) noexcept
      : path_(std::exchange(other.path_, {})), cleanup_(std::move(other.cleanup_)) {}
  FileLock& operator=(FileLock&&) = delete;
  ~FileLock() { release(); }

  [[nodiscard]] const std::string& path() const noexcept { return path_; }

  /// Removes the lock file (once).
  void release() noexcept {
    if (path_.empty()) return;
    cleanup_.clear();
    ::unlink(path_.c_str());
    path_.clear();
  }

 private:
  explicit FileLock(std::string path) : path_(std::move(path)), cleanup_(path_) {}

  static std::string error_text() { return std::strerror(errno); }

  /// Removes the lock at `path` when its owner is gone; true when it is gone now (removed here or
  /// by its owner). A lock another breaker replaced in the meantime is put back.
  static bool break_if_stale(const std::string& path) {
    const auto text = detail::read_small_file(path);
    if (!text) return errno == ENOENT;
    const auto owner = LockOwner::parse(*text);
    if (!owner || !owner->gone()) return false;  // held, or a lock of another format: wait
    const std::string aside = path + ".stale-" + std::to_string(::getpid());
    if (::rename(path.c_str(), aside.c_str()) != 0) return errno == ENOENT;
    const auto moved = detail::read_small_file(aside);
    // A fresh lock taken meanwhile (another breaker was quicker) is put back, unless yet
    // another one stands already.
    if (moved && *moved != *text) (void)::link(aside.c_str(), path.c_str());
    ::unlink(aside.c_str());
    return true;
  }

  std::string path_;
  RemoveOnSignal cleanup_;
};

}  // namespace gapstiff::io
