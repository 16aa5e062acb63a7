// Programs started with an argument vector: arguments reach the program byte for byte (no shell
// to interpret quotes or semicolons), standard input is fed, output and error captured, the
// output bound stops the child, and a child that quits early does not take the caller down.
#include <catch2/catch.hpp>
#include <chrono>
#include <gapstiff/io/process.hpp>
#include <string>

#include "temp_dir.hpp"

using gapstiff::io::ProgramOptions;
using gapstiff::io::run_program;

TEST_CASE("arguments reach the program unchanged, with no shell between", "[io][process]") {
  const std::string tricky = "a'b \"c\" $(echo d); e\nf `g` *";
  const auto run = run_program({"printf", "%s", tricky});
  REQUIRE(run.ok());
  CHECK(run.output == tricky);

  // The injection of a shell command through a file name: the name is one file, and no other
  // file is made (a shell would have run `touch X` in the working folder).
  const gapstiff_test::TempDir dir;
  const std::string name = "a';touch X;echo '";
  REQUIRE(run_program({"touch", dir / name}).ok());
  CHECK(dir.names() == std::vector<std::string>{name});
  CHECK_FALSE(std::filesystem::exists("X"));
}

TEST_CASE("the child runs in the working folder asked for", "[io][process]") {
  const gapstiff_test::TempDir dir;
  ProgramOptions o;
  o.working_directory = dir.path();
  const auto run = run_program({"pwd"}, o);
  REQUIRE(run.ok());
  CHECK(run.output == dir.path() + "\n");
  o.working_directory = dir / "missing";
  CHECK_FALSE(run_program({"pwd"}, o).started);
}

TEST_CASE("standard input is fed and standard output read without deadlock", "[io][process]") {
  std::string big(5u << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>('a' + i % 23);
  ProgramOptions o;
  o.input = big;
  const auto run = run_program({"cat"}, o);
  REQUIRE(run.ok());
  CHECK(run.output == big);
}

TEST_CASE("exit status, standard error and signals are reported", "[io][process]") {
  const auto failed = run_program({"sh", "-c", "echo first >&2; echo 'the reason' >&2; exit 3"});
  CHECK(failed.started);
  CHECK(failed.exit_code == 3);
  CHECK_FALSE(failed.ok());
  CHECK(failed.error == "first\nthe reason\n");
  CHECK(failed.error_summary() == "the reason");
  CHECK(failed.outcome() == "exit status 3");
  const auto killed = run_program({"sh", "-c", "kill -9 $$"});
  CHECK(killed.signal == 9);
  CHECK(killed.outcome() == "killed by signal 9");
  const auto missing = run_program({"/nonexistent/gapstiff-no-such-program", "x"});
  CHECK_FALSE(missing.started);
  CHECK(missing.start_error == "No such file or directory");
  CHECK(missing.outcome() == "not started: No such file or directory");
  CHECK_FALSE(run_program({}).started);
}

TEST_CASE("the output bound stops a child that writes without end", "[io][process]") {
  ProgramOptions o;
  o.max_output = 1u << 20;
  const auto start = std::chrono::steady_clock::now();
  const auto run = run_program({"yes", "gapstiff"}, o);
  CHECK(run.output_limit_hit);
  CHECK_FALSE(run.ok());
  CHECK(run.output.size() == o.max_output);
  CHECK(run.output.compare(0, 9, "gapstiff\n") == 0);
  CHECK(run.signal == 9);  // it was killed, it did not run on
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(30));
}

TEST_CASE("a child that quits without reading its input leaves the caller running",
          "[io][process]") {
  ProgramOptions o;
  o.input = std::string(8u << 20, 'x');  // far more than a pipe holds
  const auto run = run_program({"true"}, o);
  CHECK(run.ok());  // no SIGPIPE ended this process
  const auto head = run_program({"head", "-c", "3"}, o);
  CHECK(head.ok());
  CHECK(head.output == "xxx");
}
