// Atomic output: a process killed (SIGKILL) while writing leaves the previous file intact and no
// half-written or temporary file behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <gapstiff/io/atomic_file.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.hpp"

namespace {
std::string make_temp_dir() {
  char tmpl[] = "/tmp/gapstiff-atomic-XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  REQUIRE(d != nullptr);
  return d;
}

/// The names in `dir`, sorted.
std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string slurp(const std::string& path) { return gapstiff_test::read_bytes(path); }
}  // namespace

TEST_CASE("Atomic write replaces the file whole", "[io][atomic]") {
  const std::string dir = make_temp_dir();
  const std::string path = dir + "/results.csv";
  gapstiff::io::write_file_atomically(path, "old\n");
  CHECK(slurp(path) == "old\n");
  gapstiff::io::write_file_atomically(path, "new contents\n");
  CHECK(slurp(path) == "new contents\n");
  CHECK(list_dir(dir) == std::vector<std::string>{"results.csv"});
  {
    gapstiff::io::AtomicOutput out(path);
    out.stream() << "never committed\n";
  }  // destroyed without commit(): nothing written
  CHECK(slurp(path) == "new contents\n");
  CHECK_THROWS_WITH(gapstiff::io::write_file_atomically(dir + "/no-such-dir/x.csv", "x"),
                    Catch::Contains("no-such-dir/x.csv"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("SIGKILL during a write leaves the previous file and nothing else", "[io][atomic]") {
  const std::string dir = make_temp_dir();
  const std::string path = dir + "/results.csv";
  const std::string old_contents = "the previous, complete results\n";
  const std::string new_contents(256u << 20, 'x');  // 256 MiB: the write takes a while
  int killed_mid_write = 0;
  for (int attempt = 0; attempt < 6; ++attempt) {
    gapstiff::io::write_file_atomically(path, old_contents);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        gapstiff::io::write_file_atomically(path, new_contents);
      } catch (...) {
        ::_exit(3);
      }
      ::_exit(0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + 10 * attempt));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string now = slurp(path);
    CAPTURE(attempt, now.size());
    // Either the old file or the whole new one: never a partial file.
    REQUIRE((now == old_contents || now.size() == new_contents.size()));
    if (WIFSIGNALED(status) && now == old_contents) ++killed_mid_write;
    // No temporary or half file left beside it.
    CHECK(list_dir(dir) == std::vector<std::string>{"results.csv"});
  }
  // The test is only meaningful if some kills landed during the write.
  CHECK(killed_mid_write > 0);
  std::filesystem::remove_all(dir);
}
