// The Abaqus *USER MATERIAL card (io/abaqus_card.hpp): written and read back, the constants are
// the same doubles bit for bit; a damaged card is refused by file:line; the PROPS of a material
// (umat_props.hpp) read back give the material.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <gapstiff/io/abaqus_card.hpp>
#include <gapstiff/umat_props.hpp>
#include <limits>
#include <string>
#include <vector>

using Catch::Contains;
using gapstiff::io::parse_user_material_card;
using gapstiff::io::user_material_card;
using gapstiff::io::UserMaterialCard;

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::string refusal(const std::string& text) {
  try {
    (void)parse_user_material_card(text, "m.inp");
  } catch (const gapstiff::input_error& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a *USER MATERIAL card read back gives its constants bit for bit", "[io][abaqus]") {
  UserMaterialCard card;
  // Values whose shortest decimal needs 17 digits, subnormals, negatives, integers.
  card.constants = {1.0 / 3.0,
                    0.1 + 0.2,
                    std::nextafter(1.0, 2.0),
                    -2.5e-310,
                    std::numeric_limits<double>::max(),
                    std::numeric_limits<double>::min(),
                    1135.2345678901234,
                    2650.0,
                    0.0,
                    -0.0,
                    1e5,
                    1.0,
                    M_PI,
                    std::exp(1.0),
                    7.0 / 9.0,
                    42.0,
                    1e-17};
  card.comments = {"first comment", "PROPS(1) A = 1.2: fitted"};
  const std::string text = user_material_card(card);
  // Eight values per data line, the last holds the rest: 17 = 8 + 8 + 1.
  CHECK_THAT(text, Contains("** first comment\n** PROPS(1) A = 1.2: fitted\n"
                            "*USER MATERIAL, CONSTANTS=17\n"));
  const UserMaterialCard back = parse_user_material_card(text, "m.inp");
  REQUIRE(back.constants.size() == card.constants.size());
  for (std::size_t i = 0; i < card.constants.size(); ++i) {
    INFO("constant " << i + 1);
    CHECK(bits(back.constants[i]) == bits(card.constants[i]));
  }
  CHECK(back.comments == card.comments);
  CHECK_FALSE(back.unsymmetric);
  card.unsymmetric = true;
  CHECK(parse_user_material_card(user_material_card(card), "m.inp").unsymmetric);
  std::size_t data_lines = 0;
  for (std::size_t at = text.find("CONSTANTS"); (at = text.find('\n', at)) != std::string::npos;
       ++at) {
    if (at + 1 < text.size()) ++data_lines;
  }
  CHECK(data_lines == 3);
}

TEST_CASE("a card inside a deck: keywords around it, blank lines, lower case, trailing commas",
          "[io][abaqus]") {
  const std::string deck =
      "*MATERIAL, NAME=SOIL\n"
      "\n"
      "*user material, constants = 10, type=MECHANICAL\n"
      " 1, 2, 3, 4, 5, 6, 7, 8\n"
      "**  a comment between data lines\n"
      "9, +10.5, \r\n"
      "*DEPVAR\n"
      " 5\n";
  const UserMaterialCard c = parse_user_material_card(deck, "deck.inp");
  CHECK(c.constants == std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10.5});
  CHECK(c.comments == std::vector<std::string>{" a comment between data lines"});
}

TEST_CASE("a damaged *USER MATERIAL card is refused by file:line", "[io][abaqus][bad]") {
  const std::string ok = "** c\n*USER MATERIAL, CONSTANTS=2\n 1.5, 2.5\n";
  CHECK(refusal(ok) == "accepted");
  CHECK_THAT(refusal("** c\n*USER MATERIAL, CONSTANTS=3\n 1.5, 2.5\n"),
             Contains("m.inp:2: error: CONSTANTS=3 but 2 constants follow"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=1\n 1.5, 2.5\n"),
             Contains("m.inp:2:7: error: more constants than CONSTANTS=1"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=2\n 1.5, x2\n"),
             Contains("m.inp:2:7: error: constant 2: 'x2' is not a finite number"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=2\n 1.5, nan\n"),
             Contains("m.inp:2:7: error: constant 2: 'nan' is not a finite number"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=2\n 1.5,, 2\n"),
             Contains("m.inp:2:6: error: constant 2: '' is not a finite number"));
  CHECK_THAT(refusal("** c\n 1.5, 2.5\n"),
             Contains("m.inp:2:1: error: a data line before the *USER MATERIAL"));
  CHECK_THAT(refusal("** only a comment\n"),
             Contains("m.inp: error: no *USER MATERIAL, CONSTANTS=N keyword line"));
  CHECK_THAT(refusal("*USER MATERIAL\n 1.5\n"),
             Contains("m.inp:1: error: *USER MATERIAL has no CONSTANTS=N parameter"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=2.5\n 1.5\n"),
             Contains("m.inp:1: error: CONSTANTS = '2.5' is not a whole number"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=-3\n 1.5\n"),
             Contains("m.inp:1: error: CONSTANTS = '-3' is not a whole number from 1 to 10000"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=1e30\n 1.5\n"),
             Contains("m.inp:1: error: CONSTANTS = '1e30' is not a whole number"));
  CHECK_THAT(refusal(ok + "*USER MATERIAL, CONSTANTS=1\n 1\n"),
             Contains("m.inp:4: error: a second *USER MATERIAL (the first is on line 2)"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=9\n 1, 2, 3, 4, 5, 6, 7, 8, 9\n"),
             Contains("m.inp:2: error: 9 values on one data line"));
  CHECK_THAT(refusal("*USER MATERIAL, CONSTANTS=9\n 1, 2, 3\n 4, 5, 6, 7, 8, 9\n"),
             Contains("m.inp:2: error: a data line of fewer than 8 values before the last"));
}

TEST_CASE("the PROPS of a material read back give the material", "[io][abaqus][umat]") {
  gapstiff::UmatMaterial m;
  m.parameters = gapstiff::Parameters<double>{1135.2, 1.31, 0.44, 1.7, 0.61, 98e3};
  m.mixture.psi_a = 0.3;
  m.mixture.rho_f = 2650.0;
  m.mixture.rho_a = 2710.0;
  m.nu = 0.25;
  m.e0 = 0.7;
  m.rule = gapstiff::Integration::backward_euler;
  const auto props = gapstiff::umat_props(m);
  // gapstiff_umat.h's order, written out.
  const std::vector<double> documented{1135.2, 1.31,   0.44, 1.7, 0.61, 0.3,
                                       2650.0, 2710.0, 0.25, 0.7, 98e3, 2.0};
  CHECK(std::vector<double>(props.begin(), props.end()) == documented);
  const gapstiff::UmatPropsReading r = gapstiff::umat_material_of_props(props.data(), 12);
  REQUIRE(r.problem.empty());
  CHECK(gapstiff::umat_props(r.material) == props);
  // Ten PROPS: sigma_r 100 kPa and the midpoint rule.
  const gapstiff::UmatPropsReading ten = gapstiff::umat_material_of_props(props.data(), 10);
  CHECK(ten.material.parameters.sigma_r == 100e3);
  CHECK(ten.material.rule == gapstiff::Integration::midpoint);
  CHECK_THAT(gapstiff::umat_material_of_props(props.data(), 9).problem, Contains("NPROPS = 9"));
  auto bad = props;
  bad[11] = 1.5;
  CHECK_THAT(gapstiff::umat_material_of_props(bad.data(), 12).problem,
             Contains("PROPS(12) (integration rule) = 1.5"));
  m.nu = 0.5;
  CHECK_THAT(gapstiff::check_umat_material(m).message(), Contains("nu (PROPS(9))"));
}
