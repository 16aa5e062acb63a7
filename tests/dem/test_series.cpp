// The Table 1 case list, the series CSV's column table (header and rows from one table, read
// back as written, against the bundled examples/data/dem-quick.csv), a state's two G's side by
// side, and the series files: shards, part files and their merge.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "gapstiff/dem/series.hpp"
#include "gapstiff/dem/series_files.hpp"
#include "gapstiff/dem/series_table.hpp"

using namespace gapstiff::dem;

namespace {

const std::string example_data = GAPSTIFF_EXAMPLE_DATA;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> f;
  std::size_t at = 0;
  for (;;) {
    const auto comma = line.find(',', at);
    f.push_back(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) return f;
    at = comma + 1;
  }
}

std::string field(const std::string& row, const std::string& column) {
  return fields_of(row).at(series_column_index(column));
}

/// A state with both probes' results set by hand.
StateResult state_with(ProbeKind kind) {
  StateResult s;
  s.sigma3_target = 100e3;
  s.e = 0.55;
  s.volumes.n_fines = 1880;
  s.volumes.n_coarse = 3;
  s.probes = kind;
  s.steps = StageSteps{64000, 4000, 21000, 1500, 800, kind == ProbeKind::static_only ? 0u : 4000u};
  if (kind != ProbeKind::dynamic_only) {
    StaticProbeResult st;
    st.G_triaxial = 95.86101312e6;
    st.G_iso = 96.0e6;
    st.K_iso = 97.0e6;
    st.anisotropy = 0.0187;
    st.rattlers_removed = 30;
    st.cluster_bodies_removed = 6;
    st.seconds_total = 0.25;
    s.static_result = st;
  }
  if (kind != ProbeKind::static_only) {
    DynamicProbeResult d;
    d.curve.push_back({5e-6, 1e-6, 1, 95.7e6, 0.4});
    d.curve.push_back({1e-5, 2e-6, 1, 95.828823e6, 0.5});
    d.G = d.curve.back().G;
    d.end.sliding_percent = 0.5;
    d.end.beta_total = 0.04;
    s.dynamic_result = d;
  }
  return s;
}

}  // namespace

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

TEST_CASE("Cases by name prefix, shards and the mu_prep overrides, bad ones refused by name") {
  const auto all = table1_cases();
  const auto s1 = select_cases(all, "S1,A-psi0.0");
  REQUIRE(s1.size() == 6);
  CHECK(s1.front().name == "S1-psi0.0");
  CHECK(s1.back().name == "A-psi0.0");
  CHECK(select_cases(all, "").size() == 16);
  CHECK_THROWS_WITH(select_cases(all, "S1,S9", "--cases"),
                    Catch::Equals("--cases: error: no case matches 'S9'"));
  const Shard two = Shard::parse("2/3", "--shard");
  CHECK(two.k == 2);
  CHECK(two.n == 3);
  CHECK(two.owns(1));
  CHECK(two.owns(4));
  CHECK_FALSE(two.owns(0));
  for (const char* bad : {"3", "0/2", "3/2", "1/x", "1/2x"})
    CHECK_THROWS_AS(Shard::parse(bad, "--shard"), gapstiff::input_error);
  // the shards' cases together are the selection, shard k starting on the k-th matrix of
  // dense, medium, loose (rotated); shard 3 of 3 has no loose case and starts on the next, dense
  std::size_t total = 0;
  const std::vector<std::string> first{"dense", "medium", "dense"};
  for (int k = 1; k <= 3; ++k) {
    const auto mine = shard_cases(all, Shard{k, 3});
    total += mine.size();
    CHECK(mine.front().matrix == first[static_cast<std::size_t>(k - 1)]);
  }
  CHECK(total == all.size());
  auto matrices = default_matrices();
  override_mu_prep(matrices, "medium=0.12,loose=0.25", "--mu-prep");
  CHECK(matrices.at("dense").mu_prep == 0.035);
  CHECK(matrices.at("medium").mu_prep == 0.12);
  CHECK(matrices.at("loose").mu_prep == 0.25);
  CHECK_THROWS_WITH(override_mu_prep(matrices, "hard=0.1", "--mu-prep"),
                    Catch::Contains("expected dense=<mu>,medium=<mu>,loose=<mu>, got 'hard=0.1'"));
  CHECK_THROWS_WITH(override_mu_prep(matrices, "dense=1.5", "--mu-prep"),
                    Catch::Contains("mu_prep must be in [0, 1]"));
}

TEST_CASE("A state carries the static and the dynamic G side by side and G() is the reported one") {
  const StateResult both = state_with(ProbeKind::both);
  CHECK(both.G_static() == 95.86101312e6);
  CHECK(both.G_dynamic() == 95.828823e6);
  CHECK(both.G() == both.G_dynamic());  // the dynamic probe, the paper's measurement
  const StateResult statics = state_with(ProbeKind::static_only);
  CHECK(statics.G() == statics.G_static());
  CHECK(statics.G_dynamic() == 0.0);
  const StateResult dynamics = state_with(ProbeKind::dynamic_only);
  CHECK(dynamics.G() == dynamics.G_dynamic());
  CHECK(dynamics.G_static() == 0.0);
  CHECK(probe_kind_from("both") == ProbeKind::both);
  CHECK(std::string(to_string(ProbeKind::static_only)) == "static");
  CHECK_THROWS_AS(probe_kind_from("quasi-static"), gapstiff::input_error);
}

TEST_CASE("The column table reads the bundled series CSV, of the earlier layout, back") {
  // examples/data/dem-quick.csv was written by gapstiff-dem-series before the steps per stage
  // were recorded: its header is the table's first 46 columns, and every row reads back with
  // those six fields empty and writes again to the same line followed by six empty fields
  const std::string text = read_text(example_data + "/dem-quick.csv");
  REQUIRE_FALSE(text.empty());
  std::istringstream lines(text);
  std::string line, header;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty())
      header = line;
    else
      rows.push_back(line);
  }
  CHECK(series_columns().size() == 52);
  CHECK(series_columns_before_stage_steps == 46);
  CHECK(series_header().rfind(header + ",steps_matrix,steps_insertion,", 0) == 0);
  const SeriesTable t = read_series_csv(text, "dem-quick.csv");
  REQUIRE(t.rows.size() == rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(series_row(t.rows[k]) == rows[k] + ",,,,,,");
    CHECK(t.rows[k][series_column_index("steps_servo")].empty());
  }
  CHECK(t.comments.size() == 6);
  CHECK(field(rows[0], "probe") == "both");
}

TEST_CASE("A row has a field per column, in the table's formats, and G_MPa's rule") {
  const auto cases = table1_cases();
  for (const ProbeKind kind : {ProbeKind::both, ProbeKind::static_only, ProbeKind::dynamic_only}) {
    const StateResult s = state_with(kind);
    const std::string row = series_row({cases[1], 2000, 1, 0.035, 1.0, 1e-5, s, 1});
    CAPTURE(row);
    REQUIRE(fields_of(row).size() == series_columns().size());
    CHECK(row.rfind("S1-psi8.1,1,dense,sphere,2000,1,0.035,1,100,0.55,", 0) == 0);
    CHECK(field(row, "N_f") == "1880");
    CHECK(field(row, "paper_e") == "0.587");
    CHECK(field(row, "probe") == to_string(kind));
    CHECK(field(row, "steps") == "27300");  // insertion to settling
    CHECK(field(row, "steps_matrix") == "64000");
    CHECK(field(row, "steps_insertion") == "4000");
    CHECK(field(row, "steps_reequilibration") == "21000");
    CHECK(field(row, "steps_servo") == "1500");
    CHECK(field(row, "steps_settle") == "800");
    CHECK(field(row, "steps_probe") == (kind == ProbeKind::static_only ? "0" : "4000"));
    if (kind == ProbeKind::static_only) {
      CHECK(field(row, "G_MPa") == "95.861013");  // the static G, 8 significant digits
      CHECK(field(row, "G_dynamic_MPa").empty());
      CHECK(field(row, "G_half_strain_MPa") == "0");
      CHECK(field(row, "sliding_percent") == "0");
    } else {
      CHECK(field(row, "G_MPa") == "95.828823");          // the dynamic G
      CHECK(field(row, "G_dynamic_MPa") == "95.828823");  // fixed, 6 decimals
      CHECK(field(row, "G_half_strain_MPa") == "95.7");
      CHECK(field(row, "sliding_percent") == "0.5");
    }
    if (kind == ProbeKind::dynamic_only) {
      CHECK(field(row, "G_static_MPa") == "0");
      CHECK(field(row, "static_rattlers") == "0");
    } else {
      CHECK(field(row, "G_static_MPa") == "95.861013");
      CHECK(field(row, "static_rattlers") == "36");
      CHECK(field(row, "static_s") == "0.25");
    }
  }
}

TEST_CASE(
    "A part file read back is what was written and a broken one is refused at file:line:col") {
  const auto cases = table1_cases();
  SeriesSettings s;
  s.seed = 7;
  s.command = "gapstiff-dem-series --cases S1-psi8.1";
  const std::vector<StateResult> states{state_with(ProbeKind::both), state_with(ProbeKind::both),
                                        state_with(ProbeKind::static_only)};
  const std::string text = series_part_text(cases[1], s, 0.035, states);
  const SeriesTable t = read_series_csv(text, "part.csv");
  REQUIRE(t.comments.size() == 2);
  CHECK(t.comments[0] == "# case S1-psi8.1 seed 7");
  CHECK(t.comments[1] == "# command: gapstiff-dem-series --cases S1-psi8.1");
  REQUIRE(t.rows.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string written =
        series_row({cases[1], s.fines, s.seed, 0.035, 1.0, s.protocol.probe_strain, states[k], k});
    CHECK(t.rows[k] == fields_of(written));
    CHECK(series_row(t.rows[k]) == written);
  }
  // the wrong header, a short row, a number that is not one
  const std::string header = series_header();
  CHECK_THROWS_WITH(read_series_csv("# a\ncase,e,G_MPa\nS1-psi0.0,0.62,70.4\n", "old.csv"),
                    Catch::StartsWith("old.csv:2:1: error: the header is not the series table's"));
  const std::string row = series_row(t.rows[0]);
  CHECK_THROWS_WITH(read_series_csv(header + "\n" + row + "\nS1,1\n", "short.csv"),
                    Catch::StartsWith("short.csv:3:5: error: expected 52 fields (as in the "
                                      "header), found 2"));
  // a header of neither layout: the table's without its last column
  const std::string cut = header.substr(0, header.rfind(','));
  CHECK_THROWS_WITH(read_series_csv(cut + "\n" + row.substr(0, row.rfind(',')) + "\n", "cut.csv"),
                    Catch::StartsWith("cut.csv:1:1: error: the header is not the series table's "
                                      "(52 columns from 'case' to 'steps_probe', or the first 46"));
  std::vector<std::string> bad = t.rows[0];
  bad[series_column_index("e")] = "0.5x";
  const std::string bad_row = series_row(bad);
  const std::size_t col = bad_row.find("0.5x") + 1;
  CHECK_THROWS_WITH(read_series_csv(header + "\n" + bad_row + "\n", "bad.csv"),
                    Catch::StartsWith("bad.csv:2:" + std::to_string(col) +
                                      ": error: column 'e': '0.5x' is not a number"));
  CHECK_THROWS_AS(read_series_csv("# only comments\n", "empty.csv"), gapstiff::input_error);
}

TEST_CASE("The merge takes the finished parts in the selection's order, refusing foreign ones") {
  namespace fs = std::filesystem;
  const fs::path parts = fs::temp_directory_path() / "gapstiff-test-series-merge";
  fs::remove_all(parts);
  fs::create_directories(parts);
  const auto cases = table1_cases();
  const std::vector<CaseSpec> selected{cases[0], cases[1], cases[2]};
  SeriesSettings s;
  const std::vector<StateResult> one{state_with(ProbeKind::both)};
  s.command = "shard 2";
  std::ofstream(part_path(parts, cases[1])) << series_part_text(cases[1], s, 0.035, one);
  s.command = "shard 1";
  std::ofstream(part_path(parts, cases[0])) << series_part_text(cases[0], s, 0.035, one);
  s.command = "merge";
  const std::string out = (parts / "merged.csv").string();
  const MergeResult m = merge_series_parts(selected, parts, out, s);
  CHECK(m.rows == 2);
  CHECK(m.missing == 1);
  const SeriesTable t = read_series_csv(read_text(out), out);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0][0] == cases[0].name);
  CHECK(t.rows[1][0] == cases[1].name);
  CHECK(std::count(t.comments.begin(), t.comments.end(), "# made by: shard 1") == 1);
  CHECK(std::count(t.comments.begin(), t.comments.end(), "# made by: shard 2") == 1);
  CHECK(t.comments.at(1) == "# merged by: merge");
  // the totals of the two rows: the dense matrix once, every other stage twice
  CHECK(t.comments.back().rfind("# steps over all rows: matrix 64000 (1 matrix), insertion 8000, "
                                "re-equilibration 42000, servo 3000, settle 1600, probe 8000; ",
                                0) == 0);
  // a part of another layout is refused, and the merged file is left as it was
  std::ofstream(part_path(parts, cases[2])) << "case,e\nS1-psi15.4,0.5\n";
  CHECK_THROWS_WITH(merge_series_parts(selected, parts, out, s),
                    Catch::Contains("S1-psi15.4.csv:1:1: error: the header is not"));
  CHECK(read_series_csv(read_text(out), out).rows.size() == 2);
  fs::remove_all(parts);
}

TEST_CASE("A shard first runs the cases whose matrix no other shard is preparing") {
  namespace fs = std::filesystem;
  const fs::path parts = fs::temp_directory_path() / "gapstiff-test-series-order";
  fs::remove_all(parts);
  fs::create_directories(parts);
  SeriesSettings s;
  s.fines = 200;
  s.probes.kind = ProbeKind::static_only;
  const std::vector<CaseSpec> todo = select_cases(table1_cases(), "S1-psi0.0,S2-psi0.0", "test");
  MatrixCache matrices(parts, s);
  // another shard holds the dense matrix's lock; its record names a process that is gone, so a
  // run that ignored the order would break the lock and start with S1 instead of waiting
  const std::string lock = matrices.checkpoint_path("dense").string() + ".lock";
  gapstiff::io::LockOwner gone = gapstiff::io::LockOwner::self();
  gone.pid = 999999999;
  std::ofstream(lock) << gone.text();
  CHECK(matrices.preparing_elsewhere("dense"));
  CHECK_FALSE(matrices.preparing_elsewhere("medium"));
  std::vector<std::string> order;
  const std::size_t failed = run_series_cases(
      todo, s, parts, matrices,
      [&](std::size_t, const CaseSpec& c, const StateResult&) {
        if (order.empty() || order.back() != c.name) order.push_back(c.name);
        fs::remove(lock);  // the other shard has given the dense matrix up
      },
      [](const CaseSpec&, const std::string&) {});
  CHECK(failed == 0);
  CHECK(order == std::vector<std::string>{"S2-psi0.0", "S1-psi0.0"});
  CHECK(fs::exists(part_path(parts, todo[0])));
  CHECK(fs::exists(part_path(parts, todo[1])));
  CHECK_FALSE(matrices.preparing_elsewhere("dense"));
  fs::remove_all(parts);
}
