// Whole-file reading: exact bytes, every failure named, the size bound.
#include <catch2/catch.hpp>
#include <gapstiff/io/read_file.hpp>
#include <string>

#include "temp_dir.hpp"

using gapstiff::input_error;
using gapstiff::io::read_file;

TEST_CASE("a whole file is read byte for byte", "[io][read]") {
  const gapstiff_test::TempDir dir;
  const std::string bytes = std::string("a\0b\r\n\xff", 6) + std::string(200000, 'z');
  gapstiff_test::write_bytes(dir / "f.bin", bytes);
  CHECK(read_file(dir / "f.bin") == bytes);
  gapstiff_test::write_bytes(dir / "empty", "");
  CHECK(read_file(dir / "empty").empty());
}

TEST_CASE("unreadable inputs are refused by name", "[io][read]") {
  const gapstiff_test::TempDir dir;
  CHECK_THROWS_WITH(
      read_file(dir / "missing.csv"),
      dir / "missing.csv" + ": error: cannot open file for reading (No such file or directory)");
  CHECK_THROWS_WITH(read_file(dir.path()), dir.path() + ": error: is a directory, not a file");
  gapstiff_test::write_bytes(dir / "big", std::string(2000, 'x'));
  CHECK_THROWS_WITH(read_file(dir / "big", 1000),
                    dir / "big" +
                        ": error: is 2000 bytes, more than the 1000 bytes an input may "
                        "have");
  CHECK(read_file(dir / "big", 2000).size() == 2000);
  CHECK_THROWS_AS(read_file(dir / "missing.csv"), input_error);
}
