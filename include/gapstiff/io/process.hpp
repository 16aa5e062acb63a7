/// @file
/// Starting an external program (gnuplot) without a shell: the program and its arguments
/// are an argument vector handed to posix_spawnp, never a command string, so a file name with
/// quotes, spaces, semicolons or line breaks is one argument and nothing else. The child's
/// standard input is fed from a string, its standard output and error are captured (standard
/// output up to a bound: past it the child is killed, so a decompression bomb cannot fill memory).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "gapstiff/errors.hpp"

extern "C" char** environ;  // POSIX: the environment handed to the child

namespace gapstiff::io {

/// What run_program() feeds the child and how much of its output it keeps.
struct ProgramOptions {
  std::string input{};  ///< written to the child's standard input, then closed
  std::size_t max_output = std::size_t{1}
                           << 30;  ///< bytes of standard output kept; past it: killed
  std::size_t max_error = std::size_t{64} << 10;  ///< bytes of standard error kept (rest dropped)
  std::string working_directory{};  ///< the child's working folder; empty: the caller's
};

/// How a program run ended.
struct ProgramRun {
  bool started = false;           ///< false: the program could not be started (see start_error)
  std::string start_error{};      ///< the system's reason when !started (e.g. "No such file ...")
  int exit_code = -1;             ///< the exit status when it exited, else -1
  int signal = 0;                 ///< the signal that ended it, else 0
  bool output_limit_hit = false;  ///< standard output exceeded max_output: it was killed
  std::string output{};           ///< its standard output (at most max_output bytes)
  std::string error{};            ///< its standard error (at most max_error bytes)

  /// Started, exited with 0, not killed.
  [[nodiscard]] bool ok() const noexcept {
    return started && exit_code == 0 && signal == 0 && !output_limit_hit;
  }
  /// "exit status 1", "killed by signal 9", "output over the limit" or "not started: REASON".
  [[nodiscard]] std::string outcome() const {
    if (!started) return "not started: " + start_error;
    if (output_limit_hit) return "stopped: its output exceeded the limit";
    if (signal != 0) return "killed by signal " + std::to_string(signal);
    return "exit status " + std::to_string(exit_code);
  }
  /// The last non-blank line of its standard error (where gnuplot and gzip put the reason),
  /// escaped to one line; "" when it wrote none.
  [[nodiscard]] std::string error_summary() const {
    std::string_view e = error;
    while (!e.empty() && (e.back() == '\n' || e.back() == '\r' || e.back() == ' ')) {
      e.remove_suffix(1);
    }
    const std::size_t start = e.find_last_of('\n');
    return one_line(start == std::string_view::npos ? e : e.substr(start + 1));
  }
};

namespace detail {

/// Closes a file descriptor on scope exit.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) noexcept : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& other) noexcept : fd_(other.release()) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) reset(other.release());
    return *this;
  }
  ~Fd() { reset(); }
  [[nodiscard]] int get() const noexcept { return fd_; }
  int release() noexcept {
    const int f = fd_;
    fd_ = -1;
    return f;
  }
  void reset(int fd = -1) noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

/// The posix_spawn attribute and file-action objects, destroyed on scope exit.
struct SpawnSetup {
  posix_spawn_file_actions_t actions{};
  posix_spawnattr_t attributes{};
  SpawnSetup() {
    ::posix_spawn_file_actions_init(&actions);
    ::posix_spawnattr_init(&attributes);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
  SpawnSetup(SpawnSetup&&) = delete;
  SpawnSetup& operator=(SpawnSetup&&) = delete;
  ~SpawnSetup() {
    ::posix_spawn_file_actions_destroy(&actions);
    ::posix_spawnattr_destroy(&attributes);
  }
};

/// Blocks SIGPIPE in this thread while it lives, so that writing to a child that has quit gives
/// EPIPE instead of ending the process; a SIGPIPE raised meanwhile is consumed, the mask restored.
class SigpipeBlock {
 public:
  SigpipeBlock() noexcept {
    ::sigemptyset(&pipe_);
    ::sigaddset(&pipe_, SIGPIPE);
    sigset_t pending;
    ::sigemptyset(&pending);
    ::sigpending(&pending);
    was_pending_ = ::sigismember(&pending, SIGPIPE) == 1;
    ::pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  SigpipeBlock(const SigpipeBlock&) = delete;
  SigpipeBlock& operator=(const SigpipeBlock&) = delete;
  SigpipeBlock(SigpipeBlock&&) = delete;
  SigpipeBlock& operator=(SigpipeBlock&&) = delete;
  ~SigpipeBlock() {
    sigset_t pending;
    ::sigemptyset(&pending);
    ::sigpending(&pending);
    if (!was_pending_ && ::sigismember(&pending, SIGPIPE) == 1) {
      const timespec now{0, 0};
      ::sigtimedwait(&pipe_, nullptr, &now);
    }
    ::pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

 private:
  sigset_t pipe_{};
  sigset_t old_{};
  bool was_pending_ = false;
};

/// Appends up to `room` bytes read from `fd` to `out`; returns false at end of file. Bytes past
/// the room are read and counted in `dropped` (so the child never blocks on a full pipe).
inline bool drain(int fd, std::string& out, std::size_t room, std::size_t& dropped) {
  std::array<char, 65536> buffer{};
  const ssize_t n = ::read(fd, buffer.data(), buffer.size());
  if (n < 0) return errno == EINTR || errno == EAGAIN;
  if (n == 0) return false;
  const auto got = static_cast<std::size_t>(n);
  const std::size_t keep = out.size() < room ? std::min(got, room - out.size()) : 0;
  out.append(buffer.data(), keep);
  dropped += got - keep;
  return true;
}

}  // namespace detail

namespace detail {

/// The three pipes to a child: its standard input, output and error (close-on-exec).
struct ChildPipes {
  Fd in_parent, in_child, out_parent, out_child, err_parent, err_child;
};

inline ChildPipes make_pipes(const std::string& program) {
  ChildPipes p;
  for (auto [parent_reads, parent, child] :
       {std::tuple{false, &p.in_parent, &p.in_child}, std::tuple{true, &p.out_parent, &p.out_child},
        std::tuple{true, &p.err_parent, &p.err_child}}) {
    std::array<int, 2> fds{-1, -1};
    if (::pipe2(fds.data(), O_CLOEXEC) != 0) {
      throw run_error("cannot create a pipe for " + program + ": " + std::strerror(errno));
    }
    parent->reset(parent_reads ? fds[0] : fds[1]);
    child->reset(parent_reads ? fds[1] : fds[0]);
  }
  return p;
}

/// Starts the child with the pipes as its standard streams, default signal handling and an empty
/// signal mask; returns its pid, or -1 with the reason in run.start_error.
inline pid_t spawn(const std::vector<std::string>& argv, const ProgramOptions& options,
                   const ChildPipes& pipes, ProgramRun& run) {
  SpawnSetup setup;
  ::posix_spawn_file_actions_adddup2(&setup.actions, pipes.in_child.get(), STDIN_FILENO);
  ::posix_spawn_file_actions_adddup2(&setup.actions, pipes.out_child.get(), STDOUT_FILENO);
  ::posix_spawn_file_actions_adddup2(&setup.actions, pipes.err_child.get(), STDERR_FILENO);
  if (!options.working_directory.empty()) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 29))
    ::posix_spawn_file_actions_addchdir_np(&setup.actions, options.working_directory.c_str());
#else
    run.start_error = "a working folder for the child is not supported on this system";
    return -1;
#endif
  }
  sigset_t all;
  sigset_t none;
  ::sigfillset(&all);
  ::sigemptyset(&none);
  ::posix_spawnattr_setsigdefault(&setup.attributes, &all);
  ::posix_spawnattr_setsigmask(&setup.attributes, &none);
  ::posix_spawnattr_setflags(&setup.attributes,
                             static_cast<short>(POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK));
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc =
      ::posix_spawnp(&pid, args.front(), &setup.actions, &setup.attributes, args.data(), environ);
  if (rc != 0) {
    run.start_error = std::strerror(rc);
    return -1;
  }
  return pid;
}

/// Feeds the input and reads standard output and error until the child closes both; kills it
/// when its output passes the bound.
inline void exchange(pid_t pid, ChildPipes& pipes, const ProgramOptions& options, ProgramRun& run) {
  const SigpipeBlock no_sigpipe;
  ::fcntl(pipes.in_parent.get(), F_SETFL, O_NONBLOCK);
  if (options.input.empty()) pipes.in_parent.reset();
  std::size_t written = 0;
  std::size_t out_dropped = 0;
  std::size_t err_dropped = 0;
  bool out_open = true;
  bool err_open = true;
  while (out_open || err_open) {
    std::array<pollfd, 3> fds{};
    nfds_t count = 0;
    if (out_open) fds[count++] = pollfd{pipes.out_parent.get(), POLLIN, 0};
    if (err_open) fds[count++] = pollfd{pipes.err_parent.get(), POLLIN, 0};
    if (pipes.in_parent.get() >= 0) fds[count++] = pollfd{pipes.in_parent.get(), POLLOUT, 0};
    if (::poll(fds.data(), count, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (nfds_t k = 0; k < count; ++k) {
      const pollfd& p = fds[k];
      if (p.revents == 0) continue;
      if (p.fd == pipes.out_parent.get()) {
        out_open = drain(p.fd, run.output, options.max_output, out_dropped);
        if (out_dropped > 0) {
          run.output_limit_hit = true;
          ::kill(pid, SIGKILL);
          out_open = false;
        }
      } else if (p.fd == pipes.err_parent.get()) {
        err_open = drain(p.fd, run.error, options.max_error, err_dropped);
      } else {
        const std::size_t left = options.input.size() - written;
        const ssize_t n = ::write(p.fd, options.input.data() + written, left);
        if (n > 0) written += static_cast<std::size_t>(n);
        if ((n < 0 && errno != EINTR && errno != EAGAIN) || written == options.input.size()) {
          pipes.in_parent.reset();  // done, or the child stopped reading: it sees end of file
        }
      }
    }
  }
  pipes.in_parent.reset();
}

/// Waits for the child and records how it ended.
inline void wait_for(pid_t pid, ProgramRun& run) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return;
  }
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
}

}  // namespace detail

/// Runs `argv[0]` (looked up on PATH when it has no '/') with the arguments `argv[1..]`, feeding
/// `options.input` to its standard input and capturing its standard output and error; waits for
/// it. Signals are reset to their defaults in the child. Never throws for the child's failure
/// (the result says how it ended); throws run_error only when the system refuses the pipes.
inline ProgramRun run_program(const std::vector<std::string>& argv,
                              const ProgramOptions& options = {}) {
  ProgramRun run;
  if (argv.empty() || argv.front().empty()) {
    run.start_error = "no program named";
    return run;
  }
  detail::ChildPipes pipes = detail::make_pipes(argv.front());
  const pid_t pid = detail::spawn(argv, options, pipes, run);
  if (pid < 0) return run;
  run.started = true;
  pipes.in_child.reset();
  pipes.out_child.reset();
  pipes.err_child.reset();
  detail::exchange(pid, pipes, options, run);
  detail::wait_for(pid, run);
  return run;
}

/// True when `argv` starts and exits with status 0 (e.g. {"gnuplot", "--version"}).
inline bool program_runs(const std::vector<std::string>& argv) { return run_program(argv).ok(); }

}  // namespace gapstiff::io
