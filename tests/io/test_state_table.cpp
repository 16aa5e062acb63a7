// A CSV of states: the state columns read and scaled to SI, each row's preset, the overrides and
// their precedence, a gapstiff-dem-series file read as it is, and every defect refused by name.
#include <catch2/catch.hpp>
#include <gapstiff/io/state_table.hpp>
#include <string>

using Catch::Contains;
using gapstiff::io::ParameterOverrides;
using gapstiff::io::parse_state_table;
namespace presets = gapstiff::presets;

TEST_CASE("states: columns in SI, presets per row, labels", "[io][states]") {
  const auto rows = parse_state_table(
      "label,preset,psi_a,sigma3_MPa,e,mu_sigma\n"
      "first,ruan-et-al,0.3,0.2,0.7,0.9\n"
      "\"second, quoted\",dem-natural,0.0,0.05,0.6,1\n",
      "s.csv", presets::dem_spherical, {});
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].label == "first");
  CHECK(rows[0].preset->key == "ruan-et-al");
  CHECK(rows[0].state.sigma3 == 200e3);
  CHECK(rows[0].state.mu_sigma == 0.9);
  CHECK(rows[0].mixture.psi_a == 0.3);
  CHECK(rows[0].mixture.rho_a == presets::ruan_et_al.rho_a);
  CHECK(rows[0].parameters.eta == presets::ruan_et_al.parameters.eta);
  CHECK(rows[1].label == "second, quoted");
  CHECK(rows[1].preset->key == "dem-natural");
  const auto unlabelled =
      parse_state_table("e,psi_a,sigma3_Pa\n0.6,0.1,1e5\n", "s.csv", presets::dem_spherical, {});
  CHECK(unlabelled[0].label == "row 1");
  CHECK(unlabelled[0].preset->key == "dem-spherical");
  CHECK(unlabelled[0].state.mu_sigma == 1.0);
}

TEST_CASE("states: a column wins over an option, an option over the preset", "[io][states]") {
  ParameterOverrides o;
  o.rho_f = 2600;
  o.rho_a = 2500;
  o.eta = 1.5;
  o.A_printed = 0.2;
  const auto rows = parse_state_table("e,psi_a,sigma3_kPa,rho_a,e_max_a\n0.6,0.1,100,2700,0.9\n",
                                      "s.csv", presets::dem_spherical, o);
  CHECK(rows[0].mixture.rho_f == 2600);
  CHECK(rows[0].mixture.rho_a == 2700);
  CHECK(rows[0].mixture.e_max_a == 0.9);
  CHECK(rows[0].parameters.eta == 1.5);
  CHECK(rows[0].parameters.A == Approx(200.0).epsilon(1e-15));  // 0.2 MPa/kPa
  CHECK(rows[0].parameters.alpha == presets::dem_spherical.parameters.alpha);
}

TEST_CASE("states: a gapstiff-dem-series header is read as it is", "[io][states]") {
  std::string header;
  std::string row;
  for (const auto& c : gapstiff::io::dem_series_columns) {
    header += std::string(header.empty() ? "" : ",") + std::string(c.name);
    const std::string v = c.name == "e"            ? "0.57"
                          : c.name == "psi_a"      ? "0.09"
                          : c.name == "sigma3_kPa" ? "50"
                          : c.name == "mu_sigma"   ? "0.98"
                          : c.unit == "text"       ? "x"
                                                   : "1";
    row += std::string(row.empty() ? "" : ",") + v;
  }
  const auto rows =
      parse_state_table(header + "\n" + row + "\n", "series.csv", presets::dem_spherical, {});
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].state.e == 0.57);
  CHECK(rows[0].mixture.psi_a == 0.09);
  CHECK(rows[0].state.sigma3 == 50e3);
  CHECK(rows[0].state.mu_sigma == 0.98);
}

TEST_CASE("states: unknown columns, presets and refused states are named", "[io][states]") {
  const auto& P = presets::dem_spherical;
  CHECK_THROWS_WITH(
      parse_state_table("e,psi_a,sigma3_kPa,mu_sigm\n0.5,0.2,100,0.9\n", "s.csv", P, {}),
      Contains("s.csv:1:20: error: unknown column 'mu_sigm' (known: e, psi_a, "
               "sigma3_Pa|sigma3_kPa|sigma3_MPa, label, preset, mu_sigma"));
  CHECK_THROWS_WITH(parse_state_table("e,psi_a,sigma3_psi\n0.5,0.2,100\n", "s.csv", P, {}),
                    Contains("s.csv:1:9: error: column 'sigma3_psi': unknown unit suffix 'psi'"));
  CHECK_THROWS_WITH(parse_state_table("e,psi_a\n0.5,0.2\n", "s.csv", P, {}),
                    "s.csv:1:8: error: missing required column 'sigma3_<unit>' (sigma3_Pa, "
                    "sigma3_kPa or sigma3_MPa)");
  CHECK_THROWS_WITH(
      parse_state_table("e,psi_a,sigma3_kPa,preset\n0.5,0.2,100,nope\n", "s.csv", P, {}),
      Contains("s.csv:2:13: error: unknown preset 'nope' (known: dem-spherical"));
  CHECK_THROWS_WITH(
      parse_state_table("e,psi_a,sigma3_kPa\n0.5,0.2,100\n0.2,0.9,100\n", "s.csv", P, {}),
      Contains("s.csv:3: error: gapstiff: phi_a = 0.75 is aggregate-sustained"));
}
