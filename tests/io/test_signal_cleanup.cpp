// A run stopped by SIGINT or SIGTERM leaves no staging file behind, and a commit of several
// outputs that a signal interrupts is completed (all or none), never half done. Each case runs in
// a child process (fork) that the signal ends; the parent looks at the folder afterwards.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "child_signals.hpp"
#include "gapstiff/io/atomic_file.hpp"
#include "gapstiff/io/output_set.hpp"
#include "gapstiff/io/signal_cleanup.hpp"
#include "temp_dir.hpp"

using gapstiff_test::program_signals;
using gapstiff_test::read_bytes;
using gapstiff_test::TempDir;
using gapstiff_test::write_bytes;

namespace {

/// Runs `body` in a child process and returns the signal that ended it (0: it exited).
template <class Body>
int signal_that_ended(Body&& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? WTERMSIG(status) : 0;
}

}  // namespace

TEST_CASE("a registered staging file is removed when SIGTERM or SIGINT ends the run",
          "[io][signals][reliability]") {
  for (const int sig : {SIGTERM, SIGINT}) {
    const TempDir dir;
    const std::string staging = dir / "out.csv.tmp-1";
    const int ended = signal_that_ended([&] {
      program_signals();
      write_bytes(staging, std::string(1 << 20, 'x'));
      const gapstiff::io::RemoveOnSignal cleanup(staging);
      ::raise(sig);
      ::pause();  // not reached: the signal ends the process after the cleanup
    });
    CAPTURE(sig);
    CHECK(ended == sig);  // the process still ends by the signal (the shell sees 128 + sig)
    CHECK(dir.names().empty());
  }
}

TEST_CASE("a path no longer registered is left alone by the cleanup", "[io][signals]") {
  const TempDir dir;
  const std::string kept = dir / "kept.csv";
  const int ended = signal_that_ended([&] {
    program_signals();
    write_bytes(kept, "a,b\n");
    { const gapstiff::io::RemoveOnSignal cleanup(kept); }
    ::raise(SIGTERM);
  });
  CHECK(ended == SIGTERM);
  CHECK(read_bytes(kept) == "a,b\n");
}

TEST_CASE("a SIGTERM during a commit of several outputs waits until all are in place",
          "[io][signals][reliability]") {
  const TempDir dir;
  write_bytes(dir / "a.json", "old a");
  write_bytes(dir / "b.csv", "old b");
  const int ended = signal_that_ended([&] {
    program_signals();
    const gapstiff::io::SignalDeferral commit;  // as OutputSet::commit holds one
    gapstiff::io::StagedFile a(dir / "a.json", "new a");
    gapstiff::io::StagedFile b(dir / "b.csv", "new b");
    a.name();
    b.name();
    ::raise(SIGTERM);  // arrives between the renames
    a.publish();
    b.publish();
  });
  CHECK(ended == SIGTERM);
  CHECK(read_bytes(dir / "a.json") == "new a");
  CHECK(read_bytes(dir / "b.csv") == "new b");
  CHECK(dir.names() == std::vector<std::string>{"a.json", "b.csv"});
}

TEST_CASE("a SIGTERM while outputs are staged leaves the previous files and nothing else",
          "[io][signals][reliability]") {
  const TempDir dir;
  write_bytes(dir / "a.json", "old a");
  const int ended = signal_that_ended([&] {
    program_signals();
    gapstiff::io::StagedFile a(dir / "a.json", std::string(1 << 20, 'n'));
    a.name();  // a named temporary file, as on a file system without O_TMPFILE
    ::raise(SIGTERM);
    a.publish();
  });
  CHECK(ended == SIGTERM);
  CHECK(read_bytes(dir / "a.json") == "old a");
  CHECK(dir.names() == std::vector<std::string>{"a.json"});
}
