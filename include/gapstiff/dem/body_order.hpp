/// @file
/// Renumbering the bodies of a scene without clumps, as LAMMPS sorts its atoms: body (and
/// sphere) order[k] becomes number k. The neighbour list renumbers along its Morton curve at a
/// build where asked (NeighborList::renumber_bodies), so that the bodies next to each other in
/// memory are next to each other in space and the threads of a step share little memory.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "gapstiff/dem/particles.hpp"

namespace gapstiff::dem {

/// Whether sphere i is body i for every i (a scene without clumps, numbered as add_sphere does).
inline bool spheres_are_bodies(const Bodies& B, const Spheres& S) noexcept {
  if (B.clumps || S.size() != B.size()) return false;
  for (std::size_t i = 0; i < S.size(); ++i)
    if (S.body[i] != i || B.sphere_begin[i] != i || B.sphere_count[i] != 1) return false;
  return true;
}

/// v[k] becomes v[order[k]] for every k, through `scratch` (an array not of order's size, as the
/// clump arrays of a sphere scene, is left as it is).
inline void permute(std::vector<double>& v, const std::vector<std::uint32_t>& order,
                    std::vector<double>& scratch) {
  const std::size_t n = order.size();
  if (v.size() != n) return;
  scratch.resize(n);
  for (std::size_t k = 0; k < n; ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}

/// Renumbers a scene where spheres_are_bodies holds: body order[k] becomes k, every per-body and
/// per-sphere array following. `Pair` (Contact) keeps its state with its spheres renamed; where
/// the renaming swaps them (a < b is kept), its shift, normal and tangential force change sign:
/// the same contact seen from the other sphere.
template <class Pair>
void renumber_spheres(Bodies& B, Spheres& S, std::vector<Pair>& pairs,
                      const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  std::vector<double> moved;
  for (auto* v : Bodies::double_arrays_of(B)) permute(*v, order, moved);
  permute(S.radius, order, moved);
  std::vector<Phase> phase(n);
  for (std::size_t k = 0; k < n; ++k) phase[k] = B.phase[order[k]];
  B.phase.swap(phase);
  std::vector<std::uint32_t> number(n);  // old -> new
  for (std::size_t k = 0; k < n; ++k) number[order[k]] = static_cast<std::uint32_t>(k);
  for (Pair& c : pairs) {
    std::uint32_t a = number[c.a], b = number[c.b];
    if (a > b) {
      std::swap(a, b);
      for (std::size_t q = 0; q < 3; ++q) {
        c.shift[q] = static_cast<std::int8_t>(-c.shift[q]);
        c.n[q] = -c.n[q];
        c.ft[q] = -c.ft[q];
      }
    }
    c.a = a;
    c.b = b;
  }
}

}  // namespace gapstiff::dem
