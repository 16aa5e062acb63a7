// The fit file: what gapstiff-calibrate --json writes reads back to the same numbers, and a
// truncated, edited, unversioned or other-version file is refused with its name.
#include <nlohmann/json.hpp>
#include <string>

#include "gapstiff/calibration/calibration.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

namespace cal = gapstiff::calibration;
using Catch::Matchers::Contains;

namespace {

struct Written {
  cal::Dataset data;
  cal::FitResult fit;
  nlohmann::json doc;
};

Written written_fit() {
  Written w;
  w.data = cal::synthesize(gapstiff::presets::ruan_et_al,
                           cal::paper_design(gapstiff::presets::ruan_et_al.key), 0.03, 3);
  w.data.source = "ruan.csv";
  w.fit = cal::calibrate(w.data);
  REQUIRE(w.fit.converged);
  cal::ReportContext ctx;
  ctx.input = w.data.source;
  w.doc = cal::json_report(w.data, w.fit, ctx);
  return w;
}

std::string refusal(const std::string& text, const std::string& name = "my fit.json") {
  try {
    (void)cal::parse_fit_file(text, name);
  } catch (const gapstiff::input_error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("a fit file reads back to the fit's numbers, bit for bit", "[fit-file]") {
  const Written w = written_fit();
  const cal::FitFile f = cal::parse_fit_file(w.doc.dump(2), "fit.json");
  for (std::size_t k = 0; k < 5; ++k) {
    INFO(cal::parameter_names[k]);
    const auto& a = w.fit.parameters[k];
    const auto& b = f.parameters[k];
    CHECK(a.status == b.status);
    if (std::isfinite(a.value)) CHECK(a.value == b.value);
    if (a.has_interval()) CHECK((a.lower == b.lower && a.upper == b.upper && a.se == b.se));
  }
  CHECK(f.covariance == w.fit.covariance);
  CHECK(f.residual_variance == w.fit.residual_variance);
  CHECK(f.residual_dof == w.fit.residual_dof);
  CHECK(f.sigma_r == w.fit.sigma_r);
  const gapstiff::Parameters<double> p = f.model();
  const gapstiff::Parameters<double> q = w.fit.model();
  CHECK((p.A == q.A && p.alpha == q.alpha && p.n == q.n && p.eta == q.eta &&
         p.phi_tilde == q.phi_tilde && p.sigma_r == q.sigma_r));
  REQUIRE(f.rho_f.has_value());
  CHECK(*f.rho_f == w.data.rows.front().rho_f);
}

TEST_CASE("a truncated, edited or other-version fit file is refused with its name",
          "[fit-file][bad]") {
  const Written w = written_fit();
  const std::string text = w.doc.dump(2);
  // Truncated anywhere: the file's name and where it stops.
  for (const double f : {0.1, 0.5, 0.99}) {
    const std::string msg = refusal(text.substr(0, static_cast<std::size_t>(f * text.size())));
    CHECK_THAT(msg, Contains("my fit.json:") && Contains("truncated"));
  }
  CHECK_THAT(refusal(""), Contains("my fit.json") && Contains("empty"));
  // A constant edited by hand: the checksum no longer matches.
  nlohmann::json edited = w.doc;
  edited["parameters"]["alpha"]["value"] =
      edited["parameters"]["alpha"]["value"].get<double>() * 1.01;
  CHECK_THAT(refusal(edited.dump()), Contains("my fit.json") && Contains("checksum"));
  nlohmann::json dens = w.doc;
  dens["densities"]["rho_a"] = 2500.0;
  CHECK_THAT(refusal(dens.dump()), Contains("checksum"));
  // An older file (no schema, no version) and another version, each said so.
  nlohmann::json old = w.doc;
  old.erase("schema");
  old.erase("version");
  old.erase("checksum");
  CHECK_THAT(refusal(old.dump()), Contains("my fit.json") && Contains("older gapstiff-calibrate"));
  nlohmann::json other = w.doc;
  other["version"] = cal::fit_schema_version + 1;
  other["checksum"] = cal::fit_checksum(other);
  CHECK_THAT(refusal(other.dump()),
             Contains("my fit.json") &&
                 Contains("version " + std::to_string(cal::fit_schema_version + 1)));
  nlohmann::json zero = w.doc;
  zero["version"] = 0;
  CHECK_THAT(refusal(zero.dump()), Contains("version 0") && Contains("older"));
  CHECK_THAT(refusal("[1, 2]"), Contains("not a gapstiff fit file"));
  // Consistent numbers that contradict each other, with a recomputed checksum: still refused.
  nlohmann::json forged = w.doc;
  forged["parameters"]["n"]["std_error"] =
      forged["parameters"]["n"]["std_error"].get<double>() * 2.0;
  forged["checksum"] = cal::fit_checksum(forged);
  CHECK_THAT(refusal(forged.dump()), Contains("parameters.n") && Contains("do not follow"));
  // The unedited text is accepted.
  CHECK(refusal(text) == "(accepted)");
}

TEST_CASE("constants not estimated are marked, a matrix-only fit refuses coarse states",
          "[fit-file]") {
  Written w = written_fit();
  const cal::FitFile f = cal::parse_fit_file(w.doc.dump(), "fit.json");
  // phi_tilde is given by the e_min_a column of the synthetic data: marked, not hidden.
  bool marked = false;
  for (const std::string& n : f.notes()) marked |= n.find("phi_tilde") != std::string::npos;
  CHECK(marked);
  cal::Dataset matrix_only = w.data;
  matrix_only.rows.erase(std::remove_if(matrix_only.rows.begin(), matrix_only.rows.end(),
                                        [](const cal::Measurement& m) { return !m.is_matrix(); }),
                         matrix_only.rows.end());
  const cal::FitResult r = cal::calibrate(matrix_only);
  REQUIRE(r.converged);
  const cal::FitFile m = cal::parse_fit_file(cal::json_report(matrix_only, r, {}).dump(), "m.json");
  CHECK_NOTHROW(m.require_structure("a state", 0.0));
  CHECK_THROWS_WITH(m.require_structure("a state", 0.3), Contains("m.json") && Contains("no eta"));
}
