// LAMMPS scene I/O without LAMMPS: round trip, gzip, malformed files (refused naming file:line and
// the fault), boundaries, type maps.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <random>

#include "gapstiff/dem/lammps_io.hpp"

using namespace gapstiff::dem;
namespace lmp = gapstiff::dem::lammps;

namespace {
const std::string data_dir = GAPSTIFF_LAMMPS_TEST_DATA;

// a bidisperse scene with two densities, positions anywhere (also outside the cell: export wraps)
Simulation random_scene(std::uint64_t seed) {
  Simulation s;
  s.cell.length = {0.0123, 0.0117, 0.0131};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 1.5);
  for (int i = 0; i < 60; ++i) {
    const bool coarse = i % 7 == 0;
    const auto id =
        add_sphere(s.bodies, s.spheres, coarse ? Phase::coarse : Phase::fine,
                   U(rng) * s.cell.length[0], U(rng) * s.cell.length[1], U(rng) * s.cell.length[2],
                   coarse ? 3e-3 * (1 + 0.01 * U(rng)) : 0.75e-3 * (1 + 0.01 * U(rng)),
                   coarse ? 2650.0 * 3.3 : 2710.0 * 1.7);
    s.bodies.vx[id] = 1e-3 * U(rng);
    s.bodies.wz[id] = U(rng);
  }
  s.dt = 1e-7;
  s.neighbors.skin = 0.2e-3;
  return s;
}

/// The refusal of a data file: its input_error (source, line and what()).
gapstiff::input_error refusal_of(const std::string& file) {
  try {
    (void)lmp::read_data(data_dir + "/" + file, Material{});
  } catch (const gapstiff::input_error& e) {
    return e;
  }
  FAIL("no error reading " << file);
  return gapstiff::input_error(file, "accepted");
}
}  // namespace

TEST_CASE("LAMMPS round trip: export then import gives the same scene") {
  const Simulation a = random_scene(3);
  const std::string text = lmp::data_text(a);
  const Simulation b = lmp::parse_data(text, "roundtrip", a.material);
  REQUIRE(b.bodies.size() == a.bodies.size());
  for (int k = 0; k < 3; ++k) CHECK(b.cell.length[k] == a.cell.length[k]);
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    const double pa[3] = {a.bodies.x[i], a.bodies.y[i], a.bodies.z[i]};
    const double pb[3] = {b.bodies.x[i], b.bodies.y[i], b.bodies.z[i]};
    for (int k = 0; k < 3; ++k) {
      const double L = a.cell.length[k];
      double d = pb[k] - pa[k];
      d -= std::round(d / L) * L;  // same point of the periodic cell
      CHECK(std::abs(d) <= 1e-12 * L);
      CHECK(pb[k] >= 0.0);
      CHECK(pb[k] < L);
    }
    CHECK(b.spheres.radius[i] == a.spheres.radius[i]);
    CHECK(b.bodies.phase[i] == a.bodies.phase[i]);
    CHECK(b.bodies.vx[i] == a.bodies.vx[i]);
    CHECK(b.bodies.wz[i] == a.bodies.wz[i]);
    // the density written is the one read back, exactly; the mass agrees to rounding
    CHECK(lmp::body_density(b, i) == lmp::body_density(a, i));
    CHECK(b.bodies.inv_mass[i] == a.bodies.inv_mass[i]);
    CHECK(b.bodies.volume[i] == a.bodies.volume[i]);
  }
  // densities exactly: a second trip writes the identical file (17 digits round-trip doubles)
  const Simulation c = lmp::parse_data(lmp::data_text(b), "second trip", a.material);
  std::istringstream t1(lmp::data_text(b)), t2(lmp::data_text(c));
  std::string l1, l2;
  while (std::getline(t1, l1) && std::getline(t2, l2)) CHECK(l1 == l2);
  for (std::size_t i = 0; i < b.bodies.size(); ++i)
    CHECK(lmp::body_density(c, i) == lmp::body_density(b, i));
}

TEST_CASE("LAMMPS import: phases by size or by type map, image flags, gzip") {
  lmp::ImportReport rep;
  const Simulation s = lmp::read_data(data_dir + "/good.data", Material{}, {}, &rep);
  REQUIRE(s.bodies.size() == 3);
  CHECK(rep.fines == 2);
  CHECK(rep.coarse == 1);
  CHECK(s.bodies.phase[2] == Phase::coarse);
  CHECK(s.bodies.z[2] == Approx(0.006));  // image flag -1 unwrapped, then wrapped back
  CHECK(rep.had_image_flags);
  CHECK_FALSE(rep.notes.empty());
  lmp::ImportOptions o;
  o.type_map = {{1, Phase::coarse}, {2, Phase::fine}};
  const Simulation m = lmp::read_data(data_dir + "/good.data", Material{}, o);
  CHECK(m.bodies.phase[0] == Phase::coarse);
  CHECK(m.bodies.phase[2] == Phase::fine);
  o.type_map = {{1, Phase::fine}};
  CHECK_THROWS_WITH(lmp::read_data(data_dir + "/good.data", Material{}, o),
                    Catch::Contains("good.data: error: atom type 2 is not in the type map"));
  // gzip (through the gzip program)
  const std::string gz = "lammps_test_good.data.gz";
  const std::string cmd = "gzip -c '" + data_dir + "/good.data' > " + gz;
  if (std::system(cmd.c_str()) == 0) {
    const Simulation g = lmp::read_data(gz, Material{});
    REQUIRE(g.bodies.size() == 3);
    CHECK(g.bodies.x[1] == s.bodies.x[1]);
    // a truncated gzip stream is refused
    std::ifstream f(gz, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::ofstream(gz + ".cut.gz", std::ios::binary) << all.substr(0, all.size() / 2);
    CHECK_THROWS_WITH(lmp::read_data(gz + ".cut.gz", Material{}),
                      Catch::Contains("cut.gz: error: is a truncated gzip file"));
  } else {
    WARN("gzip not found: gzip import not tested");
  }
}

TEST_CASE("Coordinates far outside the box are wrapped into the cell at both rounding edges") {
  // floor(p / L) rounds to the next integer for a p just below a multiple of L: p - floor L is
  // then a tiny negative (the fuzzer's z = 46 m, image -1, in a 0.02 m box)
  const double L = 0.02;
  for (const double p :
       {46.0 - 0.02, 45.98, 1e6 * L - 1e-12, -L, -3 * L, 7 * L, 0.0, -0.0, std::nextafter(L, 0.0),
        std::nextafter(3 * L, 0.0), 7.8e28, -7.8e28, 1e300, -1e-300}) {
    const double w = wrapped(p, L);
    INFO("p = " << p << ", wrapped " << w);
    CHECK(w >= 0.0);
    CHECK(w < L);
  }
  CHECK(wrapped(0.005, L) == 0.005);
  CHECK(wrapped(0.025, L) == Approx(0.005));
  CHECK(wrapped(-0.005, L) == Approx(0.015));
  const std::string text =
      "LAMMPS data\n\n3 atoms\n2 atom types\n\n0.0 0.02 xlo xhi\n0.0 0.02 ylo yhi\n"
      "0.0 0.02 zlo zhi\n\nAtoms # sphere\n\n1 1 0.0015 2650 0.1 0.001 0.001 0 0 0\n"
      "2 1 0.006 62150 0.0026 0.001 0.001 0 0 0\n3 2 0.006 2650 0.006 0.006 046 0 0 -1\n";
  const Simulation s = lmp::parse_data(text, "far.data", Material{});
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    for (const double x : {s.bodies.x[i], s.bodies.y[i], s.bodies.z[i]}) {
      CHECK(x >= 0.0);
      CHECK(x < L);
    }
  }
  // an atom whose image in the box would keep no significant digit is refused (the fuzzer's
  // z = 7.8e28 m in a 0.02 m box)
  std::string farther = text;
  farther.replace(farther.find(" 046 "), 5, " 077777777777777777777777777777 ");
  CHECK_THROWS_WITH(lmp::parse_data(farther, "farther.data", Material{}),
                    Catch::StartsWith("farther.data:14:") &&
                        Catch::Contains("z = 7.77778e+28 m is 3.88889e+30 box lengths from the "
                                        "box (allowed: 1e+06)"));
}

TEST_CASE("LAMMPS import: malformed files are refused naming the file, the line and the fault") {
  struct Expected {
    const char* file;
    std::size_t line;  // 0: the file as a whole
    const char* fault;
  };
  for (const Expected& x :
       {Expected{"truncated.data", 13, "Atoms section ends after 2 of 3 lines"},
        Expected{"wrong_count.data", 14, "more Atoms lines than the 2 atoms the header announces"},
        Expected{"unknown_style.data", 10, "'Atoms # atomic': only atom_style sphere is read"},
        Expected{"triclinic.data", 9, "triclinic box (xy xz yz = 0.001 0 0)"},
        Expected{"missing_atoms.data", 0, "no Atoms section (file ends after the header)"},
        Expected{"does_not_exist.data", 0, "cannot open"}}) {
    const gapstiff::input_error e = refusal_of(x.file);
    INFO(e.what());
    CHECK(e.source() == data_dir + "/" + x.file);
    CHECK(e.line() == x.line);
    CHECK_THAT(e.reason(), Catch::Contains(x.fault));
  }
  // more rows than atoms, a duplicate id, columns of another style, a bad number, a bad type
  const std::string head =
      "t\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n";
  auto refusal = [](const std::string& t) -> std::string {
    try {
      (void)lmp::parse_data(t, "inline", Material{});
    } catch (const gapstiff::input_error& e) {
      return e.what();
    }
    return "accepted";
  };
  CHECK_THAT(
      refusal(head + "1 1 0.1 1 0.5 0.5 0.5\n2 1 0.1 1 0.2 0.5 0.5\n3 1 0.1 1 0.7 0.5 0.5\n"),
      Catch::StartsWith("inline:13: error: more Atoms lines than the 2 atoms"));
  CHECK_THAT(refusal(head + "1 1 0.1 1 0.5 0.5 0.5\n1 1 0.1 1 0.2 0.5 0.5\n"),
             Catch::StartsWith("inline:12: error: atom id 1 appears twice"));
  CHECK_THAT(refusal(head + "1 1 0.5 0.5 0.5\n2 1 0.2 0.5 0.5\n"),
             Catch::StartsWith("inline:11: error: 5 columns; atom_style sphere has 7"));
  CHECK_THAT(refusal(head + "1 1 0.1 1 0.5 0.5 zz\n2 1 0.1 1 0.2 0.5 0.5\n"),
             Catch::StartsWith("inline:11: error: 'zz' is not a finite number"));
  CHECK_THAT(refusal(head + "1 3 0.1 1 0.5 0.5 0.5\n2 1 0.1 1 0.2 0.5 0.5\n"),
             Catch::StartsWith("inline:11: error: atom type 3 outside 1..1"));
  // an overflowing number is refused; a subnormal one (LAMMPS's write_data prints decayed
  // velocities such as -3e-323) is a finite number and is read
  CHECK_THAT(refusal(head + "1 1 0.1 1 0.5 0.5 1e999\n2 1 0.1 1 0.2 0.5 0.5\n"),
             Catch::StartsWith("inline:11: error: '1e999' is not a finite number"));
  const Simulation sub =
      lmp::parse_data(head +
                          "1 1 0.1 1 0.5 0.5 0.5\n2 1 0.1 1 0.2 0.5 0.5\n\nVelocities\n\n"
                          "1 -3e-323 0 0 0 0 0\n2 0 0 4.9e-324 0 0 0\n",
                      "inline", Material{});
  CHECK(sub.bodies.vx[0] == -3e-323);
  CHECK(sub.bodies.vz[1] == 4.9e-324);
}

TEST_CASE("LAMMPS boundaries: only p p p is accepted") {
  CHECK_NOTHROW(lmp::check_boundary_command("boundary p p p"));
  try {
    lmp::check_boundary_command("boundary p p f");
    FAIL("accepted a fixed boundary");
  } catch (const gapstiff::input_error& e) {
    CHECK_THAT(e.reason(), Catch::Contains("axis z is 'f'") && Catch::Contains("boundary p p p"));
  }
  CHECK_THROWS_WITH(lmp::check_input_script_boundary(data_dir + "/nonperiodic.in"),
                    Catch::StartsWith(data_dir + "/nonperiodic.in:1: error: boundary"));
}

TEST_CASE("LAMMPS export: script reproduces Eq. (6) parameters, clumps refused") {
  Simulation s = random_scene(5);
  lmp::ExportOptions o;
  o.data_file = "scene.data";
  const std::string in = lmp::input_script(s, o);
  // E = 2 M (1 + nu) = 23 GPa for M = 10 GPa, nu = 0.15
  CHECK(in.find(
            "hertz/material 23000000000 0.0 0.14999999999999999 tangential mindlin/force NULL 0.0 "
            "0.29999999999999999") != std::string::npos);
  CHECK(in.find("boundary p p p") != std::string::npos);
  CHECK(in.find("read_data scene.data") != std::string::npos);
  enable_clumps(s.bodies, s.spheres);
  CHECK_THROWS_WITH(lmp::data_text(s), Catch::Contains("clumps (rigid bodies) are refused"));
}

TEST_CASE("LAMMPS type maps: type:phase pairs, malformed entries refused by name") {
  const auto m = lmp::parse_type_map("1:fine,2:coarse,3:fines", "--type-map");
  REQUIRE(m.size() == 3);
  CHECK(m.at(1) == Phase::fine);
  CHECK(m.at(2) == Phase::coarse);
  CHECK(m.at(3) == Phase::fine);
  CHECK_THROWS_WITH(lmp::parse_type_map("1:rock", "--type-map"),
                    Catch::Equals("--type-map: error: phase 'rock' (fine|coarse)"));
  CHECK_THROWS_WITH(lmp::parse_type_map("1-fine", "--type-map"),
                    Catch::Contains("entry '1-fine' (want type:fine|coarse)"));
  CHECK_THROWS_WITH(lmp::parse_type_map("x:fine", "--type-map"),
                    Catch::Contains("'x' is not an integer"));
}
