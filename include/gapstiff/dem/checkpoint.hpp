/// @file
/// Checkpoint and resume: a Simulation saved to a binary file (written atomically) and loaded back
/// bit for bit: cell, bodies, spheres, contact list with its state, servo, step count, time step.
///
/// Format (version 2): 8 bytes of magic ("gapdm1" and the version, 2), the fields in visit()'s
/// order (vectors as a 64-bit count and their elements), and a 64-bit FNV-1a checksum of every
/// byte before it. A file is refused by name (gapstiff::input_error) before it is used when its
/// magic, version or checksum is wrong, when a count passes the file's length, when the arrays of
/// the bodies or spheres disagree in length, when an index (a sphere's body, a body's spheres, a
/// contact's spheres) is out of range, when a flag or phase is not one of its values, when a value
/// is not finite or not physical (a cell edge, a radius, a volume <= 0; the material), or when the
/// cell's neighbour grid would pass its bound (scene_bounds.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "gapstiff/dem/scene_bounds.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/atomic_file.hpp"
#include "gapstiff/io/read_file.hpp"

namespace gapstiff::dem {

namespace detail {
struct Writer {
  std::string buf;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) buf.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
};
struct Reader {
  const std::string& buf;
  const std::string& source;
  std::size_t at = 0;
  void need(std::size_t n) {
    if (n > buf.size() || at > buf.size() - n)
      throw input_error(
          source, "truncated gapstiff DEM checkpoint (" + std::to_string(buf.size()) + " bytes)");
  }
  template <class T>
  void pod(T& v) {
    need(sizeof(T));
    std::memcpy(&v, buf.data() + at, sizeof(T));
    at += sizeof(T);
  }
  /// A flag: one byte, 0 or 1 (any other byte would not be a bool).
  void pod(bool& v) {
    std::uint8_t byte = 0;
    pod(byte);
    if (byte > 1) {
      throw input_error(source, "checkpoint flag at byte " + std::to_string(at - 1) + " is " +
                                    std::to_string(byte) + " (allowed: 0 or 1)");
    }
    v = byte == 1;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > buf.size() / sizeof(T)) need(buf.size() + 1);
    need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), buf.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};
/// "gapdm1" in the upper six bytes, the format's version in the lower two.
inline constexpr std::uint64_t checkpoint_magic_family = 0x676170646d310000ULL;
inline constexpr std::uint64_t checkpoint_version = 2;
inline constexpr std::uint64_t checkpoint_magic = checkpoint_magic_family | checkpoint_version;

/// FNV-1a, 64 bits, of `n` bytes.
inline std::uint64_t fnv1a(const char* data, std::size_t n) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

template <class IO, class Sim>
void visit(IO& io, Sim& s) {
  io.pod(s.cell.length);
  io.pod(s.cell.strain_rate);
  io.pod(s.cell.log_strain);
  auto& B = s.bodies;
  for (auto* v : Bodies::double_arrays_of(B)) io.vec(*v);
  io.vec(B.phase);
  io.vec(B.sphere_begin);
  io.vec(B.sphere_count);
  io.pod(B.clumps);
  auto& S = s.spheres;
  io.vec(S.radius);
  io.vec(S.body);
  for (auto* v : {&S.lx, &S.ly, &S.lz, &S.ox, &S.oy, &S.oz}) io.vec(*v);
  io.pod(s.material);
  io.pod(s.servo);
  io.pod(s.dt);
  io.pod(s.local_damping);
  io.pod(s.step_count);
  io.pod(s.time);
  io.pod(s.stress);
  io.pod(s.axis_stiffness);
  io.pod(s.neighbors.skin);
  io.vec(s.neighbors.pairs);
}
}  // namespace detail

/// The bytes of a checkpoint of `sim` (format above).
inline std::string checkpoint_bytes(const Simulation& sim) {
  detail::Writer w;
  w.pod(detail::checkpoint_magic);
  detail::visit(w, sim);
  w.pod(detail::fnv1a(w.buf.data(), w.buf.size()));
  return std::move(w.buf);
}

/// Saves the simulation to `path` atomically.
inline void save_checkpoint(const Simulation& sim, const std::string& path) {
  io::write_file_atomically(path, checkpoint_bytes(sim));
}

/// Whether the file at `path` starts like a gapstiff checkpoint of any version (false when it
/// cannot be read); load_checkpoint refuses a version it does not read by name.
inline bool is_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::uint64_t magic = 0;
  f.read(reinterpret_cast<char*>(&magic), sizeof magic);
  return f && (magic & ~std::uint64_t{0xffff}) == detail::checkpoint_magic_family;
}

namespace detail {

/// Refuses a loaded simulation whose arrays, indices or values are not a scene (file comment).
inline void check_loaded(const Simulation& s, const std::string& source) {
  const auto refuse = [&](const std::string& reason) {
    throw input_error(source, "checkpoint: " + reason);
  };
  const auto finite = [&](double v, const char* what) {
    if (!std::isfinite(v)) refuse(std::string(what) + " is not finite");
  };
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(std::isfinite(s.cell.length[k]) && s.cell.length[k] > 0)) {
      refuse("cell edge " + std::to_string(k) + " is " + io::format_significant(s.cell.length[k]) +
             " m (allowed: finite and > 0)");
    }
    finite(s.cell.strain_rate[k], "a cell strain rate");
    finite(s.cell.log_strain[k], "a cell strain");
  }
  const Bodies& B = s.bodies;
  const Spheres& S = s.spheres;
  const std::size_t n = B.x.size(), ns = S.radius.size();
  if (n == 0) refuse("no bodies");
  if (ns >= std::numeric_limits<std::uint32_t>::max()) refuse("too many spheres");
  std::size_t k = 0;
  for (const auto* v : Bodies::double_arrays_of(B)) {
    const bool clump_only = k >= 18;  // qw qx qy qz inv_inertia_principal: clump scenes only
    const std::size_t want = !clump_only ? n : (!B.clumps ? 0 : (k == 22 ? 3 * n : n));
    if (v->size() != want) {
      refuse("body array " + std::to_string(k) + " has " + std::to_string(v->size()) +
             " entries for " + std::to_string(n) + " bodies");
    }
    for (const double x : *v) finite(x, "a body value");
    ++k;
  }
  if (B.phase.size() != n || B.sphere_begin.size() != n || B.sphere_count.size() != n) {
    refuse("the bodies' phases or sphere ranges disagree with their count (" + std::to_string(n) +
           ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto ph = static_cast<std::uint8_t>(B.phase[i]);
    if (ph > 1) refuse("body " + std::to_string(i) + " has phase " + std::to_string(ph));
    if (!(B.volume[i] > 0)) refuse("body " + std::to_string(i) + " has a volume <= 0");
    if (std::uint64_t{B.sphere_begin[i]} + B.sphere_count[i] > ns || B.sphere_count[i] == 0) {
      refuse("body " + std::to_string(i) + "'s spheres " + std::to_string(B.sphere_begin[i]) +
             " + " + std::to_string(B.sphere_count[i]) + " pass the " + std::to_string(ns) +
             " spheres");
    }
  }
  if (S.body.size() != ns) refuse("the spheres' bodies disagree with their count");
  const std::size_t offsets = B.clumps ? ns : 0;
  for (const auto* v : {&S.lx, &S.ly, &S.lz, &S.ox, &S.oy, &S.oz}) {
    if (v->size() != offsets) refuse("the spheres' offsets disagree with their count");
    for (const double x : *v) finite(x, "a sphere offset");
  }
  if (!B.clumps && ns != n) refuse("a scene without clumps has one sphere per body");
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < ns; ++j) {
    if (S.body[j] >= n) {
      refuse("sphere " + std::to_string(j) + " belongs to body " + std::to_string(S.body[j]) +
             " of " + std::to_string(n));
    }
    if (!(std::isfinite(S.radius[j]) && S.radius[j] > 0)) {
      refuse("sphere " + std::to_string(j) + " has radius " + io::format_significant(S.radius[j]) +
             " (allowed: finite and > 0)");
    }
    r_min = std::min(r_min, S.radius[j]);
  }
  try {
    s.material.validate();
  } catch (const input_error& e) {
    refuse("material: " + e.reason());
  }
  for (const AxisMode m : s.servo.mode) {
    if (m != AxisMode::strain_rate && m != AxisMode::stress) refuse("a servo axis mode is unknown");
  }
  for (std::size_t a = 0; a < 3; ++a) {
    finite(s.servo.target_stress[a], "a servo stress");
    finite(s.servo.strain_rate[a], "a servo strain rate");
  }
  finite(s.servo.gain, "the servo gain");
  finite(s.servo.max_strain_per_step, "the servo step");
  if (!(std::isfinite(s.dt) && s.dt >= 0)) refuse("the time step is not finite and >= 0");
  finite(s.local_damping, "the damping");
  finite(s.time, "the time");
  for (const double x : s.stress) finite(x, "a stress");
  for (const double x : s.axis_stiffness) finite(x, "an axis stiffness");
  if (!(std::isfinite(s.neighbors.skin) && s.neighbors.skin >= 0)) {
    refuse("the neighbour skin is not finite and >= 0");
  }
  for (const Contact& c : s.neighbors.pairs) {
    if (c.a >= c.b || c.b >= ns) {
      refuse("a contact joins spheres " + std::to_string(c.a) + " and " + std::to_string(c.b) +
             " of " + std::to_string(ns));
    }
    finite(c.delta, "a contact overlap");
    finite(c.fn, "a contact force");
    for (std::size_t a = 0; a < 3; ++a) {
      finite(c.n[a], "a contact normal");
      finite(c.ft[a], "a contact force");
    }
  }
  refuse_oversized_grid(s.cell.length, r_min, s.neighbors.skin, n, source);
}

}  // namespace detail

/// A simulation from the bytes of a checkpoint (`source` names them in refusals); every check of
/// the file comment made before it is returned.
inline Simulation read_checkpoint(const std::string& buf, const std::string& source) {
  detail::Reader r{buf, source};
  std::uint64_t magic = 0;
  r.pod(magic);
  if ((magic & ~std::uint64_t{0xffff}) != detail::checkpoint_magic_family) {
    throw input_error(source, "not a gapstiff DEM checkpoint");
  }
  const std::uint64_t version = magic & 0xffff;
  if (version != detail::checkpoint_version) {
    throw input_error(source, "gapstiff DEM checkpoint version " + std::to_string(version) +
                                  "; this gapstiff reads version " +
                                  std::to_string(detail::checkpoint_version) +
                                  " only (make the checkpoint again)");
  }
  if (buf.size() < 2 * sizeof(std::uint64_t)) r.need(buf.size() + 1);
  const std::size_t body = buf.size() - sizeof(std::uint64_t);
  std::uint64_t stored = 0;
  std::memcpy(&stored, buf.data() + body, sizeof stored);
  if (stored != detail::fnv1a(buf.data(), body)) {
    throw input_error(source, "checkpoint checksum mismatch (a damaged or truncated file)");
  }
  const std::string fields = buf.substr(0, body);
  detail::Reader fr{fields, source};
  fr.pod(magic);
  Simulation sim;
  detail::visit(fr, sim);
  if (fr.at != fields.size()) {
    throw input_error(source, "checkpoint has " + std::to_string(fields.size() - fr.at) +
                                  " bytes past its fields");
  }
  detail::check_loaded(sim, source);
  sim.neighbors.dirty = true;
  return sim;
}

/// Loads a simulation saved by save_checkpoint; the neighbour list is rebuilt at the next step
/// (the contact state is carried over by pair). A file that cannot be read or is not a whole,
/// sound checkpoint of this version: gapstiff::input_error naming it.
inline Simulation load_checkpoint(const std::string& path) {
  return read_checkpoint(io::read_file(path), path);
}

}  // namespace gapstiff::dem
