// An output that is an input (by device and inode: another spelling, a hard link, a symbolic
// link) or another output is refused before any work, naming both.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <gapstiff/io/same_file.hpp>
#include <string>

#include "temp_dir.hpp"

using gapstiff::input_error;
using gapstiff::io::refuse_overlapping_files;

TEST_CASE("an output that is the input, however spelt, is refused", "[io][same-file]") {
  const gapstiff_test::TempDir dir;
  const std::string in = dir / "a.csv";
  gapstiff_test::write_bytes(in, "e,psi_a\n");
  std::filesystem::create_directory(dir / "sub");
  REQUIRE(::link(in.c_str(), (dir / "hard.csv").c_str()) == 0);
  REQUIRE(::symlink(in.c_str(), (dir / "soft.csv").c_str()) == 0);
  for (const std::string& out :
       {in, dir.path() + "/./a.csv", dir / "sub/../a.csv", dir / "hard.csv", dir / "soft.csv"}) {
    CAPTURE(out);
    CHECK_THROWS_WITH(refuse_overlapping_files({{"the input", in}}, {{"--json", out}}),
                      "--json: error: '" + out + "' is the same file as the input '" + in +
                          "': the run would replace its input");
  }
  CHECK_THROWS_AS(refuse_overlapping_files({{"the input", in}}, {{"--json", in}}), input_error);
  CHECK(gapstiff_test::read_bytes(in) == "e,psi_a\n");
  // Other files, and outputs not asked for, pass.
  refuse_overlapping_files({{"the input", in}},
                           {{"--json", dir / "a.json"}, {"--plot", ""}, {"--residuals", ""}});
}

TEST_CASE("two outputs on one file are refused, existing or not", "[io][same-file]") {
  const gapstiff_test::TempDir dir;
  const std::string in = dir / "a.csv";
  gapstiff_test::write_bytes(in, "x");
  // A folder that does not exist cannot be told apart: writing there fails by name later.
  refuse_overlapping_files({},
                           {{"--json", dir / "o.json"}, {"--residuals", dir / "sub/../o.json"}});
  std::filesystem::create_directory(dir / "sub");
  CHECK_THROWS_WITH(
      refuse_overlapping_files({{"the input", in}}, {{"--json", dir / "o.json"},
                                                     {"--residuals", dir / "sub/../o.json"}}),
      "--residuals: error: '" + dir / "sub/../o.json" + "' is the same file as --json '" +
          dir / "o.json" + "': two outputs cannot share a file");
  gapstiff_test::write_bytes(dir / "o.json", "{}");
  CHECK_THROWS_AS(
      refuse_overlapping_files({}, {{"--json", dir / "o.json"}, {"--plot", dir / "./o.json"}}),
      input_error);
  refuse_overlapping_files({}, {{"--json", dir / "o.json"}, {"--plot", dir / "o.svg"}});
}
