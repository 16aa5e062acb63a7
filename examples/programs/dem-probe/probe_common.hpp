// Shared by gapstiff-dem-probe and gapstiff-dem-lammps-bench: load a scene (LAMMPS data file,
// plain or gzip, or a gapstiff checkpoint), count rattlers, pick a time step.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "gapstiff/dem/checkpoint.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"

namespace probe_tool {

using namespace gapstiff::dem;

inline bool is_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::uint64_t magic = 0;
  f.read(reinterpret_cast<char*>(&magic), sizeof magic);
  return f && magic == detail::checkpoint_magic;
}

/// "1:fine,2:coarse" -> map (throws data_error on a bad entry)
inline std::map<int, Phase> parse_type_map(const std::string& s) {
  std::map<int, Phase> m;
  std::size_t at = 0;
  while (at < s.size()) {
    const auto comma = s.find(',', at);
    const std::string item =
        s.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw lammps::data_error(lammps::DataErrorKind::bad_value,
                               "--type-map entry '" + item + "' (want type:fine|coarse)");
    const int t = static_cast<int>(lammps::detail::to_int(item.substr(0, colon), "--type-map"));
    const std::string ph = item.substr(colon + 1);
    if (ph == "fine" || ph == "fines")
      m[t] = Phase::fine;
    else if (ph == "coarse")
      m[t] = Phase::coarse;
    else
      throw lammps::data_error(lammps::DataErrorKind::bad_value,
                               "--type-map phase '" + ph + "' (fine|coarse)");
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return m;
}

/// Bodies left after removing, repeatedly, those with fewer than 2 touching contacts; returns the
/// number of rattlers removed and the mean coordination of the rest.
inline std::size_t count_rattlers(const Simulation& sim, double* z_nonrattler = nullptr) {
  const std::size_t n = sim.bodies.size();
  std::vector<int> deg(n, 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0) continue;
    const auto a = sim.spheres.body[c.a], b = sim.spheres.body[c.b];
    if (a == b) continue;
    edges.emplace_back(a, b);
    ++deg[a];
    ++deg[b];
  }
  std::vector<char> gone(n, 0);
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < n; ++i)
      if (!gone[i] && deg[i] < 2) {
        gone[i] = 1;
        changed = true;
      }
    if (!changed) break;
    std::fill(deg.begin(), deg.end(), 0);
    for (const auto& e : edges)
      if (!gone[e.first] && !gone[e.second]) {
        ++deg[e.first];
        ++deg[e.second];
      }
  }
  std::size_t r = 0, ne = 0;
  for (std::size_t i = 0; i < n; ++i) r += gone[i];
  for (const auto& e : edges) ne += (!gone[e.first] && !gone[e.second]);
  if (z_nonrattler)
    *z_nonrattler = (n > r) ? 2.0 * static_cast<double>(ne) / static_cast<double>(n - r) : 0.0;
  return r;
}

inline double min_diameter(const Simulation& sim) { return 2.0 * sim.min_radius(); }

/// Protocol settings for a loaded scene: the kernel's defaults with the scene's smallest diameter.
inline ProtocolSettings settings_for(const Simulation& sim) {
  ProtocolSettings ps;
  ps.material = sim.material;
  ps.d_fine = min_diameter(sim);
  return ps;
}

}  // namespace probe_tool
