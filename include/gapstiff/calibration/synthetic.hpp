/// @file
/// Synthetic calibration data from the paper's Table 2 presets at the paper's test conditions,
/// with seeded log-normal noise; and a CSV writer for datasets. Used by the data generator, the
/// round-trip and coverage tests and the benchmark.
///
/// Designs (the stresses and coarse fractions of the paper's sources; void ratios as below):
/// - dem-spherical: Table 1, Series 1 and 2 (psi_a and e per stress exactly as printed),
///   50/100/200 kPa: 30 rows, 6 of them pure fines.
/// - dem-natural: Table 1, the pure-fines rows of Series 1 and 2 (same fines) and Series 3
///   (natural aggregates, psi_a 8.1/15.4/28.8/41.2 %) at 100 kPa, as printed: 10 rows.
/// - gonzalez-hurtado-newson: psi_a 0/0.236/0.455/0.637 at 60/120/240 kPa (§7.2), two
///   pluviation densities (matrix void ratio 0.60 and 0.70 at 60 kPa, +0.05 psi_a for the looser
///   matrix of the mixtures, -0.006 per doubling of stress; the paper does not print them): 24
///   rows.
/// - ruan-et-al: psi_a 0/0.3/0.5/0.7 (phi_a up to 0.45 < phi_tilde = 0.60) at
///   100/200/250/300/400 kPa and relative densities 35/50/60 % (e = e_max - Dr (e_max - e_min),
///   e_max = 1.00 - 0.35 psi_a, e_min = 0.60 - 0.25 psi_a; assumed): 60 rows.
/// Noise: G = G_model exp(noise z), z standard normal from mt19937_64 + Box-Muller (both fully
/// specified, so a seed gives the same data on every platform).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/io/csv.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/presets.hpp"

namespace gapstiff::calibration {

struct DesignPoint {
  double e;
  double psi_a;
  double sigma3;  ///< Pa
  std::string group;
};

/// The design of a preset's dataset (see the file comment). Throws input_error for an unknown key.
inline std::vector<DesignPoint> paper_design(std::string_view key) {
  std::vector<DesignPoint> d;
  const double stresses_dem[3] = {50e3, 100e3, 200e3};
  struct Series {
    const char* name;
    double psi[5];
    double e[5][3];
  };
  const Series s1{"series-1",
                  {0.0, 0.081, 0.154, 0.289, 0.523},
                  {{0.618, 0.617, 0.614},
                   {0.588, 0.587, 0.584},
                   {0.564, 0.563, 0.561},
                   {0.518, 0.517, 0.515},
                   {0.443, 0.442, 0.440}}};
  const Series s2{"series-2",
                  {0.0, 0.081, 0.156, 0.295, 0.531},
                  {{0.653, 0.652, 0.650},
                   {0.633, 0.631, 0.630},
                   {0.608, 0.607, 0.605},
                   {0.564, 0.562, 0.561},
                   {0.479, 0.478, 0.477}}};
  if (key == "dem-spherical") {
    for (const Series* s : {&s1, &s2}) {
      for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 3; ++j) d.push_back({s->e[i][j], s->psi[i], stresses_dem[j], s->name});
      }
    }
  } else if (key == "dem-natural") {
    for (const Series* s : {&s1, &s2}) {
      for (int j = 0; j < 3; ++j) d.push_back({s->e[0][j], 0.0, stresses_dem[j], s->name});
    }
    const double psi[4] = {0.081, 0.154, 0.288, 0.412};
    const double e[4] = {0.589, 0.566, 0.527, 0.493};
    for (int i = 0; i < 4; ++i) d.push_back({e[i], psi[i], 100e3, "series-3"});
  } else if (key == "gonzalez-hurtado-newson") {
    const Preset& p = presets::gonzalez_hurtado_newson;
    const double psi[4] = {0.0, 0.236, 0.455, 0.637};
    const double stress[3] = {60e3, 120e3, 240e3};
    const double e0[2] = {0.60, 0.70};
    const char* names[2] = {"dense", "loose"};
    for (int k = 0; k < 2; ++k) {
      for (double ps : psi) {
        for (double st : stress) {
          const double e_m = e0[k] + 0.05 * ps - 0.006 * std::log2(st / 60e3);
          const double s = aggregate_solid_share(ps, p.rho_f, p.rho_a);
          d.push_back({e_m * (1.0 - s), ps, st, names[k]});
        }
      }
    }
  } else if (key == "ruan-et-al") {
    const double psi[4] = {0.0, 0.3, 0.5, 0.7};
    const double stress[5] = {100e3, 200e3, 250e3, 300e3, 400e3};
    const double Dr[3] = {0.35, 0.50, 0.60};
    const char* names[3] = {"Dr35", "Dr50", "Dr60"};
    for (int k = 0; k < 3; ++k) {
      for (double ps : psi) {
        const double e_max = 1.00 - 0.35 * ps;
        const double e_min = 0.60 - 0.25 * ps;
        const double e = e_max - Dr[k] * (e_max - e_min);
        for (double st : stress) d.push_back({e, ps, st, names[k]});
      }
    }
  } else {
    throw input_error("preset", "unknown preset '" + std::string(key) +
                                    "' (dem-spherical, dem-natural, gonzalez-hurtado-newson, "
                                    "ruan-et-al)");
  }
  return d;
}

/// Standard normal deviates from mt19937_64 by Box-Muller (portable: no std::normal_distribution).
class PortableNormal {
 public:
  explicit PortableNormal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double t = 2.0 * 3.14159265358979323846 * u2;
    spare_ = r * std::sin(t);
    has_spare_ = true;
    return r * std::cos(t);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// A dataset from a preset's constants at the design points, G = G_model exp(noise z).
/// The e_min_a of the result is 1/phi_tilde - 1 (so phi_tilde is "given" by the data).
inline Dataset synthesize(const Preset& preset, const std::vector<DesignPoint>& design,
                          double noise, std::uint64_t seed) {
  Dataset d;
  d.source = std::string(preset.key) + " (synthetic)";
  PortableNormal z(seed);
  for (const auto& pt : design) {
    Measurement m;
    m.e = pt.e;
    m.psi_a = pt.psi_a;
    m.sigma3 = pt.sigma3;
    m.rho_f = preset.rho_f;
    m.rho_a = preset.rho_a;
    m.group = pt.group;
    const double g = shear_modulus(preset.parameters, Mixture{m.psi_a, m.rho_f, m.rho_a, {}},
                                   State<double>(m.e, m.sigma3));
    m.G = noise > 0.0 ? g * std::exp(noise * z()) : g;
    d.rows.push_back(m);
  }
  d.e_min_a = 1.0 / preset.parameters.phi_tilde - 1.0;
  return d;
}

/// CSV text of a dataset: `group,e,psi_a,sigma3_kPa,G_MPa,rho_f,rho_a[,e_min_a]`, preceded by
/// `# ` comment lines. `digits` significant digits.
inline std::string to_csv(const Dataset& d, const std::vector<std::string>& comments,
                          int digits = 10) {
  std::string out;
  for (const auto& c : comments) out += "# " + c + "\n";
  out += "group,e,psi_a,sigma3_kPa,G_MPa,rho_f,rho_a";
  if (d.e_min_a) out += ",e_min_a";
  out += "\n";
  auto num = [&](double x) { return io::format_significant(x, digits); };
  for (const auto& m : d.rows) {
    const std::string g = io::csv_field(m.group);
    out += g + "," + num(m.e) + "," + num(m.psi_a) + "," + num(m.sigma3 / units::kPa) + "," +
           num(m.G / units::MPa) + "," + num(m.rho_f) + "," + num(m.rho_a);
    if (d.e_min_a) out += "," + num(*d.e_min_a);
    out += "\n";
  }
  return out;
}

}  // namespace gapstiff::calibration
