/// @file
/// Scene I/O with LAMMPS.
///
/// Import: a LAMMPS data file of `atom_style sphere` (Atoms columns `id type diameter density x y
/// z` with optional image flags `ix iy iz`; optional Velocities section `id vx vy vz wx wy wz`), an
/// orthogonal periodic box, `units si` (or `cgs`, converted), plain or gzip-compressed (read by
/// io::read_file_decompressed: inflated with zlib, the bytes bounded by ImportOptions::max_bytes). Counts are bounded before any memory is given to them: the atoms
/// against the file's length, the neighbour grid's cells against the atoms (scene_bounds.hpp). Positions are unwrapped with the image
/// flags and wrapped into [0, L). Types map to fines/coarse by a user map or, by default, by size
/// (diameter above the geometric mean of the smallest and largest diameter = coarse). A data file
/// carries no contact (tangential) history: the contacts are rebuilt from the overlaps with zero
/// tangential force, so a frictional packing imported here holds its normal forces only. A data
/// file does not say whether the box is periodic (that is the input script's `boundary`);
/// `check_boundary_command` refuses anything but `p p p` when the script is given.
///
/// Export: the data file plus an input script that reproduces the Eq. (6) contact law with
/// `pair_style granular`: `hertz/material E 0 nu` with E = 2 M (1 + nu) gives, for identical
/// materials, E_eff = 1/(2 (1 - nu^2)/E) = M/(1 - nu) and Fn = 4/3 E_eff sqrt(R*) delta^1.5, i.e.
/// Eq. (6) exactly; `tangential mindlin/force NULL 0 mu` takes G = E/(2(1 + nu)) = M and
/// G_eff = 1/(2 (2 - nu)/G) = M/(2 (2 - nu)), k_t = 8 G_eff sqrt(R* delta) = 4 M sqrt(R* delta)/(2
/// - nu), Eq. (6) exactly (no factor difference; checked against `lmp` by tests/dem). The
/// /force variant keeps the tangential force as history and adds dFt = -k_t dxi, as gapstiff's
/// incremental spring does (plain `mindlin` keeps the displacement and scales all of it by the
/// current k_t). Clumps are refused: LAMMPS rigid bodies (fix rigid/small) would need the
/// 123-sphere templates as molecules, which this exporter does not write.
///
/// Errors: every refusal is a gapstiff::input_error naming the file and line (what():
/// "FILE:LINE: error: REASON") and saying what is wrong: a file that cannot be read or
/// decompressed, one that ends inside the header or a section, a count that disagrees with the
/// rows, an atom style other than sphere, a tilted box, a missing section or header line, a
/// boundary other than p p p, an unparsable or non-physical number, or something the kernel
/// cannot represent (bonds, other sections, clumps on export).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/scene_bounds.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/atomic_file.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/gzip_file.hpp"
#include "gapstiff/io/output_set.hpp"

namespace gapstiff::dem::lammps {

struct ImportOptions {
  /// LAMMPS type -> phase; types absent from a non-empty map are an error. Empty: by size.
  std::map<int, Phase> type_map;
  std::string units = "si";  ///< "si" or "cgs" (cm, g/cm^3, cm/s)
  double skin = -1.0;        ///< Verlet skin, m; < 0: 0.15 of the smallest diameter
  bool read_velocities = true;
  /// The most bytes of a data file, plain or after decompression (about 2.5 million atoms).
  std::size_t max_bytes = std::size_t{256} << 20;
};

struct ImportReport {
  std::size_t atoms = 0, types = 0, fines = 0, coarse = 0;
  bool had_velocities = false, had_image_flags = false;
  std::string title;
  std::vector<std::string> notes;
};

namespace detail {

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}
inline std::string strip_comment(const std::string& s) {
  const auto h = s.find('#');
  return trim(h == std::string::npos ? s : s.substr(0, h));
}
inline std::vector<std::string> split(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}
inline bool is_section_keyword(const std::string& line) {
  const std::string t = strip_comment(line);
  return !t.empty() && std::isalpha(static_cast<unsigned char>(t[0]));
}

/// The lines of a data file, read one by one with their numbers; refusals name file:line.
class DataLines {
 public:
  DataLines(const std::string& text, std::string source)
      : in_(text), source_(std::move(source)), bytes_(text.size()) {}
  /// The size of the whole text, bytes.
  [[nodiscard]] std::size_t bytes() const noexcept { return bytes_; }
  /// The next line into `line`; false at the end.
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_;
    return true;
  }
  /// The next line that is not blank once its comment is stripped (into `line`, stripped into
  /// `text`); false at the end.
  bool next_content(std::string& line, std::string& text) {
    while (next(line)) {
      text = strip_comment(line);
      if (!text.empty()) return true;
    }
    return false;
  }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// Refuses the file at the present line.
  [[noreturn]] void refuse(const std::string& reason) const {
    throw input_error(source_, line_, 0, reason);
  }
  /// Refuses the file as a whole.
  [[noreturn]] void refuse_file(const std::string& reason) const {
    throw input_error(source_, reason);
  }
  /// A finite number (strtod, not stod: stod throws on a subnormal value, which LAMMPS writes for
  /// velocities that have decayed to ~1e-320; an overflow gives inf and is refused).
  [[nodiscard]] double number(const std::string& w) const {
    const char* begin = w.c_str();
    char* end = nullptr;
    const double v = w.empty() ? 0.0 : std::strtod(begin, &end);
    const std::size_t used = w.empty() ? 0 : static_cast<std::size_t>(end - begin);
    if (used != w.size() || !std::isfinite(v)) refuse("'" + w + "' is not a finite number");
    return v;
  }
  [[nodiscard]] long long integer(const std::string& w) const {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(w, &used);
    } catch (...) {
      used = 0;
    }
    if (used != w.size()) refuse("'" + w + "' is not an integer");
    return v;
  }

 private:
  std::istringstream in_;
  std::string source_;
  std::size_t bytes_ = 0;
  std::size_t line_ = 0;
};

/// Reads the whole file (io/gzip_file.hpp: its size bounded, gzip decompressed by its magic
/// bytes and stopped at the bound).
inline std::string slurp(const std::string& path, std::size_t max_bytes) {
  return io::read_file_decompressed(path, max_bytes);
}

/// The header of a data file: title, counts, box, and the line of the first section keyword.
struct DataHeader {
  std::string title;
  long long atoms = -1, types = -1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool have[3] = {false, false, false};
  std::string first_section;
};

/// Reads the header lines up to the first section keyword.
inline DataHeader read_header(DataLines& in) {
  DataHeader h;
  std::string line, t;
  if (!in.next(line)) in.refuse_file("empty file");
  h.title = trim(line);
  while (in.next_content(line, t)) {
    if (is_section_keyword(t)) {
      h.first_section = line;
      break;
    }
    const auto w = split(t);
    const char* axes[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
    bool box = false;
    for (int k = 0; k < 3 && !box; ++k)
      if (w.size() >= 4 && w[2] == axes[k][0] && w[3] == axes[k][1]) {
        h.lo[k] = in.number(w[0]);
        h.hi[k] = in.number(w[1]);
        h.have[k] = true;
        box = true;
      }
    if (box) continue;
    if (w.size() >= 6 && w[3] == "xy" && w[4] == "xz" && w[5] == "yz") {
      in.refuse("triclinic box (xy xz yz = " + w[0] + " " + w[1] + " " + w[2] +
                "); gapstiff's cell is orthogonal");
    } else if (w.size() == 2 && w[1] == "atoms") {
      h.atoms = in.integer(w[0]);
    } else if (w.size() == 3 && w[1] == "atom" && w[2] == "types") {
      h.types = in.integer(w[0]);
    } else if (w.size() >= 2) {
      // other header counts (bonds, angles, ellipsoids, extra/... per/atom): only zero is accepted
      if (in.integer(w[0]) != 0)
        in.refuse("header '" + t + "': atom_style sphere scenes have none");
    } else {
      in.refuse("unrecognised header line '" + t + "'");
    }
  }
  return h;
}

/// Refuses a header without atoms, atom types, a box along each axis or a first section.
inline void check_header(const DataHeader& h, const DataLines& in) {
  if (h.atoms < 0) in.refuse_file("no 'N atoms' header line");
  if (h.atoms == 0) in.refuse_file("0 atoms");
  // An Atoms line has at least 7 numbers of 1 character and their blanks (14 bytes).
  const auto most_atoms = static_cast<long long>(in.bytes() / 14);
  if (h.atoms > most_atoms) {
    in.refuse_file("the header announces " + std::to_string(h.atoms) + " atoms; a file of " +
                   std::to_string(in.bytes()) + " bytes holds at most " +
                   std::to_string(most_atoms) + " Atoms lines");
  }
  if (h.types < 1) in.refuse_file("no 'N atom types' header line");
  if (h.types > h.atoms) {
    in.refuse_file(std::to_string(h.types) + " atom types for " + std::to_string(h.atoms) +
                   " atoms (at most one type per atom)");
  }
  for (int k = 0; k < 3; ++k) {
    const char axis = "xyz"[k];
    if (!h.have[k]) {
      std::string reason = "no '";
      reason += axis;
      reason += "lo ";
      reason += axis;
      reason += "hi' header line";
      in.refuse_file(reason);
    }
    if (!(h.hi[k] > h.lo[k])) in.refuse_file(std::string("empty box along ") + axis);
    if (!std::isfinite(h.hi[k] - h.lo[k])) {
      in.refuse_file(std::string("the box along ") + axis + " is wider than a double holds");
    }
  }
  if (h.first_section.empty()) in.refuse_file("no Atoms section (file ends after the header)");
}

/// How far (in box lengths) an atom, unwrapped by its image flags, may lie from the box: its image
/// in the box is then known to about 1e-10 of the edge.
inline constexpr double max_box_lengths_away = 1e6;

/// One atom as read (SI units, position unwrapped by its image flags).
struct Atom {
  long long id = 0;
  int type = 0;
  double d = 0, rho = 0, x[3] = {0, 0, 0}, v[6] = {0, 0, 0, 0, 0, 0};
  bool has_v = false;
};

/// The atoms of the sections read so far.
struct AtomTable {
  std::vector<Atom> atoms;
  std::map<long long, std::size_t> by_id;
  bool got_atoms = false, had_velocities = false, had_image_flags = false;
};

/// The factors to SI: lengths (and velocities) and densities.
struct UnitScale {
  double length = 1.0, density = 1.0;
};

/// Reads the n rows of a section (blank and comment lines skipped), calling row(words) for each.
template <class Row>
void read_rows(DataLines& in, std::size_t n, const std::string& section, Row&& row) {
  std::string line, t;
  for (std::size_t got = 0; got < n; ++got) {
    if (!in.next_content(line, t))
      in.refuse(section + " section ends after " + std::to_string(got) + " of " +
                std::to_string(n) + " lines");
    if (is_section_keyword(t)) {
      std::string reason = "section '";
      reason += t;
      reason += "' starts after " + std::to_string(got) + " of the " + std::to_string(n);
      reason += " " + section + " lines the header announces";
      in.refuse(reason);
    }
    row(split(t));
  }
}

/// The Atoms section of atom_style sphere: id type diameter density x y z [ix iy iz].
inline void read_atoms(DataLines& in, const DataHeader& h, const std::string& style, UnitScale u,
                       AtomTable& table) {
  if (table.got_atoms) in.refuse("a second Atoms section");
  table.got_atoms = true;
  if (!style.empty() && style != "sphere")
    in.refuse("'Atoms # " + style + "': only atom_style sphere is read");
  table.atoms.reserve(static_cast<std::size_t>(h.atoms));
  read_rows(in, static_cast<std::size_t>(h.atoms), "Atoms", [&](const std::vector<std::string>& w) {
    if (w.size() != 7 && w.size() != 10)
      in.refuse(std::to_string(w.size()) +
                " columns; atom_style sphere has 7 (id type diameter density x y z) or 10 "
                "(+ ix iy iz)");
    Atom a;
    a.id = in.integer(w[0]);
    a.type = static_cast<int>(in.integer(w[1]));
    a.d = in.number(w[2]) * u.length;
    a.rho = in.number(w[3]) * u.density;
    for (int k = 0; k < 3; ++k) a.x[k] = in.number(w[4 + static_cast<std::size_t>(k)]) * u.length;
    if (w.size() == 10) {
      table.had_image_flags = true;
      for (int k = 0; k < 3; ++k)
        a.x[k] += static_cast<double>(in.integer(w[7 + static_cast<std::size_t>(k)])) *
                  (h.hi[k] - h.lo[k]) * u.length;
    }
    const char* axis = "xyz";
    for (std::size_t k = 0; k < 3; ++k) {
      if (!std::isfinite(a.x[k]))
        in.refuse("the position is not finite once unwrapped by its image flags");
      // farther away its image in the box keeps fewer than ~9 significant digits of the edge
      const double L = (h.hi[k] - h.lo[k]) * u.length;
      const double away = std::abs(a.x[k] - h.lo[k] * u.length) / L;
      if (away > max_box_lengths_away)
        in.refuse(std::string(1, axis[k]) + " = " + io::format_significant(a.x[k]) + " m is " +
                  io::format_significant(away) + " box lengths from the box (allowed: " +
                  io::format_significant(max_box_lengths_away) + ")");
    }
    if (a.type < 1 || a.type > h.types)
      in.refuse("atom type " + std::to_string(a.type) + " outside 1.." + std::to_string(h.types));
    if (!(a.d > 0.0)) in.refuse("diameter " + w[2] + " (point particles are not supported)");
    if (!(a.rho > 0.0)) in.refuse("density " + w[3] + " (must be > 0)");
    if (!table.by_id.emplace(a.id, table.atoms.size()).second)
      in.refuse("atom id " + w[0] + " appears twice");
    table.atoms.push_back(a);
  });
}

/// The Velocities section of atom_style sphere: id vx vy vz wx wy wz.
inline void read_velocities(DataLines& in, const DataHeader& h, UnitScale u, AtomTable& table) {
  if (!table.got_atoms) in.refuse("Velocities before Atoms");
  read_rows(in, static_cast<std::size_t>(h.atoms), "Velocities",
            [&](const std::vector<std::string>& w) {
              if (w.size() != 7)
                in.refuse(std::to_string(w.size()) +
                          " columns; sphere Velocities have 7 (id vx vy vz wx wy wz)");
              const auto it = table.by_id.find(in.integer(w[0]));
              if (it == table.by_id.end()) in.refuse("velocity of unknown atom id " + w[0]);
              Atom& a = table.atoms[it->second];
              for (std::size_t k = 0; k < 6; ++k)
                a.v[k] = in.number(w[1 + k]) * (k < 3 ? u.length : 1.0);
              a.has_v = true;
            });
  table.had_velocities = true;
}

/// Reads every section from the header's first one: Atoms, Velocities; Masses and pair
/// coefficients are skipped (sphere atoms carry density and diameter; the contact law is
/// gapstiff's material); anything else is refused.
inline AtomTable read_sections(DataLines& in, const DataHeader& h, UnitScale u) {
  AtomTable table;
  std::string kw_line = h.first_section;
  while (!kw_line.empty()) {
    const std::string kw = strip_comment(kw_line);
    const auto hash = kw_line.find('#');
    const std::string style = hash == std::string::npos ? "" : trim(kw_line.substr(hash + 1));
    if (kw == "Atoms") {
      read_atoms(in, h, style, u, table);
    } else if (kw == "Velocities") {
      read_velocities(in, h, u, table);
    } else if (kw != "Masses" && kw != "Pair Coeffs" && kw != "PairIJ Coeffs") {
      in.refuse("section '" + kw + "' is not read (atom_style sphere: Atoms, Velocities)");
    }
    // on to the next section keyword (for skipped sections: past their rows)
    std::string next, line, t;
    while (in.next_content(line, t)) {
      if (is_section_keyword(t)) {
        next = line;
        break;
      }
      if (kw == "Atoms" || kw == "Velocities")
        in.refuse("more " + kw + " lines than the " + std::to_string(h.atoms) +
                  " atoms the header announces");
    }
    kw_line = next;
  }
  if (!table.got_atoms) in.refuse_file("no Atoms section");
  return table;
}

/// The scene of the atoms: the cell of the box, each atom a sphere of its phase (by the type map,
/// or by size: diameter above the geometric mean of the smallest and largest = coarse) wrapped
/// into the cell, with its velocity when asked; the report filled.
inline Simulation build_scene(const DataHeader& h, const AtomTable& table, UnitScale u,
                              const Material& material, const ImportOptions& opt,
                              const DataLines& in, ImportReport& rep) {
  double dmin = std::numeric_limits<double>::infinity(), dmax = 0.0;
  for (const auto& a : table.atoms) {
    dmin = std::min(dmin, a.d);
    dmax = std::max(dmax, a.d);
  }
  const double dsplit = std::sqrt(dmin * dmax);
  const bool by_size = opt.type_map.empty();
  Simulation sim;
  sim.material = material;
  for (std::size_t k = 0; k < 3; ++k) sim.cell.length[k] = (h.hi[k] - h.lo[k]) * u.length;
  const double skin = opt.skin > 0 ? opt.skin : 0.15 * dmin;
  refuse_oversized_grid(sim.cell.length, 0.5 * dmin, skin, table.atoms.size(), in.source());
  for (const auto& a : table.atoms) {
    Phase ph = Phase::fine;
    if (by_size) {
      ph = (dmax > dmin * (1 + 1e-9) && a.d > dsplit) ? Phase::coarse : Phase::fine;
    } else {
      const auto it = opt.type_map.find(a.type);
      if (it == opt.type_map.end())
        in.refuse_file("atom type " + std::to_string(a.type) + " is not in the type map");
      ph = it->second;
    }
    double x[3];
    for (std::size_t k = 0; k < 3; ++k) {
      const double L = sim.cell.length[k];
      x[k] = wrapped(a.x[k] - h.lo[k] * u.length, L);
    }
    const auto id = add_sphere(sim.bodies, sim.spheres, ph, x[0], x[1], x[2], 0.5 * a.d, a.rho);
    if (opt.read_velocities && a.has_v) {
      sim.bodies.vx[id] = a.v[0];
      sim.bodies.vy[id] = a.v[1];
      sim.bodies.vz[id] = a.v[2];
      sim.bodies.wx[id] = a.v[3];
      sim.bodies.wy[id] = a.v[4];
      sim.bodies.wz[id] = a.v[5];
    }
    (ph == Phase::coarse ? rep.coarse : rep.fines) += 1;
  }
  rep.atoms = table.atoms.size();
  rep.types = static_cast<std::size_t>(h.types);
  rep.had_velocities = table.had_velocities;
  rep.had_image_flags = table.had_image_flags;
  rep.notes.emplace_back(
      "contacts rebuilt from overlaps: a data file carries no tangential history, "
      "so every tangential force starts at zero");
  sim.neighbors.skin = skin;
  sim.invalidate();
  return sim;
}

}  // namespace detail

/// Refuses a LAMMPS `boundary` command (or its three style words) that is not fully periodic;
/// `source` and `line` name where it stands in messages.
inline void check_boundary_command(const std::string& line, const std::string& source = "boundary",
                                   std::size_t line_number = 0) {
  auto w = detail::split(detail::strip_comment(line));
  if (!w.empty() && w[0] == "boundary") w.erase(w.begin());
  if (w.size() != 3)
    throw input_error(source, line_number, 0, "boundary needs three styles, got '" + line + "'");
  for (std::size_t k = 0; k < 3; ++k)
    if (w[k] != "p")
      throw input_error(source, line_number, 0,
                        std::string("boundary '") + detail::trim(line) + "': axis " + "xyz"[k] +
                            " is '" + w[k] +
                            "'; gapstiff's cell is periodic on all axes (boundary p p p)");
}

/// Finds the `boundary` command of a LAMMPS input script and checks it (absent: LAMMPS's default,
/// p p p). Returns true when a boundary command was found.
inline bool check_input_script_boundary(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw input_error(path, "cannot open the input script");
  std::string line;
  bool found = false;
  std::size_t n = 0;
  while (std::getline(f, line)) {
    ++n;
    const auto w = detail::split(detail::strip_comment(line));
    if (!w.empty() && w[0] == "boundary") {
      check_boundary_command(line, path, n);
      found = true;
    }
  }
  return found;
}

/// "1:fine,2:coarse": LAMMPS types to phases (for ImportOptions::type_map); a malformed entry is
/// refused (input_error naming `source`).
inline std::map<int, Phase> parse_type_map(const std::string& text,
                                           const std::string& source = "type map") {
  std::map<int, Phase> m;
  std::size_t at = 0;
  while (at < text.size()) {
    const auto comma = text.find(',', at);
    const std::string item =
        text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw input_error(source, "entry '" + item + "' (want type:fine|coarse)");
    std::size_t used = 0;
    int type = 0;
    try {
      type = std::stoi(item.substr(0, colon), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != colon)
      throw input_error(source, "'" + item.substr(0, colon) + "' is not an integer");
    const std::string ph = item.substr(colon + 1);
    if (ph == "fine" || ph == "fines")
      m[type] = Phase::fine;
    else if (ph == "coarse")
      m[type] = Phase::coarse;
    else
      throw input_error(source, "phase '" + ph + "' (fine|coarse)");
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return m;
}

/// Parses a data file held in memory (`name` is used in messages) into a Simulation whose material
/// is `material` (its density is unused: each atom brings its own): the header, then the
/// sections, then the scene.
inline Simulation parse_data(const std::string& text, const std::string& name,
                             const Material& material, const ImportOptions& opt = {},
                             ImportReport* report = nullptr) {
  detail::UnitScale u;
  if (opt.units == "cgs") {
    u.length = 1e-2;
    u.density = 1e3;
  } else if (opt.units != "si") {
    throw input_error(name, "units '" + opt.units + "' (allowed: si or cgs)");
  }
  detail::DataLines in(text, name);
  const detail::DataHeader header = detail::read_header(in);
  detail::check_header(header, in);
  const detail::AtomTable table = detail::read_sections(in, header, u);
  ImportReport rep;
  rep.title = header.title;
  Simulation sim = detail::build_scene(header, table, u, material, opt, in, rep);
  if (report) *report = rep;
  return sim;
}

/// Reads a data file (plain or gzip) from disk. See parse_data.
inline Simulation read_data(const std::string& path, const Material& material,
                            const ImportOptions& opt = {}, ImportReport* report = nullptr) {
  return parse_data(detail::slurp(path, opt.max_bytes), path, material, opt, report);
}

/// Density of body i as written to a data file: the shortest decimal rho (6 to 17 significant
/// digits) whose mass rho * volume gives back the body's 1/m exactly as add_sphere computes it, so
/// that export -> import -> export is exact (densities and masses bit for bit).
inline double body_density(const Simulation& sim, std::size_t i) {
  const double vol = sim.bodies.volume[i], im = sim.bodies.inv_mass[i];
  const double raw = 1.0 / (im * vol);
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream os;
    os << std::setprecision(digits) << raw;
    const double r = std::stod(os.str());
    const double m = r * vol;
    if (1.0 / m == im) return r;
  }
  return raw;
}

/// Writes an atom_style sphere data file (SI, positions wrapped into [0, L), 17 significant
/// digits). Types: 1 = fines, 2 = coarse. Refuses clumps.
inline std::string data_text(const Simulation& sim, const std::string& title = "gapstiff scene") {
  if (sim.bodies.clumps)
    throw input_error("lammps::data_text",
                      "clumps (rigid bodies) are refused: this exporter writes atom_style sphere "
                      "scenes only (no fix rigid/small molecules)");
  const auto& B = sim.bodies;
  std::ostringstream os;
  os << std::setprecision(17);
  os << "LAMMPS data file: " << title << " (gapstiff, units si, atom_style sphere)\n\n";
  os << B.size() << " atoms\n2 atom types\n\n";
  os << "0 " << sim.cell.length[0] << " xlo xhi\n";
  os << "0 " << sim.cell.length[1] << " ylo yhi\n";
  os << "0 " << sim.cell.length[2] << " zlo zhi\n\n";
  os << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < B.size(); ++i) {
    const double p[3] = {B.x[i], B.y[i], B.z[i]};
    os << (i + 1) << ' ' << (B.phase[i] == Phase::coarse ? 2 : 1) << ' '
       << 2.0 * sim.spheres.radius[B.sphere_begin[i]] << ' ' << body_density(sim, i);
    for (std::size_t k = 0; k < 3; ++k) {
      const double L = sim.cell.length[k];
      os << ' ' << wrapped(p[k], L);
    }
    os << " 0 0 0\n";
  }
  os << "\nVelocities\n\n";
  for (std::size_t i = 0; i < B.size(); ++i)
    os << (i + 1) << ' ' << B.vx[i] << ' ' << B.vy[i] << ' ' << B.vz[i] << ' ' << B.wx[i] << ' '
       << B.wy[i] << ' ' << B.wz[i] << '\n';
  return os.str();
}

struct ExportOptions {
  std::string data_file;        ///< name the script reads (default: <stem>.data, relative)
  double damping_gamma = -1.0;  ///< fix viscous gamma, kg/s; < 0: see input_script
  /// damped steps on the fixed box before the probe: LAMMPS starts without the tangential forces
  /// (a data file has no contact history), so the scene is re-equilibrated first
  std::uint64_t relax_steps = 10000;
  std::string relaxed_data_file;     ///< if set, the script writes the relaxed scene there
  bool probe = true;                 ///< append the small-strain stiffness probe
  double probe_strain = 1e-5;        ///< strain (compression) of each of the three probes
  std::uint64_t probe_steps = 4000;  ///< steps of each strain ramp (undamped)
  std::uint64_t hold_steps = 10000;  ///< damped steps at the final strain before measuring
  double dt = -1.0;                  ///< time step, s; < 0: the Simulation's
};

namespace detail {

/// Everything the script needs before a run: units, box and atoms, Eq. (6), integrator, virial.
inline std::string script_setup(const Simulation& sim, const ExportOptions& o, double dt) {
  const double M = sim.material.shear_modulus, nu = sim.material.poisson;
  const double E = 2.0 * M * (1.0 + nu);
  std::ostringstream os;
  os << std::setprecision(17);
  os << "units si\natom_style sphere\ndimension 3\nboundary p p p\n"
     << "comm_modify vel yes\nnewton off\n"
     << "read_data " << o.data_file << "\n"
     << "# E = 2 M (1 + nu), M = " << M
     << " Pa; eta_n = 0; tangential mindlin k_t = NULL (from E, nu)\n"
     << "pair_style granular\n"
     << "pair_coeff * * hertz/material " << E << " 0.0 " << nu
     << " tangential mindlin/force NULL 0.0 " << sim.material.friction << " damping viscoelastic\n"
     << "neighbor " << sim.neighbors.skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "timestep " << dt << "\n"
     << "fix integrate all nve/sphere\n"
     << "compute pvir all pressure NULL virial\n"
     << "thermo_style custom step atoms c_pvir c_pvir[1] c_pvir[2] c_pvir[3] lx ly lz\n"
     << "thermo_modify format float %.17g norm no\n";
  return os.str();
}

}  // namespace detail

/// The input script: Eq. (6) with pair_style granular, the periodic cell, the mean stress after
/// `run 0` (virial only, no kinetic part), then optionally a relaxation and the stiffness probe.
/// Damping (quasi-static choice, stated): contacts are undamped (eta_n = 0, x_gamma_t = 0, as
/// gapstiff's), and the bodies get a background viscous force -gamma v (`fix viscous`) with
/// gamma = 0.7 * 2 m_min / (10 dt) by default; this is not gapstiff's local non-viscous damping,
/// so trajectories differ while equilibrium states do not.
///
/// Before the probe the scene relaxes on the fixed box for relax_steps (LAMMPS starts without
/// the tangential forces, which a data file cannot carry) and is optionally written out
/// (relaxed_data_file) so that a static probe can be run on exactly that state.
///
/// The probe measures the normal 3x3 block of the stiffness tensor, one column per axis, in turn:
/// compress that axis by probe_strain, the other box lengths fixed, in probe_steps undamped steps
/// (`fix deform ... remap v` plus the affine velocity profile: LAMMPS's granular history
/// integrates relative velocities, so the springs see the affine motion only this way; `remap x`
/// would move atoms without them seeing it and halve G), then stop the box, zero the velocities
/// and relax with the background damping for hold_steps; the stress change over the measured
/// strain is the column. Each column starts from the same relaxed state (`clear`, the data file
/// read again and the same relaxation: LAMMPS repeats it bit for bit on the same processor
/// count; carrying on from the previous column's strained state instead measured the later
/// columns' diagonal terms 2-4 % stiffer, a cause not pinned down). The triaxial G with z axial
/// (lateral stresses held, as gapstiff's static probe, static_detail::triaxial_G) follows from
/// the block and is printed as GAPSTIFF_PROBE <G>; each column as
/// GAPSTIFF_COLUMN <axis> <strain> <C_x> <C_y> <C_z> (Pa, compression positive).
inline std::string input_script(const Simulation& sim, const ExportOptions& o) {
  const double dt = o.dt > 0 ? o.dt : sim.dt;
  if (!(dt > 0)) throw input_error("lammps::input_script", "no time step (set ExportOptions::dt)");
  const double mmin = sim.min_mass();
  const double gamma = o.damping_gamma >= 0 ? o.damping_gamma : 0.7 * 2.0 * mmin / (10.0 * dt);
  const std::string setup = detail::script_setup(sim, o, dt);
  std::ostringstream os;
  os << std::setprecision(17);
  os << "# gapstiff scene for LAMMPS (pair_style granular reproduces Eq. (6) of the paper "
        "exactly)\n"
     << "# run: mpirun -np <n> lmp -in <this file>\n"
     << setup << "variable p equal c_pvir\n"
     << "variable sxx equal c_pvir[1]\nvariable syy equal c_pvir[2]\nvariable szz equal c_pvir[3]\n"
     << "run 0\n"
     << "print \"GAPSTIFF_P0 ${p} ${sxx} ${syy} ${szz}\"\n";
  os << "# quasi-static damping: background viscous force -gamma v (see gapstiff lammps_io.hpp)\n"
     << "fix damp all viscous " << gamma << "\n";
  if (o.relax_steps > 0)
    os << "# re-equilibrate on the fixed box (the data file carries no tangential history)\n"
       << "run " << o.relax_steps << "\n";
  if (!o.relaxed_data_file.empty()) os << "write_data " << o.relaxed_data_file << "\n";
  if (!o.probe) return os.str();
  if (!(o.probe_strain > 0) || o.probe_steps == 0)
    throw input_error("lammps::input_script",
                      "probe_strain must be > 0 and probe_steps >= 1 (got " +
                          std::to_string(o.probe_strain) + ", " + std::to_string(o.probe_steps) +
                          ")");
  const double rate = o.probe_strain / (static_cast<double>(o.probe_steps) * dt);
  const std::uint64_t thermo_every = std::max<std::uint64_t>(1, (o.probe_steps + o.hold_steps) / 4);
  const char axes[3] = {'x', 'y', 'z'};
  for (char a : axes) {
    os << "\n# ---- probe column " << a << ": compress " << a << " by " << o.probe_strain
       << ", the other box lengths fixed\n";
    if (a != 'x') {
      // start again from the same state: the same commands on the same data give it bit for bit
      os << "clear\n" << setup << "fix damp all viscous " << gamma << "\n";
      if (o.relax_steps > 0) os << "run " << o.relax_steps << "\n";
    }
    os << "run 0\n"
       << "variable s0x equal $(c_pvir[1])\nvariable s0y equal $(c_pvir[2])\n"
       << "variable s0z equal $(c_pvir[3])\nvariable l0 equal $(l" << a << ")\n"
       << "unfix damp\n"
       << "velocity all ramp v" << a << " $(" << rate << "*v_l0*0.5) $(" << -rate << "*v_l0*0.5) "
       << a << " $(" << a << "lo) $(" << a << "hi) sum yes units box\n"
       << "fix probe all deform 1 " << a << " trate " << -rate << " remap v\n"
       << "thermo " << thermo_every << "\n"
       << "run " << o.probe_steps << "\n"
       << "unfix probe\n"
       << "velocity all set 0.0 0.0 0.0 units box\n"
       << "fix damp all viscous " << gamma << "\n"
       << "run " << o.hold_steps << "\n"
       << "variable eps_" << a << " equal $(-ln(l" << a << "/v_l0))\n";
    for (char s : axes)
      os << "variable C" << s << a << " equal $((c_pvir[" << (s - 'x' + 1) << "]-v_s0" << s
         << ")/v_eps_" << a << ")\n";
    os << "print \"GAPSTIFF_COLUMN " << a << " ${eps_" << a << "} ${Cx" << a << "} ${Cy" << a
       << "} ${Cz" << a << "}\"\n";
  }
  // z axial, lateral stresses held: el = lateral strains per unit axial strain from
  // [Cxx Cxy; Cyx Cyy] el = -[Cxz; Cyz]; q = Czx el_x + Czy el_y + Czz (the lateral stress
  // changes vanish); eps_s = 2/3 (1 - (el_x + el_y) / 2); G = q / (3 eps_s).
  os << "\n# triaxial G (z axial, x and y stresses held), from the 3x3 block\n"
     << "variable det equal $(v_Cxx*v_Cyy-v_Cxy*v_Cyx)\n"
     << "variable elx equal $((-v_Cxz*v_Cyy+v_Cxy*v_Cyz)/v_det)\n"
     << "variable ely equal $((-v_Cxx*v_Cyz+v_Cyx*v_Cxz)/v_det)\n"
     << "variable qt equal $(v_Czx*v_elx+v_Czy*v_ely+v_Czz)\n"
     << "variable G equal $(v_qt/(3*2/3*(1-0.5*(v_elx+v_ely))))\n"
     << "print \"GAPSTIFF_PROBE ${G}\"\n";
  return os.str();
}

/// Writes <stem>.data and <stem>.in, both or neither (io/output_set.hpp). The script reads the data file by its base name,
/// so `cd <dir> && mpirun lmp -in <stem>.in` works.
inline void export_scene(const Simulation& sim, const std::string& stem, ExportOptions o = {}) {
  const std::string data = stem + ".data";
  if (o.data_file.empty()) {
    const auto slash = data.find_last_of('/');
    o.data_file = slash == std::string::npos ? data : data.substr(slash + 1);
  }
  gapstiff::io::OutputSet files;
  files.add(data, data_text(sim));
  files.add(stem + ".in", input_script(sim, o));
  files.commit();  // both files or neither
}

}  // namespace gapstiff::dem::lammps
