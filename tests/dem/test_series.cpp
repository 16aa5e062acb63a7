// The Table 1 case list and the CSV layout of the series runner.
#include <algorithm>
#include <catch2/catch.hpp>

#include "gapstiff/dem/series.hpp"

using namespace gapstiff::dem;

TEST_CASE("Table 1 case list: 16 cases and aggregate counts scaled with the fines") {
  const auto cases = table1_cases();
  REQUIRE(cases.size() == 16);
  int spheres = 0, natural = 0;
  for (const auto& c : cases) {
    spheres += c.shape == AggregateShape::sphere;
    natural += c.shape == AggregateShape::natural;
    CHECK(c.paper_e.size() == c.stresses_kPa.size());
    CHECK(scaled_aggregates(c, 20000) == c.paper_N_a);
    // the paper's N_f: about 40 fines removed per aggregate (its volume over a fine's at e_m ~0.6)
    if (c.paper_N_a > 0) CHECK((20000.0 - c.paper_N_f) / c.paper_N_a == Approx(40.5).margin(2.5));
  }
  CHECK(spheres == 8);
  CHECK(natural == 5);
  CHECK(scaled_aggregates(cases[4], 2000) == 20);
}

TEST_CASE("A CSV row has as many fields as the header") {
  const auto cases = table1_cases();
  StateResult s;
  s.sigma3_target = 100e3;
  s.probe.curve.push_back({5e-6, 1e-6, 1, 2, 0});
  s.probe.curve.push_back({1e-5, 2e-6, 1, 2, 0});
  const std::string row = csv_row(cases[1], 2000, 1, 0.035, 1.0, 1e-5, s, 1);
  const std::string head = csv_header();
  CHECK(std::count(row.begin(), row.end(), ',') == std::count(head.begin(), head.end(), ','));
  CHECK(row.rfind("S1-psi8.1,1,dense,sphere,2000,1,", 0) == 0);
}
