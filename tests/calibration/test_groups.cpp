// Groups: every material of the bundled real data fitted on its own equals an independent
// least-squares fit of ln G = ln(A sigma_r) - alpha ln e + n ln(sigma / sigma_r), solved here by
// its normal equations (Cramer's rule on the 3 x 3 system), with the standard errors of
// s^2 (X'X)^-1; a group whose data cannot identify alpha says so and leaves the others' fits;
// a transcription error planted in one group is flagged by its line (studentized residual > 3).
#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gapstiff/calibration/groups.hpp"
#include "gapstiff/calibration/outliers.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/calibration/report.hpp"
#include "gapstiff/io/read_file.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
namespace cal = gapstiff::calibration;

namespace {

using Matrix3 = std::array<std::array<double, 3>, 3>;

double determinant(const Matrix3& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/// The least-squares fit of one group: coefficients (ln(A sigma_r), alpha, n), their standard
/// errors, and the RMSE of ln G.
struct PlainFit {
  std::array<double, 3> b{};
  std::array<double, 3> se{};
  double rmse = 0.0;
};

PlainFit normal_equations(const std::vector<cal::Measurement>& rows, double sigma_r) {
  Matrix3 xtx{};
  std::array<double, 3> xty{};
  for (const cal::Measurement& m : rows) {
    const std::array<double, 3> x{1.0, -std::log(m.e), std::log(m.sigma3 / sigma_r)};
    for (int i = 0; i < 3; ++i) {
      xty[i] += x[i] * std::log(m.G);
      for (int j = 0; j < 3; ++j) xtx[i][j] += x[i] * x[j];
    }
  }
  const double det = determinant(xtx);
  PlainFit f;
  for (int k = 0; k < 3; ++k) {
    Matrix3 mk = xtx;
    for (int i = 0; i < 3; ++i) mk[i][k] = xty[i];
    f.b[k] = determinant(mk) / det;
  }
  double rss = 0.0;
  for (const cal::Measurement& m : rows) {
    const double r =
        std::log(m.G) - (f.b[0] - f.b[1] * std::log(m.e) + f.b[2] * std::log(m.sigma3 / sigma_r));
    rss += r * r;
  }
  const auto n = static_cast<double>(rows.size());
  f.rmse = std::sqrt(rss / n);
  const double s2 = rss / (n - 3.0);
  // Diagonal of (X'X)^-1: the cofactor of each diagonal element over the determinant.
  const int o[3][2] = {{1, 2}, {0, 2}, {0, 1}};
  for (int k = 0; k < 3; ++k) {
    const int a = o[k][0];
    const int c = o[k][1];
    const double cofactor = xtx[a][a] * xtx[c][c] - xtx[a][c] * xtx[c][a];
    f.se[k] = std::sqrt(s2 * cofactor / det);
  }
  return f;
}

}  // namespace

TEST_CASE("each material of the bundled real data is its own least-squares fit", "[groups]") {
  cal::ReadOptions read;
  read.group_by = "material";
  const cal::Dataset data =
      cal::read_csv(std::string(GAPSTIFF_EXAMPLES_DATA) + "/clean-sands.csv", read);
  const std::vector<cal::GroupFit> fits = cal::calibrate_groups(data);
  const std::vector<std::string> expected = {"Hostun", "Jumunjin", "Ottawa",      "Toyoura",
                                             "Berlin", "Fujian",   "Ottawa-one-e"};
  REQUIRE(fits.size() == expected.size());
  std::size_t rows = 0;
  const double sigma_r = 100e3;
  for (std::size_t g = 0; g < fits.size(); ++g) {
    const cal::GroupFit& f = fits[g];
    INFO(f.name);
    CHECK(f.name == expected[g]);
    rows += f.data.rows.size();
    for (const cal::Measurement& m : f.data.rows) CHECK(m.group == f.name);
    if (f.name == "Ottawa-one-e") {
      CHECK_FALSE(f.result);
      CHECK_THAT(f.failure, Contains("alpha cannot be identified"));
      CHECK_THAT(f.failure, Contains("only one matrix void ratio e_m = 0.58"));
      continue;
    }
    REQUIRE(f.result);
    const PlainFit plain = normal_equations(f.data.rows, sigma_r);
    const auto& P = f.result->parameters;
    CHECK_THAT(P[cal::ln_A].value, WithinRel(std::exp(plain.b[0]) / sigma_r, 1e-8));
    CHECK_THAT(P[cal::alpha_index].value, WithinAbs(plain.b[1], 1e-8));
    CHECK_THAT(P[cal::n_index].value, WithinAbs(plain.b[2], 1e-8));
    CHECK_THAT(f.result->goodness.rmse_ln, WithinRel(plain.rmse, 1e-8));
    // The intervals: A's by the delta method (se(A) = A se(ln A)), alpha's and n's directly.
    CHECK_THAT(P[cal::ln_A].se, WithinRel(P[cal::ln_A].value * plain.se[0], 1e-6));
    CHECK_THAT(P[cal::alpha_index].se, WithinRel(plain.se[1], 1e-6));
    CHECK_THAT(P[cal::n_index].se, WithinRel(plain.se[2], 1e-6));
  }
  CHECK(rows == data.rows.size());
}

TEST_CASE("groups keep the file's order and their rows' order", "[groups]") {
  const cal::Dataset d = cal::parse_csv(
      "group,e,psi_a,sigma_kPa,G_MPa\nb,0.6,0,100,90\na,0.7,0,100,80\nb,0.65,0,50,60\n", "t.csv");
  const std::vector<cal::Group> groups = cal::split_groups(d);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0].name == "b");
  REQUIRE(groups[0].data.rows.size() == 2);
  CHECK(groups[0].data.rows[0].line == 2);
  CHECK(groups[0].data.rows[1].line == 4);
  CHECK(groups[1].name == "a");
  CHECK(groups[1].data.source == "t.csv");
}

TEST_CASE("a planted transcription error is flagged by its line, and only it",
          "[groups][outliers]") {
  const std::string path = std::string(GAPSTIFF_EXAMPLES_DATA) + "/clean-sands.csv";
  const std::string text = gapstiff::io::read_file(path);
  // A decimal slip in one Ottawa row: 97.21 MPa written as 9.721.
  const std::string row = "Ottawa,0.653,0,150.0,97.21\n";
  const std::size_t at = text.find(row);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(row, at + 1) == std::string::npos);
  std::string planted = text;
  planted.replace(at, row.size(), "Ottawa,0.653,0,150.0,9.721\n");
  const auto planted_line = static_cast<std::size_t>(std::count(
                                text.begin(), text.begin() + static_cast<long>(at), '\n')) +
                            1;

  cal::ReadOptions read;
  read.group_by = "material";
  const auto ottawa = [&](const std::string& csv) {
    for (cal::GroupFit& g : cal::calibrate_groups(cal::parse_csv(csv, "t.csv", read))) {
      if (g.name == "Ottawa") return g;
    }
    FAIL("no Ottawa group");
    return cal::GroupFit{};
  };
  const cal::GroupFit clean = ottawa(text);
  REQUIRE(clean.result);
  CHECK(cal::outlier_rows(*clean.result).empty());
  CHECK(cal::outlier_lines(*clean.result) == "-");

  const cal::GroupFit dirty = ottawa(planted);
  REQUIRE(dirty.result);
  const std::vector<std::size_t> flagged = cal::outlier_rows(*dirty.result);
  REQUIRE(flagged.size() == 1);
  const cal::RowResult& r = dirty.result->rows[flagged.front()];
  CHECK(r.line == planted_line);
  CHECK(r.studentized < -cal::outlier_threshold);
  CHECK(cal::outlier_lines(*dirty.result) == std::to_string(planted_line));
  // The report and the JSON list it.
  const std::string report =
      cal::text_report(dirty.data, *dirty.result, cal::ReportContext{"t.csv", nullptr, "Ottawa"});
  CHECK_THAT(report, Contains("Outliers (|studentized residual| > 3): 1 row(s)"));
  CHECK_THAT(report, Contains("  line " + std::to_string(planted_line) + ": G = 9.721 MPa"));
  const nlohmann::json j =
      cal::json_report(dirty.data, *dirty.result, cal::ReportContext{"t.csv", nullptr, "Ottawa"});
  REQUIRE(j["outliers"]["rows"].size() == 1);
  CHECK(j["outliers"]["rows"][0]["line"] == planted_line);
  // The picture circles it: one outlier block with its measured G.
  const std::string script = cal::gnuplot_script(dirty.data, *dirty.result, "fit.svg", "t");
  CHECK_THAT(script, Contains("$O << EOD\n"));
  CHECK_THAT(script, Contains(" 9.721 "));
  CHECK_THAT(script, Contains("title 'outlier (|t| > 3)'"));
}

TEST_CASE("the Sources row of the report keeps its columns for a long file name", "[report]") {
  const cal::Dataset d = cal::parse_csv(
      "e,psi_a,sigma_kPa,G_MPa\n0.6,0,50,80\n0.7,0,100,95\n0.65,0,200,150\n0.62,0,400,230\n",
      "t.csv");
  const cal::FitResult r = cal::calibrate(d);
  REQUIRE(r.converged);
  const std::string name = "ottawa-sand-bender-elements-laboratory-series-2024-final-v2.csv";
  const std::string report = cal::text_report(d, r, cal::ReportContext{"/lab/" + name, nullptr});
  const std::size_t head = report.find("\n  Sources");
  const std::size_t row = report.find("\n  this fit (" + name + ")");
  REQUIRE(head != std::string::npos);
  REQUIRE(row != std::string::npos);
  const std::string head_line = report.substr(head + 1, report.find('\n', head + 1) - head - 1);
  const std::string row_line = report.substr(row + 1, report.find('\n', row + 1) - row - 1);
  // The eta column starts at the same place in both lines, after the whole name and a space.
  const std::size_t eta = head_line.find("eta");
  CHECK(eta > 2 + name.size() + std::string("this fit ()").size());
  CHECK(row_line.find_first_not_of(' ', row_line.find(')') + 1) == eta);
  // No density warning: no row has a coarse fraction.
  CHECK(report.find("particle densities not given") == std::string::npos);
}
