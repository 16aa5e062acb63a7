// libFuzzer target: the LAMMPS data-file reader on arbitrary bytes, plain or gzip (bytes that
// start with gzip's magic are decompressed as read_data does, bounded to 1 MiB). It returns a
// scene with every body inside the cell and a finite, positive radius, or throws
// gapstiff::input_error with a one-line message naming the file; nothing else.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <gapstiff/dem/lammps_io.hpp>
#include <gapstiff/io/gzip_file.hpp>
#include <string>

namespace {
void check(const gapstiff::input_error& e) {
  const std::string w = e.what();
  if (w.rfind("fuzz.data", 0) != 0 || w.find('\n') != std::string::npos) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  namespace lmp = gapstiff::dem::lammps;
  try {
    if (gapstiff::io::is_gzip(text)) {
      text = gapstiff::io::gunzip(text, "fuzz.data", std::size_t{1} << 20);
    }
    lmp::ImportOptions opt;
    if (!text.empty() && (text[0] & 1) != 0) opt.type_map = {{1, gapstiff::dem::Phase::fine}};
    const gapstiff::dem::Simulation sim =
        lmp::parse_data(text, "fuzz.data", gapstiff::dem::Material{}, opt);
    const auto& B = sim.bodies;
    for (std::size_t i = 0; i < B.size(); ++i) {
      const double x[3] = {B.x[i], B.y[i], B.z[i]};
      for (int k = 0; k < 3; ++k) {
        if (!(x[k] >= 0.0 && x[k] < sim.cell.length[static_cast<std::size_t>(k)])) std::abort();
      }
      if (!(std::isfinite(sim.spheres.radius[i]) && sim.spheres.radius[i] > 0)) std::abort();
    }
  } catch (const gapstiff::input_error& e) {
    check(e);
  }
  return 0;
}
