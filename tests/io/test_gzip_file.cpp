// gzip-compressed inputs: inflated in the process (zlib), known by their magic bytes, several
// members read as one file, a bound on the decompressed size (a small file that inflates to far
// more is refused quickly, without the memory), corrupt, truncated and trailing bytes refused by
// name. The compressed files are made by gzip itself, the peer whose format we read.
#include <catch2/catch.hpp>
#include <chrono>
#include <gapstiff/io/gzip_file.hpp>
#include <gapstiff/io/process.hpp>
#include <gapstiff/io/read_file.hpp>
#include <string>

#include "temp_dir.hpp"

using Catch::Contains;
using gapstiff::io::gunzip;
using gapstiff::io::read_file;
using gapstiff::io::read_file_decompressed;

namespace {
/// `bytes` compressed by gzip itself.
std::string gzip_of(const std::string& bytes) {
  gapstiff::io::ProgramOptions o;
  o.input = bytes;
  const auto run = gapstiff::io::run_program({"gzip", "-c", "-9"}, o);
  REQUIRE(run.ok());
  return run.output;
}
}  // namespace

TEST_CASE("gzip files are decompressed, whatever their name", "[io][gzip]") {
  const gapstiff_test::TempDir dir;
  std::string text;
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + " 0.5 0.25 0.125\n";
  const std::string name = dir / "it's a \"data\" file;\nreally.gz";
  gapstiff_test::write_bytes(name, gzip_of(text));
  CHECK(gapstiff::io::is_gzip(gapstiff_test::read_bytes(name)));
  CHECK(read_file_decompressed(name) == text);
  CHECK(read_file(name) != text);  // read_file does not decompress
  gapstiff_test::write_bytes(dir / "plain", text);
  CHECK(read_file_decompressed(dir / "plain") == text);  // not gzip: as it is
  CHECK(gunzip(gzip_of(""), "empty.gz").empty());
}

TEST_CASE("several gzip members are one file, as gzip reads them", "[io][gzip]") {
  const std::string a = std::string(70000, 'a') + "\n";
  const std::string b = "second member\n";
  CHECK(gunzip(gzip_of(a) + gzip_of(b) + gzip_of(""), "ab.gz") == a + b);
  // zero padding after the last member (tape blocks) is ignored, as gzip ignores it
  CHECK(gunzip(gzip_of(b) + std::string(512, '\0'), "padded.gz") == b);
}

TEST_CASE("a gzip bomb is stopped at the bound, quickly", "[io][gzip]") {
  const gapstiff_test::TempDir dir;
  const std::string bomb = gzip_of(std::string(64u << 20, '\n'));  // 64 MiB of line ends
  CHECK(bomb.size() < (1u << 20));
  gapstiff_test::write_bytes(dir / "bomb.gz", bomb);
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(
      read_file_decompressed(dir / "bomb.gz", 1u << 20),
      dir / "bomb.gz" + ": error: decompresses to more than the 1 MiB an input may have");
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(30));
  // the bound holds across members too
  const std::string half = gzip_of(std::string(600000, 'x'));
  CHECK_THROWS_WITH(gunzip(half + half, "two.gz", 1u << 20),
                    "two.gz: error: decompresses to more than the 1 MiB an input may have");
  CHECK(gunzip(half + half, "two.gz", 1200000).size() == 1200000);
}

TEST_CASE("corrupt, truncated and trailing gzip data are refused by name", "[io][gzip]") {
  const gapstiff_test::TempDir dir;
  const std::string z = gzip_of(std::string(100000, 'q') + "end");
  gapstiff_test::write_bytes(dir / "cut.gz", z.substr(0, z.size() / 2));
  CHECK_THROWS_WITH(
      read_file_decompressed(dir / "cut.gz"),
      dir / "cut.gz" + ": error: is a truncated gzip file (its data end before the gzip stream)");
  CHECK_THROWS_WITH(gunzip(z.substr(0, z.size() - 4), "no-length.gz"),
                    "no-length.gz: error: is a truncated gzip file (its data end before the gzip "
                    "stream)");
  std::string bad = z;
  bad[bad.size() - 6] = static_cast<char>(bad[bad.size() - 6] ^ 0x55);  // the CRC
  gapstiff_test::write_bytes(dir / "crc.gz", bad);
  CHECK_THROWS_WITH(read_file_decompressed(dir / "crc.gz"),
                    dir / "crc.gz" +
                        ": error: could not be decompressed: its CRC does not match the data "
                        "(corrupt)");
  std::string flipped = z;
  flipped[20] = static_cast<char>(flipped[20] ^ 0xff);  // inside the deflate data
  CHECK_THROWS_WITH(gunzip(flipped, "flip.gz"), Contains("flip.gz: error: could not be"));
  CHECK_THROWS_WITH(gunzip(z + "garbage", "tail.gz"),
                    "tail.gz: error: has 7 bytes after the end of its gzip data, which are not "
                    "gzip");
  CHECK_THROWS_WITH(gunzip("plain text", "plain.txt"),
                    "plain.txt: error: is not gzip data (no gzip magic number)");
  CHECK_THROWS_WITH(gunzip(z.substr(0, 2), "magic-only.gz"), Contains("magic-only.gz: error: "));
}
