/// @file
/// Checkpoint and resume: a Simulation saved to a binary file (written atomically) and loaded back
/// bit for bit: cell, bodies, spheres, contact list with its state, servo, step count, time step.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/atomic_file.hpp"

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
inline constexpr std::uint64_t checkpoint_magic = 0x676170646d310001ULL;  // "gapdm1" v1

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

/// Saves the simulation to `path` atomically.
inline void save_checkpoint(const Simulation& sim, const std::string& path) {
  detail::Writer w;
  w.pod(detail::checkpoint_magic);
  detail::visit(w, sim);
  io::write_file_atomically(path, w.buf);
}

/// Whether the file at `path` starts like a checkpoint of save_checkpoint (false when it cannot
/// be read).
inline bool is_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::uint64_t magic = 0;
  f.read(reinterpret_cast<char*>(&magic), sizeof magic);
  return f && magic == detail::checkpoint_magic;
}

/// Loads a simulation saved by save_checkpoint; the neighbour list is rebuilt at the next step
/// (the contact state is carried over by pair). A file that cannot be read or is not a whole
/// checkpoint: gapstiff::input_error naming it.
inline Simulation load_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, "cannot open the checkpoint");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string buf = ss.str();
  detail::Reader r{buf, path};
  std::uint64_t magic = 0;
  r.pod(magic);
  if (magic != detail::checkpoint_magic) throw input_error(path, "not a gapstiff DEM checkpoint");
  Simulation sim;
  detail::visit(r, sim);
  sim.neighbors.dirty = true;
  return sim;
}

}  // namespace gapstiff::dem
