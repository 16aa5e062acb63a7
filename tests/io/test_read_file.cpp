// Whole-file reading: exact bytes, every failure named, the size bound, and gzip files
// decompressed without a shell with a bound on the decompressed size (a small file that inflates
// to far more is refused quickly, without the memory).
#include <catch2/catch.hpp>
#include <chrono>
#include <gapstiff/io/process.hpp>
#include <gapstiff/io/read_file.hpp>
#include <string>

#include "temp_dir.hpp"

using Catch::Contains;
using Catch::StartsWith;
using gapstiff::input_error;
using gapstiff::io::read_file;
using gapstiff::io::read_file_decompressed;

namespace {
/// `bytes` compressed by gzip itself (the peer whose format we read).
std::string gzip_of(const std::string& bytes) {
  gapstiff::io::ProgramOptions o;
  o.input = bytes;
  const auto run = gapstiff::io::run_program({"gzip", "-c", "-9"}, o);
  REQUIRE(run.ok());
  return run.output;
}
}  // namespace

TEST_CASE("a whole file is read byte for byte", "[io][read]") {
  const gapstiff_test::TempDir dir;
  const std::string bytes = std::string("a\0b\r\n\xff", 6) + std::string(200000, 'z');
  gapstiff_test::write_bytes(dir / "f.bin", bytes);
  CHECK(read_file(dir / "f.bin") == bytes);
  CHECK(read_file_decompressed(dir / "f.bin") == bytes);  // not gzip: as it is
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

TEST_CASE("gzip files are decompressed, whatever their name", "[io][read][gzip]") {
  const gapstiff_test::TempDir dir;
  std::string text;
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + " 0.5 0.25 0.125\n";
  const std::string name = dir / "it's a \"data\" file;\nreally.gz";
  gapstiff_test::write_bytes(name, gzip_of(text));
  CHECK(gapstiff::io::is_gzip(gapstiff_test::read_bytes(name)));
  CHECK(read_file_decompressed(name) == text);
  CHECK(read_file(name) != text);  // read_file does not decompress
}

TEST_CASE("a gzip bomb is stopped at the bound, quickly", "[io][read][gzip]") {
  const gapstiff_test::TempDir dir;
  const std::string bomb = gzip_of(std::string(64u << 20, '\n'));  // 64 MiB of line ends
  CHECK(bomb.size() < (1u << 20));
  gapstiff_test::write_bytes(dir / "bomb.gz", bomb);
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(
      read_file_decompressed(dir / "bomb.gz", 1u << 20),
      dir / "bomb.gz" + ": error: decompresses to more than the 1 MiB an input may have");
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(30));
}

TEST_CASE("corrupt and truncated gzip files are refused with gzip's reason", "[io][read][gzip]") {
  const gapstiff_test::TempDir dir;
  const std::string z = gzip_of(std::string(100000, 'q') + "end");
  gapstiff_test::write_bytes(dir / "cut.gz", z.substr(0, z.size() / 2));
  CHECK_THROWS_WITH(read_file_decompressed(dir / "cut.gz"),
                    StartsWith(dir / "cut.gz" + ": error: gzip could not decompress it (exit "
                                                "status 1: gzip: stdin: unexpected end of file"));
  std::string bad = z;
  bad[bad.size() - 6] = static_cast<char>(bad[bad.size() - 6] ^ 0x55);  // the CRC
  gapstiff_test::write_bytes(dir / "crc.gz", bad);
  CHECK_THROWS_WITH(read_file_decompressed(dir / "crc.gz"),
                    Contains("gzip could not decompress it"));
}
