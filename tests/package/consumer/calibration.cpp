// A downstream program of gapstiff::calibration: fit noise-free synthetic data of Table 2's
// first row and recover its constants; the JSON report links nlohmann-json through the target.
#include <cmath>
#include <cstdio>
#include <gapstiff/calibration/calibration.hpp>

int main() {
  const gapstiff::Preset& p = gapstiff::presets::dem_spherical;
  const auto data = gapstiff::calibration::synthesize(p, gapstiff::calibration::paper_design(p.key),
                                                      /*noise*/ 0.0, /*seed*/ 1);
  const auto fit = gapstiff::calibration::calibrate(data);
  const double A = fit.parameters[0].value, eta = fit.parameters[3].value;
  const auto json = gapstiff::calibration::json_report(data, fit, {});
  std::printf("A = %.6g (truth %.6g), eta = %.6g (truth %.6g), %zu JSON keys\n", A, p.parameters.A,
              eta, p.parameters.eta, json.size());
  const bool ok = fit.converged && std::abs(A / p.parameters.A - 1.0) < 1e-6 &&
                  std::abs(eta - p.parameters.eta) < 1e-6 && !json.empty();
  return ok ? 0 : 1;
}
