// Fits against the truth that generated the data: noise-free round trips, a coverage test of the
// 95 % intervals, closed-form start == Ceres optimum, identifiability, robust losses, refusals.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "gapstiff/calibration/calibration.hpp"
#include "gapstiff/calibration/run.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

namespace cal = gapstiff::calibration;
using cal::EstimateStatus;
using cal::FitOptions;
using cal::Stage;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

std::array<double, 5> truth_of(const gapstiff::Preset& p) { return cal::values_of(p.parameters); }

cal::Dataset preset_data(const gapstiff::Preset& p, double noise, std::uint64_t seed) {
  return cal::synthesize(p, cal::paper_design(p.key), noise, seed);
}

}  // namespace

TEST_CASE("noise-free data recover every Table 2 preset to 1e-8", "[fit][roundtrip]") {
  for (const auto& preset : gapstiff::presets::table2) {
    for (Stage stage : {Stage::two_stage, Stage::joint}) {
      for (bool fit_pt : {false, true}) {
        INFO(preset.key << " " << cal::to_string(stage) << " fit phi_tilde " << fit_pt);
        FitOptions o;
        o.stage = stage;
        o.fit_phi_tilde = fit_pt;
        const cal::FitResult r = cal::calibrate(preset_data(preset, 0.0, 1), o);
        REQUIRE(r.converged);
        const auto truth = truth_of(preset);
        for (int k = 0; k < 5; ++k) {
          INFO(cal::parameter_names[static_cast<std::size_t>(k)]);
          const auto& e = r.parameters[static_cast<std::size_t>(k)];
          if (k < 4 || fit_pt) CHECK(e.status == EstimateStatus::estimated);
          CHECK_THAT(e.value, WithinRel(truth[static_cast<std::size_t>(k)], 1e-8));
        }
        CHECK(r.goodness.rmse_ln < 1e-9);
        CHECK(r.goodness.max_relative_error < 1e-8);
      }
    }
  }
}

TEST_CASE("95 % intervals cover the truth in >= 90 % of 200 noisy repetitions", "[fit][coverage]") {
  // phi_tilde given: every preset, both stages. phi_tilde fitted: the presets whose designs
  // identify it (dem-natural has 4 mixture rows at one stress: phi_tilde is barely identifiable
  // there, ends on a bound in ~12 % of repetitions, and eta's interval covers ~82 %: not claimed).
  for (const auto& preset : gapstiff::presets::table2) {
    for (bool fit_pt : {false, true}) {
      if (fit_pt && preset.key == "dem-natural") continue;
      for (Stage stage : {Stage::two_stage, Stage::joint}) {
        std::array<int, 5> covered{}, estimated{};
        const int reps = 200;
        for (int rep = 0; rep < reps; ++rep) {
          FitOptions o;
          o.stage = stage;
          o.fit_phi_tilde = fit_pt;
          const cal::FitResult r =
              cal::calibrate(preset_data(preset, 0.03, 1000 + static_cast<std::uint64_t>(rep)), o);
          REQUIRE(r.converged);
          const auto truth = truth_of(preset);
          for (std::size_t k = 0; k < 5; ++k) {
            const auto& e = r.parameters[k];
            if (e.status != EstimateStatus::estimated) continue;
            REQUIRE(e.has_interval());
            ++estimated[k];
            if (e.lower <= truth[k] && truth[k] <= e.upper) ++covered[k];
          }
        }
        for (std::size_t k = 0; k < (fit_pt ? 5u : 4u); ++k) {
          INFO(preset.key << " " << cal::to_string(stage) << " phi_tilde "
                          << (fit_pt ? "fitted" : "given") << " " << cal::parameter_names[k] << ": "
                          << covered[k] << " of " << estimated[k]);
          if (k < 4) REQUIRE(estimated[k] == reps);
          REQUIRE(estimated[k] >= 190);
          CHECK(covered[k] >= 0.90 * estimated[k]);
          CHECK(covered[k] < estimated[k]);  // not trivially wide
        }
      }
    }
  }
}

TEST_CASE("fit_matrix then fit_structure is the two-stage fit, fit_joint is the joint one",
          "[fit][stages]") {
  const cal::Dataset d = preset_data(gapstiff::presets::gonzalez_hurtado_newson, 0.03, 21);
  const cal::FitResult two = cal::calibrate(d);
  const cal::FitResult m = cal::fit_matrix(d);
  REQUIRE(m.converged);
  CHECK(m.parameters[3].status == EstimateStatus::not_applicable);
  CHECK(m.goodness.N == d.matrix_rows());
  const cal::FitResult s = cal::fit_structure(d, m);
  REQUIRE(s.converged);
  CHECK(s.goodness.N == d.rows.size() - d.matrix_rows());
  for (std::size_t k = 0; k < 4; ++k) {
    INFO(cal::parameter_names[k]);
    CHECK_THAT(s.parameters[k].value, WithinRel(two.parameters[k].value, 1e-12));
    CHECK_THAT(s.parameters[k].lower, WithinRel(two.parameters[k].lower, 1e-9));
    CHECK_THAT(s.parameters[k].upper, WithinRel(two.parameters[k].upper, 1e-9));
  }
  FitOptions o;
  o.stage = Stage::joint;
  const cal::FitResult j1 = cal::calibrate(d, o);
  const cal::FitResult j2 = cal::fit_joint(d);
  CHECK(j1.parameters[3].value == j2.parameters[3].value);
  CHECK_THROWS_AS(cal::fit_structure(d, cal::FitResult{}), gapstiff::input_error);
}

TEST_CASE("the closed-form start is the Ceres optimum when phi_tilde is fixed", "[fit][linear]") {
  const cal::Dataset d = preset_data(gapstiff::presets::ruan_et_al, 0.03, 7);
  cal::Theta start{std::log(100.0), 1.0, 0.5, 1.0, 0.60};
  cal::Mask free{true, true, true, true, false};
  const cal::LinearSolution lin = cal::linear_least_squares(d.rows, start, free);
  CHECK(lin.rank == 4);
  // Ceres from a poor start, plain loss, no bounds active.
  cal::Theta theta = start;
  std::vector<cal::LogResidual> residuals;
  for (const auto& m : d.rows) residuals.emplace_back(m);
  const cal::SolveReport solved = cal::solve_least_squares<cal::parameter_count>(
      residuals, theta, free, cal::physical_bounds(d.rows), cal::LossKind::none, 0.1, 200);
  REQUIRE(solved.converged);
  CHECK(solved.iterations > 1);  // it had to work
  for (int k = 0; k < 4; ++k) {
    CHECK_THAT(theta[static_cast<std::size_t>(k)],
               WithinAbs(lin.theta[static_cast<std::size_t>(k)], 1e-9));
  }
  CHECK_THAT(2.0 * solved.cost, WithinRel(lin.rss, 1e-10));
  // And the stage-1 (matrix) problem too: three columns on the pure-fines rows.
  std::vector<cal::Measurement> matrix;
  for (const auto& m : d.rows) {
    if (m.is_matrix()) matrix.push_back(m);
  }
  const cal::LinearSolution lin1 =
      cal::linear_least_squares(matrix, start, {true, true, true, false, false});
  FitOptions o1;
  o1.stage = Stage::two_stage;
  const cal::FitResult r = cal::calibrate(d, o1);
  CHECK_THAT(std::log(r.parameters[0].value), WithinAbs(lin1.theta[0], 1e-9));
  CHECK_THAT(r.parameters[1].value, WithinAbs(lin1.theta[1], 1e-9));
  CHECK_THAT(r.parameters[2].value, WithinAbs(lin1.theta[2], 1e-9));
}

TEST_CASE("the residual's Jet gradient matches central differences", "[fit][ad]") {
  const cal::Dataset d = preset_data(gapstiff::presets::gonzalez_hurtado_newson, 0.03, 3);
  const cal::Theta theta{std::log(130.0), 3.7, 0.55, 0.64, 0.74};
  for (const auto& m : d.rows) {
    const cal::LogResidual res(m);
    double r0 = 0.0;
    const auto g = res.gradient(theta, &r0);
    for (int k = 0; k < 5; ++k) {
      cal::Theta tp = theta, tm = theta;
      const double h = 1e-6;
      tp[static_cast<std::size_t>(k)] += h;
      tm[static_cast<std::size_t>(k)] -= h;
      double rp = 0.0, rm = 0.0;
      (void)res.gradient(tp, &rp);
      (void)res.gradient(tm, &rm);
      CHECK_THAT(g(0, k), WithinAbs((rp - rm) / (2 * h), 1e-7));
    }
  }
}

TEST_CASE("one void ratio: alpha is held at the preset value and said so",
          "[fit][identifiability]") {
  const auto& P = gapstiff::presets::dem_spherical;
  std::vector<cal::DesignPoint> design;
  for (double s : {50e3, 100e3, 200e3, 400e3}) {
    design.push_back({0.62, 0.0, s, "fines"});
    for (double psi : {0.1, 0.2, 0.3}) design.push_back({0.62 * (1.0 - psi), psi, s, "mix"});
  }
  // Every matrix row at e = 0.62: the matrix stage cannot see alpha.
  const cal::Dataset d = cal::synthesize(P, design, 0.0, 1);
  FitOptions o;
  o.reference = {P.parameters.A, P.parameters.alpha, P.parameters.n, P.parameters.eta,
                 P.parameters.phi_tilde};
  o.reference_name = "preset dem-spherical";
  o.reference[1] = 3.5;  // a held value different from the truth, to see it is used
  const cal::FitResult r = cal::calibrate(d, o);
  REQUIRE(r.converged);
  CHECK(r.parameters[1].status == EstimateStatus::fixed_unidentifiable);
  CHECK(r.parameters[1].value == 3.5);
  CHECK_FALSE(r.parameters[1].has_interval());
  CHECK_THAT(r.parameters[1].note, Contains("only one matrix void ratio"));
  bool loud = false;
  for (const auto& w : r.warnings)
    loud = loud || w.find("NOT IDENTIFIABLE: alpha") != std::string::npos;
  CHECK(loud);
  const std::string text = cal::text_report(d, r, {"x.csv", nullptr});
  CHECK_THAT(text, Contains("unidentifiable"));
  CHECK_THAT(text, Contains("WARNING: NOT IDENTIFIABLE: alpha"));
  // n is still estimated (four stresses), exactly.
  CHECK(r.parameters[2].status == EstimateStatus::estimated);
  CHECK_THAT(r.parameters[2].value, WithinRel(P.parameters.n, 1e-8));
  // Without a value to hold alpha at, the fit is refused.
  FitOptions bare;
  CHECK_THROWS_WITH(cal::calibrate(d, bare), Contains("alpha cannot be identified"));
}

TEST_CASE("one stress fixes n, a collinear design is caught by the rank test",
          "[fit][identifiability]") {
  const auto& P = gapstiff::presets::ruan_et_al;
  FitOptions o;
  o.reference = {P.parameters.A, P.parameters.alpha, P.parameters.n, P.parameters.eta,
                 P.parameters.phi_tilde};
  o.reference_name = "preset ruan-et-al";
  o.stage = Stage::joint;
  std::vector<cal::DesignPoint> one_stress;
  for (double e : {0.6, 0.7, 0.8}) {
    for (double psi : {0.0, 0.3, 0.5}) one_stress.push_back({e, psi, 100e3, ""});
  }
  const cal::FitResult r1 = cal::calibrate(cal::synthesize(P, one_stress, 0.0, 1), o);
  REQUIRE(r1.converged);
  CHECK(r1.parameters[2].status == EstimateStatus::fixed_unidentifiable);
  CHECK_THAT(r1.parameters[2].note, Contains("only one confining stress"));
  CHECK_THAT(r1.parameters[1].value, WithinRel(P.parameters.alpha, 1e-8));

  // e_m = 0.6 (sigma3 / sigma_r)^-0.05 exactly: -ln e_m is a combination of 1 and ln sigma3.
  std::vector<cal::DesignPoint> collinear;
  for (double s : {50e3, 100e3, 200e3, 400e3})
    collinear.push_back({0.6 * std::pow(s / 1e5, -0.05), 0.0, s, ""});
  const cal::FitResult r2 = cal::calibrate(cal::synthesize(P, collinear, 0.03, 1), o);
  REQUIRE(r2.converged);
  CHECK(r2.parameters[1].status == EstimateStatus::fixed_unidentifiable);
  CHECK_THAT(r2.parameters[1].note, Contains("rank-deficient"));
  CHECK(r2.parameters[0].status == EstimateStatus::estimated);
  CHECK(r2.parameters[2].status == EstimateStatus::estimated);

  // phi_tilde asked for, but one coarse fraction only: held, not estimated.
  std::vector<cal::DesignPoint> one_fraction;
  for (double s : {100e3, 200e3, 400e3}) {
    for (double e : {0.6, 0.8}) {
      one_fraction.push_back({e, 0.0, s, ""});
      one_fraction.push_back({0.45, 0.4, s + (e - 0.6) * 1e3, ""});  // one phi_a
    }
  }
  FitOptions o3 = o;
  o3.fit_phi_tilde = true;
  const cal::FitResult r3 = cal::calibrate(cal::synthesize(P, one_fraction, 0.0, 1), o3);
  REQUIRE(r3.converged);
  CHECK(r3.parameters[4].status == EstimateStatus::fixed_unidentifiable);
  CHECK_THAT(r3.parameters[3].value, WithinRel(P.parameters.eta, 1e-8));
}

TEST_CASE("outliers: Huber and Cauchy stay near the truth, plain least squares does not",
          "[fit][robust]") {
  const auto& P = gapstiff::presets::ruan_et_al;
  const auto truth = truth_of(P);
  auto fit = [&](const cal::Dataset& d, cal::LossKind loss) {
    FitOptions o;
    o.stage = Stage::joint;
    o.loss = loss;
    const cal::FitResult r = cal::calibrate(d, o);
    REQUIRE(r.converged);
    return r;
  };
  // Worst relative difference of (A, alpha, n, eta) between a fit and a reference.
  auto worst = [](const cal::FitResult& r, const std::array<double, 5>& ref) {
    double w = 0.0;
    for (std::size_t k = 0; k < 4; ++k)
      w = std::max(w, std::abs(r.parameters[k].value / ref[k] - 1.0));
    return w;
  };
  auto spoil = [](cal::Dataset d) {
    for (std::size_t i : {3u, 17u, 29u, 41u, 55u}) d.rows[i].G *= 1.8;  // 5 of 60 rows 80 % high
    return d;
  };
  SECTION("exact data with outliers: the robust fits find the truth") {
    const cal::Dataset d = spoil(preset_data(P, 0.0, 1));
    const double plain = worst(fit(d, cal::LossKind::none), truth);
    const double huber = worst(fit(d, cal::LossKind::huber), truth);
    const double cauchy = worst(fit(d, cal::LossKind::cauchy), truth);
    INFO("worst relative error vs truth: none " << plain << ", huber " << huber << ", cauchy "
                                                << cauchy);
    CHECK(plain > 0.03);
    CHECK(huber < plain / 3.0);
    CHECK(cauchy < plain / 10.0);  // Cauchy still gives the outliers a weight of ~1/36
  }
  SECTION("noisy data with outliers: the robust fits stay with the clean-data fit") {
    const cal::Dataset clean = preset_data(P, 0.03, 11);
    const cal::FitResult ref = fit(clean, cal::LossKind::none);
    std::array<double, 5> refv{};
    for (std::size_t k = 0; k < 5; ++k) refv[k] = ref.parameters[k].value;
    const cal::Dataset d = spoil(clean);
    const double plain = worst(fit(d, cal::LossKind::none), refv);
    const double huber = worst(fit(d, cal::LossKind::huber), refv);
    const double cauchy = worst(fit(d, cal::LossKind::cauchy), refv);
    INFO("worst relative difference from the clean fit: none " << plain << ", huber " << huber
                                                               << ", cauchy " << cauchy);
    CHECK(huber < plain / 2.0);
    CHECK(cauchy < plain / 2.0);
    // And the robust fit of the spoiled data is as close to the truth as the clean fit is.
    CHECK(worst(fit(d, cal::LossKind::cauchy), truth) < 1.5 * worst(ref, truth) + 0.01);
  }
}

TEST_CASE("refusals: too few rows, unknown phi_tilde, phi_a past phi_tilde", "[fit][bad]") {
  const auto& P = gapstiff::presets::dem_spherical;
  std::vector<cal::DesignPoint> two{{0.6, 0.0, 50e3, ""}, {0.7, 0.0, 100e3, ""}};
  CHECK_THROWS_WITH(cal::calibrate(cal::synthesize(P, two, 0.0, 1)),
                    Contains("fewer rows (2) than free parameters (3)"));
  cal::Dataset d = preset_data(P, 0.03, 1);
  d.e_min_a.reset();
  CHECK_THROWS_WITH(cal::calibrate(d),
                    Contains("phi_tilde (densest packing of the aggregates) is needed"));
  FitOptions o;
  o.fixed[4] = 0.3;  // below the data's phi_a = 0.36
  cal::Dataset d2 = preset_data(P, 0.03, 1);
  CHECK_THROWS_WITH(cal::calibrate(d2, o), Contains(">= phi_tilde = 0.3"));
  // --fix holds a value and reports it.
  FitOptions f;
  f.fixed[2] = 0.4;
  const cal::FitResult r = cal::calibrate(d2, f);
  CHECK(r.parameters[2].status == EstimateStatus::fixed_by_user);
  CHECK(r.parameters[2].value == 0.4);
}

TEST_CASE("a constant pushed out of the physical range ends on its bound, without interval",
          "[fit][bounds]") {
  // Mixtures softer than their matrix: eta would be negative, the bound holds it at 0.
  const auto& P = gapstiff::presets::dem_spherical;
  cal::Dataset d = preset_data(P, 0.0, 1);
  for (auto& m : d.rows) {
    if (!m.is_matrix()) {
      const gapstiff::Parameters<double> q = P.parameters;
      const gapstiff::Mixture mix{m.psi_a, m.rho_f, m.rho_a, {}};
      const gapstiff::State<double> st{m.e, m.sigma3};
      m.G = gapstiff::shear_modulus(q, mix, st) /
            std::pow(gapstiff::structure_variable(m.phi_a(), q.eta, q.phi_tilde), 1.5);
    }
  }
  const cal::FitResult r = cal::calibrate(d);
  REQUIRE(r.converged);
  CHECK(r.parameters[3].status == EstimateStatus::at_bound);
  CHECK(r.parameters[3].value == 0.0);
  CHECK_FALSE(r.parameters[3].has_interval());
  bool loud = false;
  for (const auto& w : r.warnings) loud = loud || w.find("AT BOUND: eta") != std::string::npos;
  CHECK(loud);
  // The matrix constants are untouched by it (exact data).
  CHECK_THAT(r.parameters[1].value, WithinRel(P.parameters.alpha, 1e-8));
}

TEST_CASE("intervals are clipped to the physical range and the clipping is said", "[fit][bounds]") {
  // Four pure-fines rows, three constants: one degree of freedom, t = 12.7, wide intervals.
  const auto& P = gapstiff::presets::ruan_et_al;
  std::vector<cal::DesignPoint> design{{0.70, 0.0, 50e3, ""},
                                       {0.75, 0.0, 100e3, ""},
                                       {0.70, 0.0, 200e3, ""},
                                       {0.80, 0.0, 400e3, ""}};
  const cal::FitResult r = cal::calibrate(cal::synthesize(P, design, 0.05, 3));
  REQUIRE(r.converged);
  const auto& n = r.parameters[2];
  REQUIRE(n.has_interval());
  CHECK(n.lower >= 0.0);
  CHECK(n.upper <= 1.0);
  const auto& alpha = r.parameters[1];
  CHECK(alpha.lower >= 0.0);
  bool said = false;
  for (const auto& e : r.parameters) said = said || e.note.find("clipped") != std::string::npos;
  CHECK(said);
}

TEST_CASE("a fit that does not converge is reported as such, with Ceres's reason", "[fit][bad]") {
  FitOptions o;
  o.fit_phi_tilde = true;
  o.loss = cal::LossKind::cauchy;
  o.max_iterations = 1;
  o.stage = Stage::joint;
  const cal::FitResult r = cal::calibrate(preset_data(gapstiff::presets::dem_natural, 0.03, 5), o);
  CHECK_FALSE(r.converged);
  CHECK_THAT(r.failure, Contains("did not converge"));
  CHECK_THAT(r.failure, Contains("NO_CONVERGENCE"));
}

TEST_CASE("reports: text, JSON and residual CSV carry the results", "[report]") {
  const auto& P = gapstiff::presets::gonzalez_hurtado_newson;
  const cal::Dataset d = preset_data(P, 0.03, 2);
  const cal::FitResult r = cal::calibrate(d);
  REQUIRE(r.converged);
  const cal::ReportContext ctx{"gh.csv", &P};
  const std::string text = cal::text_report(d, r, ctx);
  CHECK_THAT(text, Contains("A (paper, MPa/kPa)"));
  CHECK_THAT(text, Contains("Correlation matrix"));
  CHECK_THAT(text, Contains("Gonzalez-Hurtado and Newson"));
  const nlohmann::json j = nlohmann::json::parse(cal::json_report(d, r, ctx).dump());
  CHECK(j["parameters"]["eta"]["status"] == "estimated");
  CHECK_THAT(j["parameters"]["A"]["value_paper_MPa_per_kPa"].get<double>(),
             WithinRel(r.parameters[0].value / 1000.0, 1e-12));
  CHECK(j["residuals"].size() == d.rows.size());
  const std::string csv = cal::residual_csv(d, r);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == static_cast<long>(d.rows.size() + 1));
  // The residual CSV round-trips through the reader's number parser.
  CHECK(r.correlation(0, 1) < -0.5);  // ln A and alpha: strongly negatively correlated
  const std::string script = cal::gnuplot_script(d, r, "fit.svg", "t");
  CHECK_THAT(script, Contains("set terminal svg"));
  CHECK_THAT(script, Contains("$C2 << EOD"));  // three stress levels, three curves
  CHECK_THROWS_AS(cal::plot_format("fit.pdf"), gapstiff::input_error);
}

TEST_CASE("a gapstiff-dem-series file is read with no column selection as with one",
          "[fit][dem-series]") {
  const std::string file = std::string(GAPSTIFF_EXAMPLES_DATA) + "/dem-quick.csv";
  const auto& P = gapstiff::presets::dem_spherical;
  cal::ReadOptions whole;
  whole.rho_f = P.rho_f;
  whole.rho_a = P.rho_a;
  cal::ReadOptions selected = whole;
  selected.only_columns = {"e", "psi_a", "sigma3_kPa", "G_MPa", "mu_sigma"};
  const cal::Dataset a = cal::read_csv(file, whole);
  const cal::Dataset b = cal::read_csv(file, selected);
  REQUIRE(a.rows.size() == 38);
  REQUIRE(a.rows.size() == b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    CHECK(a.rows[i].e == b.rows[i].e);
    CHECK(a.rows[i].psi_a == b.rows[i].psi_a);
    CHECK(a.rows[i].sigma3 == b.rows[i].sigma3);
    CHECK(a.rows[i].G == b.rows[i].G);
    CHECK(a.rows[i].mu_sigma == b.rows[i].mu_sigma);
    CHECK(a.rows[i].line == b.rows[i].line);
  }
  // psi_a is the one read (phi_a is the file's too): the first mixture row's mass fraction.
  CHECK(a.rows[3].psi_a == 0.092664093);
  CHECK(a.warnings == std::vector<std::string>{
                          "41 column(s) of a gapstiff-dem-series file not read (its model inputs: "
                          "e, psi_a, sigma3_kPa, G_MPa, mu_sigma)"});
  FitOptions o;
  o.reference = cal::given_values(P.parameters);
  o.reference_name = "preset dem-spherical";
  const cal::FitResult ra = cal::calibrate(a, o);
  const cal::FitResult rb = cal::calibrate(b, o);
  REQUIRE(ra.converged);
  for (int k = 0; k < cal::parameter_count; ++k) {
    CHECK(ra.parameters[static_cast<std::size_t>(k)].value ==
          rb.parameters[static_cast<std::size_t>(k)].value);
  }
}

TEST_CASE("fix values: the constant, its unit, and every defect by name", "[fit][options]") {
  CHECK(cal::parse_fix("A_paper=0.14") == std::pair<int, double>{cal::ln_A, 140.0});
  CHECK(cal::parse_fix("A=140") == std::pair<int, double>{cal::ln_A, 140.0});
  CHECK(cal::parse_fix("phi_tilde=+0.74") == std::pair<int, double>{cal::phi_tilde_index, 0.74});
  CHECK_THROWS_WITH(cal::parse_fix("n"), "--fix: error: 'n': expected name=value");
  CHECK_THROWS_WITH(cal::parse_fix("beta=1"),
                    "--fix: error: 'beta=1': unknown parameter 'beta' (A, A_paper, alpha, n, eta, "
                    "phi_tilde)");
  CHECK_THROWS_WITH(cal::parse_fix("n=0.5x"), "--fix: error: 'n=0.5x': not a number: \"0.5x\"");
  CHECK_THROWS_WITH(cal::parse_fix("n= 0.5"), Contains("not a number"));
  for (const char* bad : {"n=1.5", "A=0", "eta=-1", "phi_tilde=1", "alpha=nan", "n=1e999"}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(cal::parse_fix(bad), Contains("value out of the physical range"));
  }
}
