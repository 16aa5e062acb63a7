// A header hundreds of thousands of columns wide is read in time linear in its width: the
// duplicate-name check and the column selection are hash lookups, not a scan per column (with a
// scan per column this file takes minutes; its CTest TIMEOUT fails it then).
#include <catch2/catch.hpp>
#include <gapstiff/calibration/dataset.hpp>
#include <gapstiff/io/csv.hpp>
#include <string>

namespace {
constexpr std::size_t extra_columns = 400000;

/// "e,psi_a,sigma3_kPa,G_MPa,c0,c1,...", a row of numbers, and the same again.
std::string wide_csv(bool duplicate_last) {
  std::string header = "e,psi_a,sigma3_kPa,G_MPa";
  std::string row = "0.6,0.1,100,50";
  for (std::size_t k = 0; k < extra_columns; ++k) {
    header += ",c" + std::to_string(k);
    row += ",1";
  }
  if (duplicate_last) {
    header += ",c" + std::to_string(extra_columns / 2);
    row += ",1";
  }
  return header + "\n" + row + "\n" + row + "\n";
}
}  // namespace

TEST_CASE("a header of 400,004 distinct columns is read", "[io][csv][wide]") {
  const gapstiff::io::CsvTable t = gapstiff::io::parse_csv(wide_csv(false), "wide.csv");
  CHECK(t.header.cells.size() == extra_columns + 4);
  CHECK(t.rows.size() == 2);
  CHECK(t.column("c399999") == extra_columns + 3);
}

TEST_CASE("a duplicate at the end of a wide header is found", "[io][csv][wide]") {
  CHECK_THROWS_WITH(gapstiff::io::parse_csv(wide_csv(true), "wide.csv"),
                    Catch::Contains("duplicate column 'c200000' (already given as field 200005)"));
}

TEST_CASE("a column selection out of a wide header", "[io][csv][wide]") {
  gapstiff::calibration::ReadOptions o;
  o.only_columns = {"e", "psi_a", "sigma3_kPa", "G_MPa"};
  const auto d = gapstiff::calibration::parse_csv(wide_csv(false), "wide.csv", o);
  REQUIRE(d.rows.size() == 2);
  CHECK(d.rows[1].G == 50e6);
  CHECK(d.warnings.back() == "400000 column(s) not selected and ignored");
}
