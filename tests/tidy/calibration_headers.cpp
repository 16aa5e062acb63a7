// One translation unit that includes every header of the calibration component and instantiates
// its templates and inline functions on a small synthetic data set, so that clang-tidy (see
// .clang-tidy) and the strict warnings (-Wconversion -Wsign-conversion -Wshadow) see all of its
// code. Built and run as part of the test suite.
#include <cmath>
#include <gapstiff/calibration/calibration.hpp>
#include <gapstiff/calibration/fit_card.hpp>
#include <gapstiff/calibration/run.hpp>
#include <string>
#include <vector>

int main() try {
  namespace cal = gapstiff::calibration;
  const gapstiff::Preset& P = gapstiff::presets::dem_spherical;
  const cal::Dataset d = cal::synthesize(P, cal::paper_design(P.key), 0.03, 7);
  const cal::Dataset read = cal::parse_csv(cal::to_csv(d, {"instantiated"}), "d.csv");
  cal::FitOptions o;
  o.reference = cal::given_values(P.parameters);
  const cal::FitResult fit = cal::calibrate(read, o);
  const cal::FitResult joint = cal::fit_joint(read, o);
  const cal::FitResult structure = cal::fit_structure(read, cal::fit_matrix(read, o), o);
  const cal::ReportContext ctx{"d.csv", &P};
  std::size_t size = cal::text_report(read, fit, ctx).size() + cal::residual_csv(read, fit).size();
  size += cal::json_report(read, joint, ctx).dump().size();
  size += cal::gnuplot_script(read, fit, "fit.svg", "t").size() + structure.rows.size();
  cal::CompareOptions co;
  co.phi_tilde = P.parameters.phi_tilde;
  const auto scores = cal::compare_models(read, co);
  size +=
      cal::comparison_table(scores).size() + cal::comparison_json("d.csv", read, scores, co).size();
  size += cal::comparison_gnuplot_script(read, scores, "cmp.png", "t").size();
  const auto [k, v] = cal::parse_fix("A_paper=0.14");
  double sum = static_cast<double>(size) + v + k;
  sum += cal::LogResidual(read.rows.front()).gradient(cal::Theta{4.9, 3.9, 0.37, 2.8, 0.74})(0, 0);
  const cal::Theta start{0.0, 0.0, 0.0, 0.0, P.parameters.phi_tilde};
  sum += cal::linear_least_squares(read.rows, start, cal::Mask{true, true, true, true, false}).rss;
  cal::ReadOptions by_group;
  by_group.group_by = "group";
  const cal::Dataset groups = cal::parse_csv(cal::to_csv(d, {"instantiated"}), "d.csv", by_group);
  const std::vector<cal::GroupFit> fits = cal::calibrate_groups(groups, o);
  sum +=
      static_cast<double>(cal::group_text_report(fits, "d.csv", "group", &P).size() +
                          cal::group_json(fits, "d.csv", "group", &P).dump().size() +
                          cal::group_gnuplot_script(fits, "fit.svg", "t").size() +
                          cal::void_ratio_ranking(cal::compare_groups(groups, co), "group").size() +
                          cal::outlier_rows(fit).size());
  cal::RunRequest r;
  r.input = "d.csv";
  cal::use_preset(r, P);
  sum += r.read.rho_f.value_or(0.0) + cal::student_t_quantile(0.975, 10.0);
  return fit.converged && joint.converged && std::isfinite(sum) ? 0 : 1;
} catch (...) {
  return 2;
}
