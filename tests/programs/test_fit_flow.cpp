// From a fit to predictions: gapstiff-calibrate --json writes the fit file that
// gapstiff-evaluate --fit and gapstiff-umat-driver --fit read; the constants it carries give the
// same output, bit for bit, as the same constants typed by hand; a damaged file is refused by
// name with exit code 2.
#include <catch2/catch.hpp>
#include <cstdio>
#include <gapstiff/io/process.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../io/temp_dir.hpp"

using Catch::Contains;
using gapstiff_test::read_bytes;
using gapstiff_test::TempDir;
using gapstiff_test::write_bytes;

namespace {

const std::string calibrate = GAPSTIFF_CALIBRATE;
const std::string evaluate = GAPSTIFF_EVALUATE;
const std::string umat_driver = GAPSTIFF_UMAT_DRIVER;
const std::string data = GAPSTIFF_EXAMPLES_DATA;

gapstiff::io::ProgramRun run_in(const TempDir& dir, std::vector<std::string> argv) {
  gapstiff::io::ProgramOptions o;
  o.working_directory = dir.path();
  return gapstiff::io::run_program(argv, o);
}

std::string exact(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::vector<std::vector<std::string>> csv_cells(const std::string& text) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    out.push_back(cells);
  }
  return out;
}

const char* states =
    "label,e,psi_a,sigma3_kPa\n"
    "site-1,0.70,0.3,150\n"
    "site-2,0.80,0,60\n"
    "site-3,0.62,0.45,300\n";

}  // namespace

TEST_CASE("evaluate --fit equals the fit's constants typed by hand, bit for bit",
          "[programs][fit-flow]") {
  const TempDir dir;
  REQUIRE(run_in(dir, {calibrate, data + "/ruan-et-al.csv", "--json", "fit.json"}).exit_code == 0);
  write_bytes(dir / "states.csv", states);
  const auto j = nlohmann::json::parse(read_bytes(dir / "fit.json"));
  const auto& p = j["parameters"];
  const auto by_fit =
      run_in(dir, {evaluate, "--fit", "fit.json", "--states", "states.csv", "--csv"});
  REQUIRE(by_fit.exit_code == 0);
  const auto by_hand = run_in(
      dir, {evaluate, "--states", "states.csv", "--csv", "--A", exact(p["A"]["value"]), "--alpha",
            exact(p["alpha"]["value"]), "--n", exact(p["n"]["value"]), "--eta",
            exact(p["eta"]["value"]), "--phi-tilde", exact(p["phi_tilde"]["value"]), "--rho-f",
            exact(j["densities"]["rho_f"]), "--rho-a", exact(j["densities"]["rho_a"])});
  REQUIRE(by_hand.exit_code == 0);
  const auto a = csv_cells(by_fit.output);
  const auto b = csv_cells(by_hand.output);
  REQUIRE(a.size() == 4);
  REQUIRE(b.size() == 4);
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].size() == b[i].size() + 4);  // the four interval columns
    for (std::size_t c = 0; c < b[i].size(); ++c) {
      if (c == 1) continue;  // the preset column: "fit" against the preset's name
      INFO("line " << i << " column " << c);
      CHECK(a[i][c] == b[i][c]);
    }
  }
  CHECK(a[0][11] == "G_ci_lower_Pa");
  // The intervals hold G: confidence inside prediction.
  for (std::size_t i = 1; i < a.size(); ++i) {
    const double G = std::stod(a[i][9]);
    const double cl = std::stod(a[i][11]), cu = std::stod(a[i][12]);
    const double pl = std::stod(a[i][13]), pu = std::stod(a[i][14]);
    CHECK((pl < cl && cl < G && G < cu && cu < pu));
  }
}

TEST_CASE("a damaged fit file is refused by name by evaluate and the UMAT driver",
          "[programs][fit-flow][bad]") {
  const TempDir dir;
  REQUIRE(run_in(dir, {calibrate, data + "/ruan-et-al.csv", "--json", "fit.json"}).exit_code == 0);
  write_bytes(dir / "states.csv", states);
  const std::string text = read_bytes(dir / "fit.json");
  write_bytes(dir / "cut.json", text.substr(0, text.size() / 2));
  std::string edited = text;
  const auto at = edited.find("\"value\": ");
  REQUIRE(at != std::string::npos);
  edited.insert(at + 9, "1");  // a digit more in the first constant's value
  write_bytes(dir / "edited.json", edited);
  for (const std::string& program : {evaluate, umat_driver}) {
    for (const auto& [file, why] : {std::pair<std::string, std::string>{"cut.json", "truncated"},
                                    {"edited.json", "checksum"}}) {
      std::vector<std::string> argv{program, "--fit", file};
      if (program == evaluate) argv.insert(argv.end(), {"--states", "states.csv"});
      if (program == umat_driver) argv.insert(argv.end(), {"--no-plot"});
      const auto run = run_in(dir, argv);
      INFO(program << " " << file << ": " << run.error);
      CHECK(run.exit_code == 2);
      CHECK_THAT(run.error, Contains(file + ":") && Contains(why));
      CHECK(run.output.empty());
    }
  }
  const auto both =
      run_in(dir, {evaluate, "--fit", "fit.json", "--alpha", "1.2", "--states", "states.csv"});
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.error, Contains("--fit") && Contains("not both"));
}
