// The programs' outputs as a user meets them: a file name is a file name (no shell ever sees
// it: quotes, spaces, semicolons and line breaks work, and nothing else runs), an output that is
// an input or another output is refused before any work with the input's bytes unchanged, and
// every output option is honoured or refused by name. The programs are run by the library's own
// argument-vector spawn (io/process.hpp), each in a fresh folder.
#include <catch2/catch.hpp>
#include <filesystem>
#include <gapstiff/io/gnuplot.hpp>
#include <gapstiff/io/process.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../io/temp_dir.hpp"

using Catch::Contains;
using gapstiff_test::read_bytes;
using gapstiff_test::TempDir;

namespace {

const std::string calibrate = GAPSTIFF_CALIBRATE;
const std::string umat_driver = GAPSTIFF_UMAT_DRIVER;
const std::string speed_vs_error = GAPSTIFF_SPEED_VS_ERROR;
const std::string data = GAPSTIFF_EXAMPLES_DATA;

gapstiff::io::ProgramRun run_in(const TempDir& dir, std::vector<std::string> argv) {
  gapstiff::io::ProgramOptions o;
  o.working_directory = dir.path();
  return gapstiff::io::run_program(argv, o);
}

bool is_png(const std::string& path) { return read_bytes(path).rfind("\x89PNG\r\n", 0) == 0; }
bool is_svg(const std::string& path) { return read_bytes(path).rfind("<?xml", 0) == 0; }

/// A path with a quote, a space and a line break in its folder and in its name.
std::string awkward(const TempDir& dir, const std::string& name) {
  const std::string folder = dir / "O'Brien data\nset 1";
  std::filesystem::create_directories(folder);
  return folder + "/it's \"" + name;
}

}  // namespace

TEST_CASE("the UMAT driver's --out is a file name, never shell code", "[programs][outputs]") {
  const TempDir dir;
  const std::string out = "a';touch X;echo '";
  const auto run = run_in(dir, {umat_driver, "--out", out});
  CHECK(run.exit_code == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "X"));  // a shell would have made it
  CHECK(std::filesystem::exists(dir / (out + ".dat")));
  CHECK(std::filesystem::exists(dir / (out + ".gp")));
  if (gapstiff::io::gnuplot_available()) CHECK(is_png(dir / (out + ".png")));
}

TEST_CASE("pictures are drawn whatever their path holds", "[programs][outputs]") {
  if (!gapstiff::io::gnuplot_available()) {
    WARN("gnuplot not found: no picture to draw");
    return;
  }
  const TempDir dir;
  const std::string paths = awkward(dir, "paths");
  const auto umat = run_in(dir, {umat_driver, "--out", paths, "--check"});
  CHECK(umat.exit_code == 0);
  CHECK(is_png(paths + ".png"));
  const std::string fit = awkward(dir, "fit.svg");
  const auto cal = run_in(dir, {calibrate, data + "/dem-spherical.csv", "--plot", fit});
  CHECK(cal.exit_code == 0);
  CHECK(is_svg(fit));
  CHECK_THAT(read_bytes(fit + ".gp"), Contains("set output \""));  // the script names it too
  const std::string png = awkward(dir, "compare.png");
  const auto cmp = run_in(dir, {calibrate, data + "/ruan-et-al.csv", "--compare", "--plot", png});
  CHECK(cmp.exit_code == 0);
  CHECK(is_png(png));
  const std::string sve = awkward(dir, "speed.svg");
  const auto speed = run_in(dir, {speed_vs_error, "--sections", "calibration", "--repeats", "1",
                                  "--cal-rows", "30", "--plot", sve});
  CHECK(speed.exit_code == 0);
  CHECK(is_svg(sve));
}

TEST_CASE("an output that is the input is refused and the input left as it was",
          "[programs][outputs]") {
  const TempDir dir;
  const std::string input = dir / "a.csv";
  const std::string bytes = read_bytes(data + "/dem-natural.csv");
  gapstiff_test::write_bytes(input, bytes);
  std::filesystem::create_hard_link(input, dir / "b.csv");
  // The picture's name must end in .svg: give the input that name too (the reader does not care).
  gapstiff_test::write_bytes(dir / "c.svg", bytes);
  const std::vector<std::vector<std::string>> cases{{input, "--json", input},
                                                    {input, "--residuals", dir / "./a.csv"},
                                                    {input, "--json", dir / "b.csv"},
                                                    {dir / "c.svg", "--plot", dir / "c.svg"},
                                                    {input, "--compare", "--json", input}};
  for (const auto& args : cases) {
    std::vector<std::string> argv{calibrate};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto run = run_in(dir, argv);
    CAPTURE(args);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.error, Contains("is the same file as the input"));
    CHECK(run.output.empty());
    CHECK(read_bytes(input) == bytes);
    CHECK(read_bytes(dir / "c.svg") == bytes);
  }
  const auto two = run_in(dir, {calibrate, input, "--json", "o.json", "--residuals", "./o.json"});
  CHECK(two.exit_code == 2);
  CHECK_THAT(two.error, Contains("--residuals: error: './o.json' is the same file as --json "
                                 "'o.json': two outputs cannot share a file"));
  CHECK_FALSE(std::filesystem::exists(dir / "o.json"));
}

TEST_CASE("the comparison honours --json and refuses what it would not use",
          "[programs][outputs]") {
  const TempDir dir;
  const auto run =
      run_in(dir, {calibrate, data + "/ruan-et-al.csv", "--compare", "--json", "cmp.json"});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Contains("json: cmp.json"));
  const auto j = nlohmann::json::parse(read_bytes(dir / "cmp.json"));
  CHECK(j["models"].size() == 24);
  CHECK(j["models"][0]["fitted"] == true);
  CHECK(j["models"][0]["rank"] == 1);
  CHECK(j["models"][0]["G_model_Pa"].size() == 60);
  CHECK(j["phi_tilde"].get<double>() > 0.0);
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--residuals", "r.csv"},
                                                {"--stage", "joint"},
                                                {"--loss", "huber"},
                                                {"--fit-phi-tilde"},
                                                {"--fix", "alpha=3.9"}}) {
    std::vector<std::string> argv{calibrate, data + "/ruan-et-al.csv", "--compare"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto refused = run_in(dir, argv);
    CAPTURE(extra);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.error, Contains("gapstiff-calibrate: " + extra.front() + ": error:"));
  }
  const auto nu = run_in(dir, {calibrate, data + "/ruan-et-al.csv", "--nu-m", "0.3"});
  CHECK(nu.exit_code == 2);
  CHECK_THAT(nu.error, Contains("--nu-m: error: is used by --compare only"));
  const auto scale = run_in(dir, {calibrate, data + "/ruan-et-al.csv", "--loss-scale", "0.2"});
  CHECK(scale.exit_code == 2);
  CHECK_THAT(scale.error, Contains("--loss-scale: error: has no effect with --loss none"));
  CHECK_FALSE(std::filesystem::exists(dir / "r.csv"));
}
