/// @file
/// Verlet neighbour list of sphere pairs built from a cell list on the periodic cell. Each pair
/// (a < b, spheres of different bodies) keeps its contact history (the tangential force and the
/// sliding flag) from one rebuild to the next; overlap, normal force and normal are functions of
/// the positions and are recomputed by the next force update (Simulation::compute_forces), so
/// after a force update the list is also the contact table a static probe reads. Memory: the
/// list is rebuilt in place; only the pairs with a tangential history are set aside during a
/// rebuild (40 bytes each, about a third of the pairs), not a second copy of the list.
///
/// Spheres are "small" (radius <= 2 x the median: they fill the cell grid, 27-cell stencil) or
/// "large" (coarse aggregates: searched with a wider stencil against the small ones, brute force
/// among themselves), so a few 6 mm spheres do not force 6 mm cells on 1.5 mm fines.
/// Bodies are wrapped into the cell only at rebuilds; between rebuilds each pair's integer image
/// shift stays valid.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/particles.hpp"

namespace gapstiff::dem {

/// One sphere pair of the neighbour list, and its contact state when touching (delta > 0).
struct Contact {
  std::uint32_t a = 0, b = 0;        ///< sphere indices, a < b
  std::int8_t shift[3] = {0, 0, 0};  ///< b is seen at x_b + shift * L from a
  std::uint8_t sliding = 0;          ///< 1 if the Coulomb cap was active at the last force update
  double delta = -1.0;               ///< overlap r_a + r_b - |d| (<= 0: apart)
  double fn = 0.0;                   ///< normal force magnitude (repulsive)
  double n[3] = {0, 0, 0};           ///< unit normal from a to b
  double ft[3] = {0, 0, 0};          ///< tangential force on a (on b: -ft)

  [[nodiscard]] std::uint64_t key() const noexcept {
    return (static_cast<std::uint64_t>(a) << 32) | b;
  }
};

/// World position of sphere s (body centre + world offset).
inline std::array<double, 3> sphere_position(const Bodies& B, const Spheres& S, std::uint32_t s) {
  const std::uint32_t i = S.body[s];
  if (!B.clumps) return {B.x[i], B.y[i], B.z[i]};
  return {B.x[i] + S.ox[s], B.y[i] + S.oy[s], B.z[i] + S.oz[s]};
}

class NeighborList {
 public:
  double skin = 0.0;                        ///< Verlet skin, m
  std::vector<Contact> pairs;               ///< sorted by (a, b)
  std::vector<std::uint32_t> body_offset;   ///< CSR: entries of body i in [off[i], off[i+1])
  std::vector<std::uint32_t> body_entries;  ///< 2 * pair + side (0: body of a, 1: body of b)
  std::uint64_t builds = 0;
  bool dirty = false;  ///< set to force a rebuild at the next step (radii changed)

  /// Bytes held by the list, its CSR index and its build scratch (vector capacities).
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return b(pairs) + b(body_offset) + b(body_entries) + b(px_) + b(py_) + b(pz_) + b(rx_) +
           b(ry_) + b(rz_) + b(tmp_r_) + b(head_) + b(next_) + b(cidx_) + b(large_) + b(fill_) +
           b(history_);
  }

  /// Largest pair cut-off r_a + r_b + skin seen at the last build (for the rebuild criterion).
  [[nodiscard]] double max_range() const noexcept { return max_range_; }

  /// Rebuilds the list: wraps bodies into the cell, bins, searches, carries contact state over.
  void build(const PeriodicCell& cell, Bodies& B, const Spheres& S) {
    const std::size_t ns = S.size();
    const auto& L = cell.length;
    // wrap bodies (positions only; the affine field is relative to the cell origin, unchanged)
    for (std::size_t i = 0; i < B.size(); ++i) {
      B.x[i] -= std::floor(B.x[i] / L[0]) * L[0];
      B.y[i] -= std::floor(B.y[i] / L[1]) * L[1];
      B.z[i] -= std::floor(B.z[i] / L[2]) * L[2];
    }
    px_.resize(ns);
    py_.resize(ns);
    pz_.resize(ns);
    for (std::uint32_t s = 0; s < ns; ++s) {
      const auto p = sphere_position(B, S, s);
      px_[s] = p[0];
      py_[s] = p[1];
      pz_[s] = p[2];
    }
    // small / large split
    double r_small = 0.0, r_max = 0.0;
    {
      tmp_r_.assign(S.radius.begin(), S.radius.end());
      if (tmp_r_.empty()) {
        pairs.clear();
        finish_(cell, B, S);
        return;
      }
      std::nth_element(tmp_r_.begin(), tmp_r_.begin() + tmp_r_.size() / 2, tmp_r_.end());
      const double median = tmp_r_[tmp_r_.size() / 2];
      for (double r : S.radius) {
        if (r <= 2.0 * median) r_small = std::max(r_small, r);
        r_max = std::max(r_max, r);
      }
    }
    max_range_ = 2.0 * r_max + skin;
    for (int k = 0; k < 3; ++k) {
      if (L[k] <= 2.0 * max_range_)
        throw std::runtime_error("dem::NeighborList: cell edge " + std::to_string(L[k]) +
                                 " m is not larger than twice "
                                 "the largest pair range " +
                                 std::to_string(max_range_) +
                                 " m; the minimum image would be ambiguous (use a larger cell)");
    }
    std::array<int, 3> nc{};
    std::array<double, 3> cs{};
    for (int k = 0; k < 3; ++k) {
      nc[k] = std::max(1, static_cast<int>(std::floor(L[k] / (2.0 * r_small + skin))));
      nc[k] = std::min(nc[k], 1024);
      cs[k] = L[k] / nc[k];
    }
    const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    head_.assign(ncell, -1);
    next_.assign(ns, -1);
    large_.clear();
    auto cell_of = [&](double p, int k) {
      double w = p - std::floor(p / L[k]) * L[k];
      int c = static_cast<int>(w / cs[k]);
      return std::min(std::max(c, 0), nc[k] - 1);
    };
    cidx_.resize(ns);
    for (std::uint32_t s = 0; s < ns; ++s) {
      if (S.radius[s] > r_small) {
        large_.push_back(s);
        cidx_[s] = -1;
        continue;
      }
      const int c = (cell_of(pz_[s], 2) * nc[1] + cell_of(py_[s], 1)) * nc[0] + cell_of(px_[s], 0);
      cidx_[s] = c;
      next_[s] = head_[c];
      head_[c] = static_cast<std::int32_t>(s);
    }
    // set the tangential history aside (pairs is sorted by key, so is history_), then rebuild
    // the list in place
    auto has_history = [](const Contact& c) {
      return c.ft[0] != 0.0 || c.ft[1] != 0.0 || c.ft[2] != 0.0 || c.sliding;
    };
    history_.clear();
    history_.reserve(static_cast<std::size_t>(
        std::count_if(pairs.begin(), pairs.end(), has_history)));  // exact: no doubling
    for (const auto& c : pairs)
      if (has_history(c)) history_.push_back({c.key(), {c.ft[0], c.ft[1], c.ft[2]}, c.sliding});
    // room for 1/8 more pairs than last time: a list that grows a little does not double its
    // capacity (reserving on the cleared list reallocates without copying)
    const std::size_t room = pairs.size() + pairs.size() / 8 + 16;
    pairs.clear();
    if (pairs.capacity() < room) pairs.reserve(room);
    auto consider = [&](std::uint32_t a, std::uint32_t b) {
      if (S.body[a] == S.body[b]) return;
      if (a > b) std::swap(a, b);
      double d[3] = {px_[b] - px_[a], py_[b] - py_[a], pz_[b] - pz_[a]};
      int sh[3];
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        sh[k] = cell.image_shift(k, d[k]);
        d[k] += sh[k] * L[k];
        d2 += d[k] * d[k];
      }
      const double rc = S.radius[a] + S.radius[b] + skin;
      if (d2 >= rc * rc) return;
      Contact c;
      c.a = a;
      c.b = b;
      for (int k = 0; k < 3; ++k) c.shift[k] = static_cast<std::int8_t>(sh[k]);
      pairs.push_back(c);
    };
    // offsets per axis for a stencil of half-width m (unique cells modulo nc)
    auto offsets = [&](int k, int m, std::vector<int>& out) {
      out.clear();
      if (2 * m + 1 >= nc[k]) {
        for (int o = 0; o < nc[k]; ++o) out.push_back(o);
        return;
      }
      for (int o = -m; o <= m; ++o) out.push_back(o);
    };
    std::array<std::vector<int>, 3> off1;
    std::array<bool, 3> all1{};
    for (int k = 0; k < 3; ++k) {
      offsets(k, 1, off1[k]);
      all1[k] = (3 >= nc[k]);
    }
    // small-small: 27-cell stencil (unique), keep a < b
    for (int cz = 0; cz < nc[2]; ++cz)
      for (int cy = 0; cy < nc[1]; ++cy)
        for (int cx = 0; cx < nc[0]; ++cx) {
          const int c0 = (cz * nc[1] + cy) * nc[0] + cx;
          if (head_[c0] < 0) continue;
          for (int oz : off1[2])
            for (int oy : off1[1])
              for (int ox : off1[0]) {
                const int qx = all1[0] ? ox : wrap_(cx + ox, nc[0]);
                const int qy = all1[1] ? oy : wrap_(cy + oy, nc[1]);
                const int qz = all1[2] ? oz : wrap_(cz + oz, nc[2]);
                const int c1 = (qz * nc[1] + qy) * nc[0] + qx;
                for (std::int32_t a = head_[c0]; a >= 0; a = next_[a])
                  for (std::int32_t b = head_[c1]; b >= 0; b = next_[b])
                    if (a < b)
                      consider(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
              }
        }
    // large-small: wider stencil; large-large: brute force
    std::array<std::vector<int>, 3> offm;
    for (std::uint32_t a : large_) {
      std::array<int, 3> c{cell_of(px_[a], 0), cell_of(py_[a], 1), cell_of(pz_[a], 2)};
      std::array<bool, 3> all{};
      for (int k = 0; k < 3; ++k) {
        const int m = static_cast<int>(std::ceil((S.radius[a] + r_small + skin) / cs[k]));
        offsets(k, m, offm[k]);
        all[k] = (2 * m + 1 >= nc[k]);
      }
      for (int oz : offm[2])
        for (int oy : offm[1])
          for (int ox : offm[0]) {
            const int qx = all[0] ? ox : wrap_(c[0] + ox, nc[0]);
            const int qy = all[1] ? oy : wrap_(c[1] + oy, nc[1]);
            const int qz = all[2] ? oz : wrap_(c[2] + oz, nc[2]);
            for (std::int32_t b = head_[(qz * nc[1] + qy) * nc[0] + qx]; b >= 0; b = next_[b])
              consider(a, static_cast<std::uint32_t>(b));
          }
    }
    for (std::size_t i = 0; i < large_.size(); ++i)
      for (std::size_t j = i + 1; j < large_.size(); ++j) consider(large_[i], large_[j]);
    std::sort(pairs.begin(), pairs.end(),
              [](const Contact& x, const Contact& y) { return x.key() < y.key(); });
    // carry the tangential history over (both sorted by key)
    std::size_t o = 0;
    for (auto& c : pairs) {
      const auto k = c.key();
      while (o < history_.size() && history_[o].key < k) ++o;
      if (o < history_.size() && history_[o].key == k) {
        const TangentialHistory& h = history_[o];
        c.sliding = h.sliding;
        for (int q = 0; q < 3; ++q) c.ft[q] = h.ft[q];
      }
    }
    // a first build (or one after many pairs left) grew the list by doubling: trim the slack
    if (pairs.capacity() > pairs.size() + pairs.size() / 4 + 64)
      std::vector<Contact>(pairs.begin(), pairs.end()).swap(pairs);
    finish_(cell, B, S);
  }

  /// True when some pair may have come within range since the last build: twice the largest
  /// non-affine sphere displacement plus the affine change of the largest pair range exceeds skin.
  [[nodiscard]] bool needs_rebuild(const PeriodicCell& cell, const Bodies& B,
                                   const Spheres& S) const {
    if (builds == 0 || dirty) return true;
    double strain = 0.0;
    std::array<double, 3> f{};
    for (int k = 0; k < 3; ++k) {
      f[k] = cell.length[k] / ref_L_[k];
      strain = std::max(strain, std::abs(f[k] - 1.0));
    }
    double m2 = 0.0;
    const std::size_t ns = S.size();
    for (std::uint32_t s = 0; s < ns; ++s) {
      const auto p = sphere_position(B, S, s);
      const double dx = p[0] - f[0] * rx_[s], dy = p[1] - f[1] * ry_[s], dz = p[2] - f[2] * rz_[s];
      m2 = std::max(m2, dx * dx + dy * dy + dz * dz);
    }
    return 2.0 * std::sqrt(m2) + strain * max_range_ > skin;
  }

 private:
  static int wrap_(int c, int n) noexcept { return ((c % n) + n) % n; }

  void finish_(const PeriodicCell& cell, const Bodies& B, const Spheres& S) {
    const std::size_t nb = B.size();
    body_offset.assign(nb + 1, 0);
    for (const auto& c : pairs) {
      ++body_offset[S.body[c.a] + 1];
      ++body_offset[S.body[c.b] + 1];
    }
    for (std::size_t i = 0; i < nb; ++i) body_offset[i + 1] += body_offset[i];
    body_entries.resize(2 * pairs.size());
    fill_.assign(body_offset.begin(), body_offset.end() - 1);
    for (std::uint32_t p = 0; p < pairs.size(); ++p) {
      body_entries[fill_[S.body[pairs[p].a]]++] = 2 * p;
      body_entries[fill_[S.body[pairs[p].b]]++] = 2 * p + 1;
    }
    rx_.resize(S.size());
    ry_.resize(S.size());
    rz_.resize(S.size());
    for (std::uint32_t s = 0; s < S.size(); ++s) {
      const auto p = sphere_position(B, S, s);
      rx_[s] = p[0];
      ry_[s] = p[1];
      rz_[s] = p[2];
    }
    ref_L_ = cell.length;
    ++builds;
    dirty = false;
  }

  double max_range_ = 0.0;
  std::array<double, 3> ref_L_{1, 1, 1};
  std::vector<double> px_, py_, pz_, rx_, ry_, rz_, tmp_r_;
  std::vector<std::int32_t> head_, next_, cidx_;
  std::vector<std::uint32_t> large_, fill_;
  struct TangentialHistory {
    std::uint64_t key;
    double ft[3];
    std::uint8_t sliding;
  };
  std::vector<TangentialHistory> history_;
};

}  // namespace gapstiff::dem
