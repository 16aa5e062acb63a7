// libFuzzer target: the calibration CSV reader (gapstiff/calibration/dataset.hpp) on arbitrary
// bytes. It returns valid measurements or throws one input_error whose one-line message starts
// with the file name and carries a line and a column >= 1; nothing else.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <gapstiff/calibration/dataset.hpp>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gapstiff::calibration::Dataset d = gapstiff::calibration::parse_csv(text, "fuzz.csv");
    for (const auto& m : d.rows) {
      const bool ok = std::isfinite(m.e) && m.e > 0.0 && m.psi_a >= 0.0 && m.psi_a < 1.0 &&
                      std::isfinite(m.sigma3) && m.sigma3 > 0.0 && std::isfinite(m.G) &&
                      m.G > 0.0 && m.mu_sigma > 0.0 && m.rho_f > 0.0 && m.rho_a > 0.0 &&
                      m.line >= 1 && std::isfinite(m.e_m()) && std::isfinite(m.phi_a());
      if (!ok) std::abort();
    }
  } catch (const gapstiff::input_error& e) {
    const std::string w = e.what();
    if (w.rfind("fuzz.csv:", 0) != 0 || w.find('\n') != std::string::npos || e.line() < 1 ||
        e.column() < 1) {
      std::abort();
    }
  }
  return 0;
}
