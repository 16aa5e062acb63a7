// The error types of errors.hpp: one-line messages in the documented layouts.
#include <catch2/catch.hpp>
#include <gapstiff/errors.hpp>
#include <string>

TEST_CASE("input_error names the file, line and column, or the option", "[errors]") {
  const gapstiff::input_error at("data.csv", 7, 3, "column 'G_MPa': not a number: \"abc\"");
  CHECK(std::string(at.what()) == "data.csv:7:3: error: column 'G_MPa': not a number: \"abc\"");
  CHECK(at.source() == "data.csv");
  CHECK(at.line() == 7);
  CHECK(at.column() == 3);
  CHECK(at.reason() == "column 'G_MPa': not a number: \"abc\"");

  const gapstiff::input_error line_only("scene.data", 12, 0, "atom id 0 out of range");
  CHECK(std::string(line_only.what()) == "scene.data:12: error: atom id 0 out of range");

  const gapstiff::input_error option("--probe-steps", "0 is out of range; allowed: >= 100");
  CHECK(std::string(option.what()) == "--probe-steps: error: 0 is out of range; allowed: >= 100");
  CHECK(option.line() == 0);
}

TEST_CASE("error messages stay on one line", "[errors]") {
  const gapstiff::input_error e("a\nb.csv", 1, 1, "bad\tvalue\x01");
  CHECK(std::string(e.what()) == "a\\nb.csv:1:1: error: bad\\tvalue\\x01");
  CHECK(std::string(gapstiff::run_error("step 3\r\n").what()) == "step 3\\r\\n");
  CHECK(std::string(gapstiff::output_error("x\x7f").what()) == "x\\x7f");
  CHECK(gapstiff::one_line("plain") == "plain");
}
