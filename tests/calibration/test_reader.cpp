// CSV reader: accepted syntax, every refused input (file, line, column, reason), and a seeded
// mutation fuzz (the reader either returns valid data or throws input_error, nothing else).
#include <cmath>
#include <random>
#include <string>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/student_t.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using Catch::Matchers::WithinRel;
using gapstiff::input_error;
using gapstiff::calibration::Dataset;
using gapstiff::calibration::parse_csv;
using gapstiff::calibration::read_csv;

namespace {

struct Failure {
  std::size_t line, column;
  std::string reason, what;
};

Failure failure_of(const std::string& text) {
  try {
    (void)parse_csv(text, "t.csv");
  } catch (const input_error& e) {
    return {e.line(), e.column(), e.reason(), e.what()};
  }
  FAIL("no input_error for:\n" << text);
  return {};
}

const std::string good_header = "e,psi_a,sigma3_kPa,G_MPa\n";

}  // namespace

TEST_CASE("reader accepts BOM, CRLF, comments, quoted fields and unit suffixes", "[reader]") {
  const std::string text =
      "\xEF\xBB\xBF# a comment before the header\r\n"
      "group,e,psi_a,sigma3_MPa,G_GPa,rho_f,rho_a,mu_sigma,e_max_a,e_min_a\r\n"
      "\r\n"
      "  # indented comment\r\n"
      "\"series, 1\",0.6,0,0.1,0.08,2650,2600,1,0.9,0.35\r\n"
      "\"say \"\"hi\"\"\nnext line\", 0.55 ,0.2, 0.2 ,0.1,2650,2600,0.9,0.9,0.35\r\n";
  const Dataset d = parse_csv(text, "t.csv");
  REQUIRE(d.rows.size() == 2);
  CHECK(d.rows[0].group == "series, 1");
  CHECK(d.rows[0].sigma3 == 100e3);
  CHECK(d.rows[0].G == 80e6);
  CHECK(d.rows[0].line == 5);
  CHECK(d.rows[1].group == "say \"hi\"\nnext line");
  CHECK(d.rows[1].line == 6);
  CHECK(d.rows[1].e == 0.55);
  CHECK(d.rows[1].mu_sigma == 0.9);
  CHECK(d.rows[1].rho_a == 2600.0);
  REQUIRE(d.e_min_a);
  CHECK(*d.e_min_a == 0.35);
  CHECK(d.warnings.empty());
}

TEST_CASE("reader scales every unit suffix to SI", "[reader]") {
  const char* s[3] = {"sigma3_Pa", "sigma3_kPa", "sigma3_MPa"};
  const double ss[3] = {1.0, 1e3, 1e6};
  const char* g[3] = {"G_Pa", "G_MPa", "G_GPa"};
  const double gs[3] = {1.0, 1e6, 1e9};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Dataset d =
          parse_csv(std::string("e,psi_a,") + s[i] + "," + g[j] + "\n0.6,0,2,3\n", "t.csv");
      CHECK(d.rows[0].sigma3 == 2.0 * ss[i]);
      CHECK(d.rows[0].G == 3.0 * gs[j]);
    }
  }
}

TEST_CASE("phi_a is converted to psi_a with the densities, and back exactly", "[reader]") {
  const Dataset d =
      parse_csv("e,phi_a,sigma3_kPa,G_MPa,rho_f,rho_a\n0.5,0.3,100,100,2660,2500\n", "t.csv");
  REQUIRE(d.rows.size() == 1);
  CHECK_THAT(d.rows[0].phi_a(), WithinRel(0.3, 1e-14));
  CHECK(d.rows[0].psi_a > 0.3);  // lighter aggregates: mass fraction above... with rho_a < rho_f
  // Densities from the options when the file has none; a warning when neither gives them.
  gapstiff::calibration::ReadOptions o;
  o.rho_f = 2660;
  o.rho_a = 2500;
  const Dataset d2 = parse_csv("e,phi_a,sigma3_kPa,G_MPa\n0.5,0.3,100,100\n", "t.csv", o);
  CHECK(d2.rows[0].psi_a == d.rows[0].psi_a);
  CHECK(d2.warnings.empty());
  const Dataset d3 = parse_csv("e,phi_a,sigma3_kPa,G_MPa\n0.5,0.3,100,100\n", "t.csv");
  CHECK(d3.warnings.size() == 1);
}

TEST_CASE("psi_a is read when phi_a is given too, and the file is told", "[reader]") {
  const Dataset d = parse_csv(
      "e,psi_a,phi_a,sigma3_kPa,G_MPa,rho_f,rho_a\n0.6,0.2,0.9,100,50,2650,"
      "2650\n",
      "t.csv");
  REQUIRE(d.rows.size() == 1);
  CHECK(d.rows[0].psi_a == 0.2);  // phi_a = 0.9 (impossible with e = 0.6) is not read at all
  REQUIRE(d.warnings.size() == 1);
  CHECK_THAT(d.warnings[0], Contains("both psi_a and phi_a are given: psi_a is read"));
}

TEST_CASE("missing and empty files are refused with file, line, column", "[reader][bad]") {
  try {
    (void)read_csv("/nonexistent/dir/data.csv");
    FAIL("no error");
  } catch (const input_error& e) {
    CHECK_THAT(std::string(e.what()),
               Contains("/nonexistent/dir/data.csv: error: cannot open file for reading"));
  }
  try {
    (void)read_csv("/tmp");
    FAIL("no error");
  } catch (const input_error& e) {
    CHECK_THAT(e.reason(), Contains("is a directory"));
  }
  CHECK_THAT(failure_of("").reason, Contains("empty file"));
  CHECK_THAT(failure_of("\xEF\xBB\xBF").reason, Contains("empty file"));
  CHECK_THAT(failure_of("# only a comment\n\n").reason, Contains("no header row"));
  const Failure h = failure_of("# c\n" + good_header);
  CHECK(h.line == 3);
  CHECK_THAT(h.reason, Contains("header only"));
  CHECK_THAT(h.what, StartsWith("t.csv:3:1: error: header only"));
}

TEST_CASE("header defects: missing, unknown, duplicate columns and unit suffixes",
          "[reader][bad]") {
  CHECK_THAT(failure_of("psi_a,sigma3_kPa,G_MPa\n0,100,50\n").reason,
             Contains("missing required column 'e'"));
  CHECK_THAT(failure_of("e,sigma3_kPa,G_MPa\n0.6,100,50\n").reason, Contains("'psi_a' or 'phi_a'"));
  CHECK_THAT(failure_of("e,psi_a,G_MPa\n0.6,0,50\n").reason,
             Contains("missing required column 'sigma3_<unit>'"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa\n0.6,0,50\n").reason,
             Contains("missing required column 'G_<unit>'"));
  const Failure u = failure_of("e,psi_a,sigma3_psi,G_MPa\n0.6,0,100,50\n");
  CHECK(u.line == 1);
  CHECK(u.column == 9);
  CHECK_THAT(u.reason, Contains("unknown unit suffix 'psi'"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa,G_kPa\n0.6,0,100,50\n").reason,
             Contains("unknown unit suffix 'kPa'"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kpa,G_MPa\n0.6,0,100,50\n").reason,
             Contains("unknown unit suffix 'kpa'"));
  CHECK_THAT(failure_of("e,psi_a,sigma3,G_MPa\n0.6,0,100,50\n").reason, Contains("no unit suffix"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa,G\n0.6,0,100,50\n").reason, Contains("no unit suffix"));
  const Failure dup = failure_of("e,psi_a,sigma3_kPa,G_MPa,G_MPa\n0.6,0,100,50,50\n");
  CHECK(dup.column == 26);
  CHECK_THAT(dup.reason, Contains("duplicate column 'G_MPa'"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa,sigma3_MPa,G_MPa\n0.6,0,100,0.1,50\n").reason,
             Contains("duplicate column 'sigma3_MPa' (already given as 'sigma3_kPa'"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa,G_MPa,notes\n0.6,0,100,50,x\n").reason,
             Contains("unknown column 'notes'"));
  CHECK_THAT(failure_of("e;psi_a;sigma3_kPa;G_MPa\n0.6;0;100;50\n").reason, Contains("found ';'"));
  CHECK_THAT(failure_of("e,,sigma3_kPa,G_MPa\n0.6,0,100,50\n").reason,
             Contains("empty column name"));
}

TEST_CASE("cell defects: non-numeric, NaN, inf, empty, out of range", "[reader][bad]") {
  const Failure nn = failure_of(good_header + "0.6,0,100,50\n0.6,0,100,abc\n");
  CHECK(nn.line == 3);
  CHECK(nn.column == 11);
  CHECK_THAT(nn.what, StartsWith("t.csv:3:11: error: column 'G_MPa': not a number: \"abc\""));
  CHECK_THAT(failure_of(good_header + "0.6,0,100,50x\n").reason, Contains("not a number"));
  CHECK_THAT(failure_of(good_header + "0.6,0,100,5,0\n").reason, Contains("expected 4 fields"));
  CHECK_THAT(failure_of(good_header + "0.6,0,100\n").reason, Contains("found 3"));
  CHECK_THAT(failure_of(good_header + "nan,0,100,50\n").reason, Contains("not a finite number"));
  CHECK_THAT(failure_of(good_header + "0.6,0,inf,50\n").reason, Contains("not a finite number"));
  CHECK_THAT(failure_of(good_header + "0.6,0,100,-infinity\n").reason,
             Contains("not a finite number"));
  CHECK_THAT(failure_of(good_header + "0.6,0,100,1e999\n").reason, Contains("out of range"));
  CHECK_THAT(failure_of(good_header + "0.6,,100,50\n").reason,
             Contains("column 'psi_a': empty cell"));
  const Failure e0 = failure_of(good_header + "0,0,100,50\n");
  CHECK(e0.column == 1);
  CHECK_THAT(e0.reason, Contains("column 'e': value 0 out of range (e > 0)"));
  CHECK_THAT(failure_of(good_header + "-0.5,0,100,50\n").reason, Contains("e > 0"));
  CHECK_THAT(failure_of(good_header + "0.6,1,100,50\n").reason, Contains("0 <= psi_a < 1"));
  CHECK_THAT(failure_of(good_header + "0.6,-0.1,100,50\n").reason, Contains("0 <= psi_a < 1"));
  CHECK_THAT(failure_of("e,phi_a,sigma3_kPa,G_MPa\n0.6,1.0,100,50\n").reason,
             Contains("0 <= phi_a < 1"));
  CHECK_THAT(failure_of("e,phi_a,sigma3_kPa,G_MPa\n0.6,0.7,100,50\n").reason,
             Contains("phi_a (1 + e) < 1"));
  CHECK_THAT(failure_of(good_header + "0.6,0,-100,50\n").reason, Contains("sigma3 > 0"));
  CHECK_THAT(failure_of(good_header + "0.6,0,100,0\n").reason, Contains("G > 0"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa,G_MPa,rho_f\n0.6,0,100,50,0\n").reason,
             Contains("rho_f > 0"));
  CHECK_THAT(failure_of("e,psi_a,sigma3_kPa,G_MPa,mu_sigma\n0.6,0,100,50,-1\n").reason,
             Contains("mu_sigma > 0"));
  CHECK_THAT(
      failure_of("e,psi_a,sigma3_kPa,G_MPa,e_min_a\n0.6,0,100,50,0.35\n0.6,0,100,50,0.4\n").reason,
      Contains("differs from 0.35 on line 2"));
}

TEST_CASE("messages stay on one line whatever the file holds", "[reader][bad]") {
  // Found by the libFuzzer target: a quoted header name with a line break and a NUL.
  const Failure f = failure_of(std::string("e,\"a 2\ngroup\0x\"\n0.6,1\n", 21));
  CHECK(f.what.find('\n') == std::string::npos);
  CHECK_THAT(f.what, Contains("unknown column 'a 2\\ngroup\\x00x'"));
}

TEST_CASE("quoting defects", "[reader][bad]") {
  const Failure q = failure_of(good_header + "0.6,0,100,\"50\n");
  CHECK(q.line == 2);
  CHECK(q.column == 11);
  CHECK_THAT(q.reason, Contains("unterminated quoted field"));
  CHECK_THAT(failure_of(good_header + "0.6,0,100,\"50\"x\n").reason,
             Contains("after the closing quote"));
  CHECK_THAT(failure_of(good_header + "0.6,0,1\"00,50\n").reason,
             Contains("quote inside an unquoted field"));
  // A quoted number is still a number.
  const Dataset d = parse_csv(good_header + "0.6,0,\"100\",50\n", "t.csv");
  CHECK(d.rows[0].sigma3 == 100e3);
}

TEST_CASE("fuzz: mutated files give valid data or one input_error", "[reader][fuzz]") {
  const std::string base =
      "\xEF\xBB\xBF# c\r\ngroup,e,phi_a,sigma3_kPa,G_MPa,rho_f,rho_a,mu_sigma,e_min_a\r\n"
      "\"a,b\",0.6,0.1,100,50,2650,2600,1,0.35\r\n"
      "x,0.55,0.2,200,80,2650,2600,0.9,0.35\n";
  const std::string alphabet = ",\"\r\n#e.0123456789-+ainfNAE_\xEF\xBB\xBF;\t";
  std::mt19937_64 rng(12345);
  int accepted = 0, refused = 0;
  for (int it = 0; it < 4000; ++it) {
    std::string t = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t pos = t.empty() ? 0 : rng() % t.size();
      const char c = alphabet[rng() % alphabet.size()];
      switch (rng() % 4) {
        case 0:
          if (!t.empty()) t[pos] = c;
          break;
        case 1:
          t.insert(t.begin() + static_cast<long>(pos), c);
          break;
        case 2:
          if (!t.empty()) t.erase(pos, 1 + rng() % 3);
          break;
        default:
          t = t.substr(0, pos);
          break;
      }
    }
    try {
      const Dataset d = parse_csv(t, "f.csv");
      ++accepted;
      for (const auto& m : d.rows) {
        REQUIRE(std::isfinite(m.e));
        REQUIRE(m.e > 0.0);
        REQUIRE(m.psi_a >= 0.0);
        REQUIRE(m.psi_a < 1.0);
        REQUIRE(m.sigma3 > 0.0);
        REQUIRE(m.G > 0.0);
        REQUIRE(std::isfinite(m.G));
        REQUIRE(m.mu_sigma > 0.0);
        REQUIRE(m.line >= 1);
      }
    } catch (const input_error& e) {
      ++refused;
      const std::string w = e.what();
      REQUIRE(w.rfind("f.csv:", 0) == 0);
      REQUIRE(w.find('\n') == std::string::npos);  // one line
      REQUIRE(e.line() >= 1);
      REQUIRE(e.column() >= 1);
    }
  }
  CHECK(accepted > 100);
  CHECK(refused > 1000);
}

TEST_CASE("Student t quantiles match tables", "[stats]") {
  using gapstiff::calibration::student_t_quantile;
  CHECK_THAT(student_t_quantile(0.975, 1), WithinRel(12.7062047361747, 1e-10));
  CHECK_THAT(student_t_quantile(0.975, 2), WithinRel(4.30265272974946, 1e-10));
  CHECK_THAT(student_t_quantile(0.975, 3), WithinRel(3.18244630528371, 1e-10));
  CHECK_THAT(student_t_quantile(0.975, 10), WithinRel(2.22813885198627, 1e-10));
  CHECK_THAT(student_t_quantile(0.975, 30), WithinRel(2.04227245630124, 1e-10));
  CHECK_THAT(student_t_quantile(0.975, 1e6), WithinRel(1.95996635, 1e-6));
  CHECK_THAT(student_t_quantile(0.025, 10), WithinRel(-2.22813885198627, 1e-10));
  // Non-integer dof (Welch-Satterthwaite): the quantile inverts the CDF.
  CHECK_THAT(gapstiff::calibration::student_t_cdf(student_t_quantile(0.995, 5.5), 5.5),
             WithinRel(0.995, 1e-12));
  CHECK(student_t_quantile(0.995, 5.5) < student_t_quantile(0.995, 5.0));
  CHECK(student_t_quantile(0.995, 5.5) > student_t_quantile(0.995, 6.0));
}
