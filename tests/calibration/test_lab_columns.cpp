// Lab files as labs write them: column aliases (each maps as documented, two names for one
// quantity are refused), shear-wave velocities with a bulk or a dry density (G = rho Vs^2,
// compared with the same data given as G), and groups taken from any column.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
using gapstiff::input_error;
using gapstiff::calibration::Dataset;
using gapstiff::calibration::parse_csv;
using gapstiff::calibration::ReadOptions;

namespace {

std::string reason_of(const std::string& text, const ReadOptions& o = {}) {
  try {
    (void)parse_csv(text, "t.csv", o);
  } catch (const input_error& e) {
    return e.reason();
  }
  FAIL("no input_error for:\n" << text);
  return {};
}

}  // namespace

TEST_CASE("every stress and modulus alias maps to its field in SI", "[reader][aliases]") {
  struct Alias {
    const char* name;
    bool stress;
    double to_si;
  };
  const Alias aliases[] = {
      {"sigma_Pa", true, 1.0}, {"sigma_kPa", true, 1e3}, {"sigma_MPa", true, 1e6},
      {"p_Pa", true, 1.0},     {"p_kPa", true, 1e3},     {"p_MPa", true, 1e6},
      {"Gmax_Pa", false, 1.0}, {"Gmax_MPa", false, 1e6}, {"Gmax_GPa", false, 1e9},
      {"G0_Pa", false, 1.0},   {"G0_MPa", false, 1e6},   {"G0_GPa", false, 1e9}};
  for (const Alias& a : aliases) {
    const std::string header = a.stress ? std::string("e,psi_a,") + a.name + ",G_MPa\n"
                                        : std::string("e,psi_a,sigma3_kPa,") + a.name + "\n";
    const Dataset d = parse_csv(header + "0.6,0,7,9\n", "t.csv");
    INFO(a.name);
    REQUIRE(d.rows.size() == 1);
    CHECK(d.rows[0].sigma3 == (a.stress ? 7.0 * a.to_si : 7e3));
    CHECK(d.rows[0].G == (a.stress ? 9e6 : 9.0 * a.to_si));
    // The chosen mapping names the alias and its unit.
    const std::string field = a.stress ? "sigma3" : "G";
    const std::string name = a.name;
    const std::string unit = name.substr(name.find('_') + 1);
    CHECK(std::find(d.columns.begin(), d.columns.end(),
                    name + " -> " + field + " (" + unit + ")") != d.columns.end());
  }
}

TEST_CASE("two names for one quantity are refused as ambiguous, by name", "[reader][aliases]") {
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,p_kPa,G_MPa\n0.6,0,1,2,3\n"),
             Contains("ambiguous columns 'sigma_kPa' and 'p_kPa'"));
  CHECK_THAT(reason_of("e,psi_a,sigma3_kPa,sigma_kPa,G_MPa\n0.6,0,1,2,3\n"),
             Contains("ambiguous columns 'sigma3_kPa' and 'sigma_kPa'"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Gmax_MPa,G0_MPa\n0.6,0,1,2,3\n"),
             Contains("ambiguous columns 'Gmax_MPa' and 'G0_MPa'"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,G_MPa,Vs_mps\n0.6,0,1,2,3\n"),
             Contains("ambiguous: both 'G_MPa' and 'Vs_mps'"));
  // An alias without a unit, or with an unknown one, is refused like the field's own stem.
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Gmax\n0.6,0,1,2\n"),
             Contains("column 'Gmax' has no unit suffix (use G_Pa, G_MPa or G_GPa)"));
  CHECK_THAT(reason_of("e,psi_a,p_psi,G_MPa\n0.6,0,1,2\n"),
             Contains("column 'p_psi': unknown unit suffix 'psi'"));
  // Choosing one of them with a column selection reads that one.
  ReadOptions o;
  o.only_columns = {"e", "psi_a", "p_kPa", "G_MPa"};
  const Dataset d = parse_csv("e,psi_a,sigma_kPa,p_kPa,G_MPa\n0.6,0,1,2,3\n", "t.csv", o);
  CHECK(d.rows[0].sigma3 == 2e3);
}

TEST_CASE("p_kPa of a gapstiff-dem-series file stays unread beside its sigma3_kPa",
          "[reader][aliases]") {
  const Dataset d =
      parse_csv("e,psi_a,sigma3_kPa,p_kPa,G_MPa\n0.6,0,100,150,50\n", "dem-series.csv");
  CHECK(d.rows[0].sigma3 == 100e3);
  REQUIRE(d.warnings.size() == 1);
  CHECK_THAT(d.warnings[0], Contains("1 column(s) of a gapstiff-dem-series file not read"));
}

TEST_CASE("a velocity with a bulk density gives the same data as G", "[reader][velocity]") {
  // G = rho Vs^2: rho = 1950 kg/m3, Vs = 250 m/s -> 121.875 MPa; 1600, 180 -> 51.84 MPa.
  const Dataset g =
      parse_csv("e,psi_a,sigma_kPa,G_MPa\n0.65,0,100,121.875\n0.80,0,50,51.84\n", "g.csv");
  for (const char* vs : {"Vs_mps", "Vs_m_per_s"}) {
    const Dataset v = parse_csv(
        std::string("e,psi_a,sigma_kPa,") + vs + ",rho\n0.65,0,100,250,1950\n0.80,0,50,180,1600\n",
        "v.csv");
    INFO(vs);
    REQUIRE(v.rows.size() == g.rows.size());
    for (std::size_t i = 0; i < g.rows.size(); ++i) {
      CHECK_THAT(v.rows[i].G, WithinRel(g.rows[i].G, 1e-14));
      CHECK(v.rows[i].e == g.rows[i].e);
      CHECK(v.rows[i].sigma3 == g.rows[i].sigma3);
    }
    CHECK_THAT(v.modulus_from, Contains("bulk density column 'rho'"));
  }
  CHECK_THAT(g.modulus_from, Contains("'G_MPa'"));
}

TEST_CASE("a velocity of a dry specimen takes rho_d = rho_s / (1 + e)", "[reader][velocity]") {
  // rho_s = 2650, e = 0.65: rho_d = 1606.0606... kg/m3; Vs = 200 m/s.
  const double rho_d = 2650.0 / 1.65;
  const Dataset d = parse_csv("e,psi_a,sigma_kPa,Vs_mps,rho_f\n0.65,0,100,200,2650\n", "dry.csv");
  CHECK_THAT(d.rows[0].G, WithinRel(rho_d * 200.0 * 200.0, 1e-14));
  CHECK_THAT(d.modulus_from, Contains("dry density rho_d = rho_s / (1 + e)"));
  // The particle density from the option.
  ReadOptions o;
  o.rho_f = 2650.0;
  const Dataset d2 = parse_csv("e,psi_a,sigma_kPa,Vs_mps\n0.65,0,100,200\n", "dry.csv", o);
  CHECK(d2.rows[0].G == d.rows[0].G);
  CHECK_THAT(d2.modulus_from, Contains("--rho-f"));
  // A mixture: the solids' density from psi_a, rho_f and rho_a: 1/rho_s = psi/rho_a + (1-psi)/rho_f.
  const Dataset m = parse_csv(
      "e,psi_a,sigma_kPa,Vs_mps,rho_f,rho_a,e_min_a\n0.5,0.4,100,300,2700,2500,0.4\n", "mix.csv");
  const double rho_s = 1.0 / (0.4 / 2500.0 + 0.6 / 2700.0);
  CHECK_THAT(m.rows[0].G, WithinRel(rho_s / 1.5 * 300.0 * 300.0, 1e-14));
}

TEST_CASE("missing or bad densities for a velocity are refused, by name", "[reader][velocity]") {
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Vs_mps\n0.65,0,100,200\n"),
             Contains("column 'Vs_mps' needs a density for G = rho Vs^2"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Vs_mps,rho_f\n0.65,0.3,100,200,2650\n"),
             Contains("rho_f and rho_a"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Vs_mps,rho\n0.65,0,100,200,1.95\n"),
             Contains("column 'rho': value 1.95 out of range (a bulk density in kg/m3"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Vs_mps,rho\n0.65,0,100,200,-1900\n"),
             Contains("column 'rho': value -1900 out of range"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,Vs_mps,rho\n0.65,0,100,200,\n"),
             Contains("column 'rho': empty cell"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,G_MPa,rho\n0.65,0,100,200,1900\n"),
             Contains("column 'rho' (bulk density) is read with a velocity column"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa\n0.65,0,100\n"),
             Contains("missing required column 'G_<unit>'"));
}

TEST_CASE("groups come from any column, which the mapping names", "[reader][groups]") {
  ReadOptions o;
  o.group_by = "material";
  const Dataset d = parse_csv(
      "material,e,psi_a,sigma_kPa,G_MPa,group\nOttawa,0.6,0,100,90,x\nToyoura,0.7,0,100,80,y\n",
      "t.csv", o);
  REQUIRE(d.rows.size() == 2);
  CHECK(d.rows[0].group == "Ottawa");
  CHECK(d.rows[1].group == "Toyoura");
  CHECK(d.columns.front() == "material -> group");
  REQUIRE(d.warnings.size() == 1);
  CHECK_THAT(d.warnings[0], Contains("column 'group' not read"));
  CHECK_THAT(reason_of("e,psi_a,sigma_kPa,G_MPa\n0.6,0,100,90\n", o),
             Contains("the group column 'material' is not in the header"));
  CHECK_THAT(reason_of("material,e,psi_a,sigma_kPa,G_MPa\n,0.6,0,100,90\n", o),
             Contains("column 'material': empty cell"));
}

TEST_CASE("no density warning when no row has a coarse fraction", "[reader]") {
  CHECK(
      parse_csv("e,psi_a,sigma_kPa,G_MPa\n0.6,0,100,90\n0.7,0,50,60\n", "t.csv").warnings.empty());
  CHECK(parse_csv("e,psi_a,sigma_kPa,G_MPa\n0.6,0.2,100,90\n", "t.csv").warnings.size() == 1);
}
