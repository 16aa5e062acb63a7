/// @file
/// The bounds a scene read from a file must keep before any memory is given to it: the cells of
/// the neighbour grid (neighbors.hpp bins the spheres into cells of at least 2 r + skin, at most
/// 1024 per axis: a box far larger than its packing would ask for up to 2^30 cells, 4 GiB).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::dem {

/// Neighbour-grid cells allowed per body (a dense packing needs fewer than one), and at least
/// this many in all.
inline constexpr double max_grid_cells_per_body = 64.0;
inline constexpr double min_grid_cell_allowance = double(1 << 22);

/// An upper bound of the neighbour grid's cells for a box `length` whose smallest sphere has
/// radius `r_min`, with the Verlet `skin`: cells of 2 r_min + skin, at most 1024 per axis.
inline double grid_cells_bound(const std::array<double, 3>& length, double r_min, double skin) {
  const double edge = 2.0 * r_min + std::max(skin, 0.0);
  double cells = 1.0;
  for (const double L : length) cells *= std::clamp(std::floor(L / edge), 1.0, 1024.0);
  return cells;
}

/// Refuses (input_error naming `source`) a box whose neighbour grid would have more than
/// max_grid_cells_per_body cells per body (and more than min_grid_cell_allowance in all).
inline void refuse_oversized_grid(const std::array<double, 3>& length, double r_min, double skin,
                                  std::size_t bodies, const std::string& source) {
  const double cells = grid_cells_bound(length, r_min, skin);
  const double allowed =
      std::max(min_grid_cell_allowance, max_grid_cells_per_body * static_cast<double>(bodies));
  if (cells <= allowed) return;
  using io::format_significant;
  throw input_error(
      source, "the box (" + format_significant(length[0]) + " x " + format_significant(length[1]) +
                  " x " + format_significant(length[2]) + " m) holds " +
                  format_significant(cells, 4) + " neighbour-grid cells of " +
                  format_significant(2.0 * r_min + skin, 4) + " m for " + std::to_string(bodies) +
                  " bodies (" + format_significant(cells * 4.0 / (1 << 30), 3) + " GiB); at most " +
                  format_significant(allowed, 4) +
                  " are allowed: is the box far larger than the packing?");
}

}  // namespace gapstiff::dem
