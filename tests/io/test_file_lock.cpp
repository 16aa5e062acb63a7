// A lock file records its owner; a lock whose owner is gone is broken by the next process, a lock
// of a live owner is not, and SIGINT releases the lock of the process it ends.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <string>

#include "child_signals.hpp"
#include "gapstiff/io/file_lock.hpp"
#include "temp_dir.hpp"

using gapstiff::io::FileLock;
using gapstiff::io::LockOwner;
using gapstiff_test::program_signals;
using gapstiff_test::TempDir;
using gapstiff_test::write_bytes;

namespace {

/// The pid of a process that has ended (a child reaped at once).
pid_t ended_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}
}  // namespace

TEST_CASE("a lock records its owner and is released when it ends", "[io][lock]") {
  const TempDir dir;
  const std::string path = dir / "m.ckpt.lock";
  {
    auto lock = FileLock::try_take(path);
    REQUIRE(lock);
    const auto owner = FileLock::owner_of(path);
    REQUIRE(owner);
    CHECK(owner->pid == static_cast<long>(::getpid()));
    CHECK_FALSE(owner->gone());
    CHECK_FALSE(FileLock::try_take(path));  // held by a live process: this one
  }
  CHECK(dir.names().empty());
}

TEST_CASE("a lock whose owner is gone is broken, one of a live owner is kept",
          "[io][lock][reliability]") {
  const TempDir dir;
  const std::string path = dir / "m.ckpt.lock";
  LockOwner dead = LockOwner::self();
  dead.pid = static_cast<long>(ended_pid());
  write_bytes(path, dead.text());
  {
    auto lock = FileLock::try_take(path);
    REQUIRE(lock);
    CHECK(FileLock::owner_of(path)->pid == static_cast<long>(::getpid()));
  }
  LockOwner rebooted = LockOwner::self();
  rebooted.boot = "another-boot";
  rebooted.pid = 1;  // alive now, but from before a restart
  write_bytes(path, rebooted.text());
  CHECK(FileLock::try_take(path));

  LockOwner live = LockOwner::self();
  live.pid = static_cast<long>(::getppid());
  live.start = LockOwner::start_time(live.pid).value();
  write_bytes(path, live.text());
  CHECK_FALSE(FileLock::try_take(path));
  LockOwner older_format = live;
  older_format.start = 0;  // a record without the start time: a live pid keeps it
  std::string text = older_format.text();
  write_bytes(path, text.substr(0, text.find(" start")) + "\n");
  CHECK(FileLock::owner_of(path)->start == 0);
  CHECK_FALSE(FileLock::try_take(path));
  LockOwner elsewhere = dead;
  elsewhere.host = "another-host";  // cannot be told from here: kept
  write_bytes(path, elsewhere.text());
  CHECK_FALSE(FileLock::try_take(path));
}

TEST_CASE("a lock whose owner's pid was taken again by another process is broken",
          "[io][lock][reliability]") {
  const TempDir dir;
  const std::string path = dir / "m.ckpt.lock";
  // The parent stands for the unrelated process that got the dead owner's pid: alive, but
  // started at another time than the one the lock records.
  LockOwner reused = LockOwner::self();
  reused.pid = static_cast<long>(::getppid());
  const unsigned long long started = LockOwner::start_time(reused.pid).value();
  CHECK(started > 0);
  reused.start = started + 1;
  write_bytes(path, reused.text());
  REQUIRE(FileLock::owner_of(path)->start == started + 1);
  CHECK(FileLock::owner_of(path)->gone());
  {
    auto lock = FileLock::try_take(path);
    REQUIRE(lock);
    CHECK(FileLock::owner_of(path)->pid == static_cast<long>(::getpid()));
    CHECK(FileLock::owner_of(path)->start == LockOwner::start_time(::getpid()).value());
  }
  reused.start = started;  // the same process: kept
  write_bytes(path, reused.text());
  CHECK_FALSE(FileLock::owner_of(path)->gone());
  CHECK_FALSE(FileLock::try_take(path));
}

TEST_CASE("SIGINT releases the lock of the process it ends", "[io][lock][reliability]") {
  const TempDir dir;
  const std::string path = dir / "m.ckpt.lock";
  const pid_t pid = ::fork();
  if (pid == 0) {
    program_signals();
    auto lock = FileLock::try_take(path);
    ::raise(SIGINT);
    ::_exit(lock ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK(dir.names().empty());
}
