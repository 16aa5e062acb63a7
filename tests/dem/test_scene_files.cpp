// Scene files a peer hands us, refused by name before any memory or work is given to them:
// checkpoints (magic, version, checksum, counts, indices, flags, finite values, the neighbour
// grid's size) and LAMMPS data files (the atom count against the file's length, the decompressed
// size). Corrupt checkpoints are made by editing a sound one and sealing it again with a checksum
// computed here (FNV-1a, 64 bits, written out in the test), so each check is reached on its own.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "gapstiff/dem/checkpoint.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/io/process.hpp"

using namespace gapstiff::dem;
using Catch::Contains;

namespace {

Simulation three_spheres() {
  Simulation s;
  s.cell.length = {0.01, 0.01, 0.01};
  add_sphere(s.bodies, s.spheres, Phase::fine, 0.002, 0.002, 0.002, 0.75e-3, 2650);
  add_sphere(s.bodies, s.spheres, Phase::fine, 0.0034, 0.002, 0.002, 0.75e-3, 2650);
  add_sphere(s.bodies, s.spheres, Phase::coarse, 0.007, 0.007, 0.007, 3e-3, 2650);
  s.neighbors.skin = 0.2e-3;
  s.dt = 1e-7;
  return s;
}

/// The bytes with their last 8 replaced by the FNV-1a (64-bit) checksum of the others.
std::string reseal(std::string bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::size_t k = 0; k + 8 < bytes.size(); ++k) {
    h ^= static_cast<unsigned char>(bytes[k]);
    h *= 1099511628211ULL;
  }
  std::memcpy(&bytes[bytes.size() - 8], &h, 8);
  return bytes;
}

/// The refusal's message of reading `bytes` as a checkpoint.
std::string refusal(const std::string& bytes) {
  try {
    (void)read_checkpoint(bytes, "c.ckpt");
  } catch (const gapstiff::input_error& e) {
    return e.what();
  }
  return "accepted";
}

std::string with_change(void (*change)(Simulation&)) {
  Simulation s = three_spheres();
  change(s);
  return checkpoint_bytes(s);
}

}  // namespace

TEST_CASE("a checkpoint reads back what was saved, and names every fault of a damaged one",
          "[dem][checkpoint][reliability]") {
  const Simulation s = three_spheres();
  const std::string good = checkpoint_bytes(s);
  const Simulation back = read_checkpoint(good, "c.ckpt");
  CHECK(back.bodies.x == s.bodies.x);
  CHECK(back.spheres.radius == s.spheres.radius);
  CHECK(back.cell.length == s.cell.length);

  // magic, version, checksum, truncation
  std::string v1 = good;
  v1[0] = 1;  // little-endian: the low byte of the magic is the version's
  CHECK_THAT(refusal(reseal(v1)),
             Contains("c.ckpt: error: gapstiff DEM checkpoint version 1; this gapstiff reads "
                      "version 2 only"));
  CHECK_THAT(refusal("not a checkpoint at all"), Contains("not a gapstiff DEM checkpoint"));
  std::string flipped = good;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x10);
  CHECK_THAT(refusal(flipped), Contains("checksum mismatch"));
  CHECK_THAT(refusal(good.substr(0, good.size() / 2)), Contains("checksum mismatch"));

  // indices, values, the cell
  CHECK_THAT(refusal(with_change([](Simulation& x) { x.spheres.body[1] = 99; })),
             Contains("checkpoint: sphere 1 belongs to body 99 of 3"));
  CHECK_THAT(refusal(with_change([](Simulation& x) { x.bodies.sphere_count[2] = 5; })),
             Contains("body 2's spheres 2 + 5 pass the 3 spheres"));
  CHECK_THAT(refusal(with_change(
                 [](Simulation& x) { x.bodies.x[1] = std::numeric_limits<double>::quiet_NaN(); })),
             Contains("a body value is not finite"));
  CHECK_THAT(refusal(with_change([](Simulation& x) { x.spheres.radius[0] = -1.0; })),
             Contains("sphere 0 has radius -1 (allowed: finite and > 0)"));
  CHECK_THAT(refusal(with_change([](Simulation& x) {
               x.cell.length = {1.0, 1.0, 1.0};
             })),
             Contains("neighbour-grid cells"));
  CHECK_THAT(refusal(with_change([](Simulation& x) { x.material.poisson = 0.7; })),
             Contains("checkpoint: material: Poisson ratio must be in (-1, 0.5)"));
  CHECK_THAT(refusal(with_change([](Simulation& x) { x.bodies.phase[0] = Phase{7}; })),
             Contains("body 0 has phase 7"));

  // the clump flag: after the magic, the cell (9 doubles), 18 body arrays of 3 doubles, 5 empty
  // ones, the phases (3 bytes) and the sphere ranges (2 x 3 uint32), each with its count
  const std::size_t flag = 8 + 72 + 18 * (8 + 24) + 5 * 8 + (8 + 3) + 2 * (8 + 12);
  REQUIRE(good[flag] == 0);
  std::string bad_flag = good;
  bad_flag[flag] = 7;
  CHECK_THAT(refusal(reseal(bad_flag)), Contains("checkpoint flag at byte " + std::to_string(flag) +
                                                 " is 7 (allowed: 0 or 1)"));

  // a count past the file's length (the first body array's)
  std::string huge = good;
  const std::uint64_t count = std::uint64_t{1} << 60;
  std::memcpy(&huge[80], &count, 8);
  CHECK_THAT(refusal(reseal(huge)), Contains("truncated gapstiff DEM checkpoint"));
}

TEST_CASE("a LAMMPS data file's counts and size are bounded before they are used",
          "[dem][lammps][reliability]") {
  const std::string dir = std::filesystem::temp_directory_path() / "gapstiff-scene-files";
  std::filesystem::create_directories(dir);
  const std::string many = dir + "/many.data";
  std::ofstream(many) << "title\n\n1000000000 atoms\n1 atom types\n\n0 1 xlo xhi\n0 1 ylo yhi\n"
                         "0 1 zlo zhi\n\nAtoms # sphere\n\n1 1 0.1 2650 0.5 0.5 0.5\n";
  try {
    (void)lammps::read_data(many, Material{});
    FAIL("accepted");
  } catch (const gapstiff::input_error& e) {
    CHECK_THAT(e.what(), Contains("many.data: error: the header announces 1000000000 atoms; a "
                                  "file of "));
  }
  // 4 MiB of line breaks in a gzip file of a few kB, read with a bound of 1 MiB: stopped there.
  gapstiff::io::ProgramOptions o;
  o.input = std::string(std::size_t{4} << 20, '\n');
  const auto gz = gapstiff::io::run_program({"gzip", "-c"}, o);
  REQUIRE(gz.ok());
  REQUIRE(gz.output.size() < 100000);
  const std::string bomb = dir + "/bomb.data.gz";
  std::ofstream(bomb, std::ios::binary) << gz.output;
  lammps::ImportOptions opt;
  opt.max_bytes = std::size_t{1} << 20;
  try {
    (void)lammps::read_data(bomb, Material{}, opt);
    FAIL("accepted");
  } catch (const gapstiff::input_error& e) {
    CHECK_THAT(e.what(), Contains("bomb.data.gz: error: decompresses to more than the 1 MiB an "
                                  "input may have"));
  }
  std::filesystem::remove_all(dir);
}
