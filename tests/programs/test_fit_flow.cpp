// From a fit to predictions: gapstiff-calibrate --json writes the fit file that
// gapstiff-evaluate --fit and gapstiff-umat-driver --fit read; the constants it carries give the
// same output, bit for bit, as the same constants typed by hand; a damaged file is refused by
// name with exit code 2. gapstiff-calibrate --abaqus-props writes the fit's *USER MATERIAL card:
// its PROPS are the fit file's constants bit for bit, and gapstiff-umat-driver --props on it gives
// evaluate's G at the same states; a damaged card is refused by file:line.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <gapstiff/io/abaqus_card.hpp>
#include <gapstiff/io/process.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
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

namespace {

/// The column `name` of a CSV's header, or -1.
int column_of(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return static_cast<int>(c);
  }
  return -1;
}

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

const std::vector<std::string> card_material{"--psi-a", "0.3", "--nu", "0.25", "--e0", "0.7"};

gapstiff::io::ProgramRun calibrate_with_card(const TempDir& dir,
                                             std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{calibrate,  data + "/ruan-et-al.csv", "--json",
                                "fit.json", "--abaqus-props",         "card.inp"};
  argv.insert(argv.end(), card_material.begin(), card_material.end());
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run_in(dir, argv);
}

}  // namespace

TEST_CASE("the Abaqus card of a fit holds the fit file's constants bit for bit",
          "[programs][fit-flow][card]") {
  const TempDir dir;
  const auto run = calibrate_with_card(dir);
  INFO(run.error);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Contains("Abaqus *USER MATERIAL card: card.inp"));
  const auto j = nlohmann::json::parse(read_bytes(dir / "fit.json"));
  const auto card = gapstiff::io::read_user_material_card(dir / "card.inp");
  REQUIRE(card.constants.size() == 12);
  const auto& p = j["parameters"];
  // gapstiff_umat.h's order: A (SI), alpha, n, eta, phi_tilde, psi_a, rho_f, rho_a, nu, e0,
  // sigma_r, rule (1: midpoint).
  const std::vector<double> expected{p["A"]["value"].get<double>(),
                                     p["alpha"]["value"].get<double>(),
                                     p["n"]["value"].get<double>(),
                                     p["eta"]["value"].get<double>(),
                                     p["phi_tilde"]["value"].get<double>(),
                                     0.3,
                                     j["densities"]["rho_f"].get<double>(),
                                     j["densities"]["rho_a"].get<double>(),
                                     0.25,
                                     0.7,
                                     j["sigma_r_Pa"].get<double>(),
                                     1.0};
  for (std::size_t k = 0; k < expected.size(); ++k) {
    INFO("PROPS(" << k + 1 << ") " << card.constants[k] << " against " << expected[k]);
    CHECK(bits(card.constants[k]) == bits(expected[k]));
  }
  // A in SI: Table 2 prints ruan-et-al's A as about 1 MPa/kPa, the UMAT takes it x 1000.
  CHECK(card.constants[0] > 100.0);
  // A heading, a note on units and STATEV, one comment per constant with its source.
  REQUIRE(card.comments.size() == 14);
  CHECK_THAT(card.comments[2],
             Contains("PROPS(1) A = ") && Contains("fitted to ruan-et-al.csv, 95 % interval ["));
  CHECK_THAT(card.comments[6], Contains("PROPS(5) phi_tilde = 0.6: given"));
  CHECK_THAT(card.comments[7], Contains("PROPS(6) psi_a = 0.3: from the option --psi-a"));
  CHECK_THAT(card.comments[13],
             Contains("PROPS(12) rule = 1: from the option --rule (its default)"));
}

TEST_CASE("the UMAT driver on the card reproduces evaluate --fit's G at the same states",
          "[programs][fit-flow][card]") {
  const TempDir dir;
  REQUIRE(calibrate_with_card(dir).exit_code == 0);
  const auto driven =
      run_in(dir, {umat_driver, "--props", "card.inp", "--no-plot", "--out", "paths", "--check"});
  INFO(driven.error);
  REQUIRE(driven.exit_code == 0);
  CHECK_THAT(driven.output, Contains("card card.inp, psi_a = 0.3, e0 = 0.7"));
  // The isotropic path's states (index 0 of the data file: strain p' sigma3 e phi_a G_secant
  // G_closed, kPa and MPa) as a table of states for gapstiff-evaluate.
  std::istringstream dat(read_bytes(dir / "paths.dat"));
  std::string states_csv = "label,e,psi_a,sigma3_kPa\n";
  std::vector<double> G_umat;
  std::string line;
  std::getline(dat, line);  // the heading
  while (std::getline(dat, line) && !line.empty()) {
    std::istringstream l(line);
    double strain = 0, p = 0, s3 = 0, e = 0, phi = 0, G_secant = 0, G_closed = 0;
    l >> strain >> p >> s3 >> e >> phi >> G_secant >> G_closed;
    REQUIRE(l);
    std::ostringstream row;
    row.precision(12);
    row << "iso-" << G_umat.size() << ',' << e << ",0.3," << p << '\n';
    states_csv += row.str();
    G_umat.push_back(G_secant * 1e6);
  }
  REQUIRE(G_umat.size() == 21);  // 10 kPa and 20 steps to 400 kPa
  write_bytes(dir / "path-states.csv", states_csv);
  const auto ev =
      run_in(dir, {evaluate, "--fit", "fit.json", "--states", "path-states.csv", "--csv"});
  INFO(ev.error);
  REQUIRE(ev.exit_code == 0);
  const auto cells = csv_cells(ev.output);
  REQUIRE(cells.size() == G_umat.size() + 1);
  const int g = column_of(cells[0], "G_Pa");
  REQUIRE(g >= 0);
  for (std::size_t i = 0; i < G_umat.size(); ++i) {
    const double G_evaluate = std::stod(cells[i + 1][static_cast<std::size_t>(g)]);
    INFO("state " << i << ": UMAT " << G_umat[i] << " Pa, evaluate " << G_evaluate << " Pa");
    // The UMAT's shear probe equals the closed form to 1e-12; the states pass through 12 digits.
    CHECK(std::abs(G_umat[i] - G_evaluate) <= 1e-9 * G_evaluate);
  }
}

TEST_CASE("the card's material is refused by name when missing or out of range",
          "[programs][fit-flow][card][bad]") {
  const TempDir dir;
  const auto refused = [&](std::vector<std::string> argv, const std::string& why) {
    const auto run = run_in(dir, argv);
    INFO(run.error);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.error, Contains(why));
    CHECK(run.output.empty());
    CHECK(dir.names() == std::vector<std::string>{});  // no output at all
  };
  const std::string ruan = data + "/ruan-et-al.csv";
  refused({calibrate, ruan, "--json", "fit.json", "--abaqus-props", "card.inp", "--nu", "0.25",
           "--e0", "0.7"},
          "--psi-a: error: is needed by --abaqus-props");
  refused({calibrate, ruan, "--abaqus-props", "card.inp", "--psi-a", "0.3", "--e0", "0.7"},
          "--nu: error: is needed by --abaqus-props");
  refused({calibrate, ruan, "--abaqus-props", "card.inp", "--psi-a", "0.3", "--nu", "0.25"},
          "--e0: error: is needed by --abaqus-props");
  refused({calibrate, ruan, "--abaqus-props", "card.inp", "--psi-a", "0.3", "--nu", "0.5", "--e0",
           "0.7"},
          "--nu: error: '0.5' is out of range");
  refused({calibrate, ruan, "--abaqus-props", "card.inp", "--psi-a", "0.3", "--nu", "0.25", "--e0",
           "0.7", "--rule", "rk4"},
          "--rule");
  refused({calibrate, ruan, "--json", "fit.json", "--nu", "0.25"},
          "--nu: error: is used by --abaqus-props only");
  // phi_a at e0 beyond the fit's phi_tilde: not a matrix-sustained material.
  refused({calibrate, ruan, "--json", "fit.json", "--abaqus-props", "card.inp", "--psi-a", "0.9",
           "--nu", "0.25", "--e0", "0.3"},
          "--e0: error: 0.3 with --psi-a 0.9 gives phi_a = ");
  refused(
      {calibrate, ruan, "--abaqus-props", ruan, "--psi-a", "0.3", "--nu", "0.25", "--e0", "0.7"},
      "--abaqus-props");
}

TEST_CASE("the UMAT driver refuses a damaged card by file:line",
          "[programs][fit-flow][card][bad]") {
  const TempDir dir;
  REQUIRE(calibrate_with_card(dir).exit_code == 0);
  const std::string text = read_bytes(dir / "card.inp");
  const auto keyword = text.find("*USER MATERIAL");
  REQUIRE(keyword != std::string::npos);
  const std::size_t keyword_line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + keyword, '\n'));
  // Cut after the first data line: 8 of the 12 constants.
  const auto first_data_end = text.find('\n', text.find('\n', keyword) + 1);
  write_bytes(dir / "cut.inp", text.substr(0, first_data_end + 1));
  std::string tampered = text;
  tampered.replace(text.find('\n', keyword) + 2, 1, "x");  // the first digit of A
  write_bytes(dir / "tampered.inp", tampered);
  std::string no_keyword = text;
  no_keyword.erase(keyword, text.find('\n', keyword) + 1 - keyword);
  write_bytes(dir / "no-keyword.inp", no_keyword);
  const std::string l = std::to_string(keyword_line), next = std::to_string(keyword_line + 1);
  for (const auto& [file, why] : std::vector<std::pair<std::string, std::string>>{
           {"cut.inp", "cut.inp:" + l + ": error: CONSTANTS=12 but 8 constants follow"},
           {"tampered.inp", "tampered.inp:" + next + ":2: error: constant 1: 'x"},
           {"no-keyword.inp", "no-keyword.inp:" + l +
                                  ":1: error: a data line before the "
                                  "*USER MATERIAL"}}) {
    const auto run = run_in(dir, {umat_driver, "--props", file, "--no-plot"});
    INFO(run.error);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.error, Contains(why));
    CHECK(run.output.empty());
  }
  const auto both =
      run_in(dir, {umat_driver, "--props", "card.inp", "--psi-a", "0.2", "--no-plot"});
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.error, Contains("--psi-a: error: give either --props FILE or --psi-a, not both"));
}
