/// @file
/// Verlet neighbour list of sphere pairs built from a cell list on the periodic cell. Each pair
/// (a < b, spheres of different bodies) keeps its contact history (the tangential force and the
/// sliding flag) from one rebuild to the next; overlap, normal force and normal are functions of
/// the positions and are recomputed by the next force update (ContactLaw::update_contact), so
/// after a force update the list is also the contact table a static probe reads. Memory: the
/// list is rebuilt in place; only the pairs with a tangential history are set aside during a
/// rebuild (40 bytes each, about a third of the pairs), not a second copy of the list; the search
/// finds the pairs as sphere pairs and image shifts (12 bytes each, kept from build to build, so
/// that a build writes into memory it has written before).
///
/// Spheres are "small" (radius <= 2 x the median: they fill the cell grid, 27-cell stencil) or
/// "large" (coarse aggregates: searched with a wider stencil against the small ones, brute force
/// among themselves), so a few 6 mm spheres do not force 6 mm cells on 1.5 mm fines.
/// Bodies are wrapped into the cell only at rebuilds; between rebuilds each pair's integer image
/// shift stays valid.
///
/// At each rebuild the bodies are ranked along a space-filling (Morton) curve through the cell
/// (`body_rank`) and the pairs stored in the order of their bodies' ranks, so a loop over the
/// pairs touches bodies that are close in space one after another (a packing numbered at random
/// would otherwise send every pair to two random places in memory). The bodies themselves keep
/// their indices, unless renumber_bodies asks to renumber them along the curve (body_order.hpp):
/// then body i is the i-th along it, and the threads of a step share little memory.
/// split_into_shares splits the list into the threads' shares (pair_shares.hpp) and, in a
/// renumbered scene, numbers each share's bodies that earlier shares' pairs reach first.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/body_order.hpp"
#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/pair_shares.hpp"
#include "gapstiff/dem/particles.hpp"
#include "gapstiff/dem/threads.hpp"
#include "gapstiff/errors.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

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
  double skin = 0.0;           ///< Verlet skin, m
  std::vector<Contact> pairs;  ///< in the order of their bodies' ranks
  /// The body -> pair incidence (CSR) of index_by_body(): the entries of body i are
  /// body_entries[body_offset[i] .. body_offset[i + 1]), each 2 * pair + side (0: the body of a,
  /// 1: that of b). Only the reference loop reads it; the streamed loop does without.
  std::vector<std::uint32_t> body_offset;
  std::vector<std::uint32_t> body_entries;
  std::vector<std::uint32_t> body_rank;  ///< body -> its place along the Morton curve
  std::uint64_t builds = 0;
  std::uint64_t revision = 0;  ///< +1 at every build (never reset: tells the pairs have changed)
  bool dirty = false;          ///< set to force a rebuild at the next step (radii changed)
  /// Scenes without clumps: renumber the bodies along the Morton curve at each build
  /// (body_order.hpp), body i then the i-th along it; their contact state follows. Indices of
  /// bodies held across a build then name other bodies.
  bool renumber_bodies = false;
  std::uint64_t renumberings = 0;  ///< builds that renumbered the bodies
  /// The threads' shares of the list split_into_shares made (pair_shares.hpp), for the list of
  /// revision shares_revision.
  PairShares shares;
  std::uint64_t shares_revision = 0;

  /// Bytes held between builds: the list, the ranks, the positions of the last build, the
  /// search's lists and the incidence where index_by_body() made it (vector capacities). A
  /// build's other scratch (the grid, the positions it bins, the history it carries over) is
  /// released when the build ends.
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t found = b(found_);
    for (const auto& f : found_) found += b(f);
    return found + b(pairs) + b(body_offset) + b(body_entries) + b(body_rank) + b(rank_key_) +
           b(px_) + b(py_) + b(pz_) + b(rx_) + b(ry_) + b(rz_) + b(tmp_r_) + b(head_) + b(next_) +
           b(cidx_) + b(large_) + b(history_) + b(shares.pair_at) + b(shares.rank_at);
  }

  /// Makes body_offset / body_entries the incidence of the current pairs (once per build).
  void index_by_body(const Spheres& S, std::size_t nb) {
    if (indexed_revision_ == revision && body_offset.size() == nb + 1) return;
    body_offset.assign(nb + 1, 0);
    for (const auto& c : pairs) {
      ++body_offset[S.body[c.a] + 1];
      ++body_offset[S.body[c.b] + 1];
    }
    for (std::size_t i = 0; i < nb; ++i) body_offset[i + 1] += body_offset[i];
    body_entries.resize(2 * pairs.size());
    std::vector<std::uint32_t> fill(body_offset.begin(), body_offset.end() - 1);
    for (std::uint32_t p = 0; p < pairs.size(); ++p) {
      body_entries[fill[S.body[pairs[p].a]]++] = 2 * p;
      body_entries[fill[S.body[pairs[p].b]]++] = 2 * p + 1;
    }
    indexed_revision_ = revision;
  }

  /// Largest pair cut-off r_a + r_b + skin seen at the last build (for the rebuild criterion).
  [[nodiscard]] double max_range() const noexcept { return max_range_; }

  /// Rebuilds the list: wraps bodies into the cell, bins the small spheres, searches the pairs in
  /// range, carries the contact state over.
  void build(const PeriodicCell& cell, Bodies& B, Spheres& S) {
    wrap_into_cell(cell, B);
    const bool along_curve = renumber_bodies && spheres_are_bodies(B, S);
    numbered_along_curve_ = along_curve;
    if (along_curve) renumber_along_curve(cell, B, S);
    record_positions(B, S, px_, py_, pz_);
    if (S.size() == 0) {
      pairs.clear();
      order_along_curve(cell, B, S, along_curve);
      finish(cell, B, S);
      return;
    }
    const double r_small = split_small_and_large(S);
    check_cell_size(cell);
    const Grid grid = bin_small_spheres(cell, S, r_small);
    set_history_aside();
    search_pairs(cell, S, grid, r_small);
    restore_history();
    order_along_curve(cell, B, S, along_curve);
    finish(cell, B, S);
  }

  /// Splits the list into `threads` shares (split_pairs, into `shares`). Where the last build
  /// numbered the bodies along the curve, renumbers each share's bodies so that those the pairs
  /// of earlier shares reach (their ghosts in streamed_forces.hpp) come first, in rank order,
  /// then the others: the lines of them another thread reads are then few and contiguous. The
  /// pairs follow, in the order of the new ranks; each share keeps its pairs and its ranks.
  void split_into_shares(Bodies& B, Spheres& S, std::size_t threads) {
    const std::size_t nb = B.size(), np = pairs.size();
    const std::uint32_t* sb = S.body.data();
    const std::uint32_t* rk = body_rank.data();
    auto lower = [&](std::size_t p) { return std::min(rk[sb[pairs[p].a]], rk[sb[pairs[p].b]]); };
    shares = split_pairs(np, nb, threads, lower);
    shares_revision = revision;
    if (!numbered_along_curve_ || threads < 2) return;
    std::vector<char> reached(nb, 0);  // by a pair of an earlier share
    for (std::size_t t = 0; t + 1 < threads; ++t)
      for (std::size_t p = shares.pair_at[t]; p < shares.pair_at[t + 1]; ++p)
        for (const std::uint32_t i : {pairs[p].a, pairs[p].b})
          if (i >= shares.rank_at[t + 1]) reached[i] = 1;
    std::vector<std::uint32_t> order;
    order.reserve(nb);
    for (std::size_t t = 0; t < threads; ++t)
      for (const bool ghosts : {true, false})
        for (std::uint32_t i = shares.rank_at[t]; i < shares.rank_at[t + 1]; ++i)
          if ((reached[i] != 0) == ghosts) order.push_back(i);
    renumber_spheres(B, S, pairs, order);
    std::vector<double> moved;
    for (auto* v : {&rx_, &ry_, &rz_}) permute(*v, order, moved);
    rank_as_numbered(nb);
    // a pair's lower body stays among its share's ranks: each share's pairs sorted apart
    const auto n_shares = static_cast<std::int64_t>(threads);
#pragma omp parallel for schedule(static, 1) if (np >= 8192)
    for (std::int64_t t = 0; t < n_shares; ++t) {
      const auto u = static_cast<std::size_t>(t);
      sort_by_ranks(S, shares.pair_at[u], shares.pair_at[u + 1]);
    }
    ++revision;
    shares_revision = revision;
  }

  /// True when some pair may have come within range since the last build: twice the largest
  /// non-affine sphere displacement plus the affine change of the largest pair range exceeds skin.
  [[nodiscard]] bool needs_rebuild(const PeriodicCell& cell, const Bodies& B,
                                   const Spheres& S) const {
    if (builds == 0 || dirty) return true;
    double strain = 0.0;
    std::array<double, 3> f{};
    for (std::size_t k = 0; k < 3; ++k) {
      f[k] = cell.length[k] / ref_L_[k];
      strain = std::max(strain, std::abs(f[k] - 1.0));
    }
    double m2 = 0.0;
    const std::size_t ns = S.size();
#pragma omp parallel reduction(max : m2) if (ns >= 4096)
    {
      const ThreadRange mine = thread_range(ns);
      for (std::size_t s = mine.begin; s < mine.end; ++s) {
        const auto p = sphere_position(B, S, static_cast<std::uint32_t>(s));
        const double dx = p[0] - f[0] * rx_[s], dy = p[1] - f[1] * ry_[s],
                     dz = p[2] - f[2] * rz_[s];
        m2 = std::max(m2, dx * dx + dy * dy + dz * dz);
      }
    }
    return 2.0 * std::sqrt(m2) + strain * max_range_ > skin;
  }

 private:
  /// The cell grid of the small spheres: cells per axis and their edge.
  struct Grid {
    std::array<int, 3> cells{};
    std::array<double, 3> edge{};
    [[nodiscard]] int cell_of(double p, std::size_t k, const std::array<double, 3>& L) const {
      const int c = static_cast<int>(wrapped(p, L[k]) / edge[k]);
      return std::min(std::max(c, 0), cells[k] - 1);
    }
    [[nodiscard]] int index(int x, int y, int z) const { return (z * cells[1] + y) * cells[0] + x; }
  };

  static int wrap(int c, int n) noexcept { return ((c % n) + n) % n; }

  /// Wraps the body centres into [0, L) (positions only; the affine field is relative to the cell
  /// origin, unchanged).
  static void wrap_into_cell(const PeriodicCell& cell, Bodies& B) {
    const auto& L = cell.length;
    for (std::size_t i = 0; i < B.size(); ++i) {
      B.x[i] = wrapped(B.x[i], L[0]);
      B.y[i] = wrapped(B.y[i], L[1]);
      B.z[i] = wrapped(B.z[i], L[2]);
    }
  }

  /// The world position of every sphere into x, y, z.
  static void record_positions(const Bodies& B, const Spheres& S, std::vector<double>& x,
                               std::vector<double>& y, std::vector<double>& z) {
    const std::size_t ns = S.size();
    x.resize(ns);
    y.resize(ns);
    z.resize(ns);
    for (std::uint32_t s = 0; s < ns; ++s) {
      const auto p = sphere_position(B, S, s);
      x[s] = p[0];
      y[s] = p[1];
      z[s] = p[2];
    }
  }

  /// The largest radius of a "small" sphere (at most twice the median radius); sets the largest
  /// pair range 2 r_max + skin.
  double split_small_and_large(const Spheres& S) {
    double r_small = 0.0, r_max = 0.0;
    tmp_r_.assign(S.radius.begin(), S.radius.end());
    const auto middle = static_cast<std::ptrdiff_t>(tmp_r_.size() / 2);
    std::nth_element(tmp_r_.begin(), tmp_r_.begin() + middle, tmp_r_.end());
    const double median = tmp_r_[tmp_r_.size() / 2];
    for (double r : S.radius) {
      if (r <= 2.0 * median) r_small = std::max(r_small, r);
      r_max = std::max(r_max, r);
    }
    max_range_ = 2.0 * r_max + skin;
    return r_small;
  }

  /// Refuses a cell whose edge does not exceed twice the largest pair range (the minimum image
  /// would be ambiguous).
  void check_cell_size(const PeriodicCell& cell) const {
    for (std::size_t k = 0; k < 3; ++k) {
      if (cell.length[k] <= 2.0 * max_range_)
        throw input_error("dem::NeighborList",
                          "cell edge " + std::to_string(cell.length[k]) +
                              " m is not larger than twice the largest pair range " +
                              std::to_string(max_range_) +
                              " m; the minimum image would be ambiguous (use a larger cell)");
    }
  }

  /// Bins the small spheres into cells of at least 2 r_small + skin (linked lists head_/next_);
  /// the large ones go to large_.
  Grid bin_small_spheres(const PeriodicCell& cell, const Spheres& S, double r_small) {
    const auto& L = cell.length;
    const std::size_t ns = S.size();
    Grid g;
    for (std::size_t k = 0; k < 3; ++k) {
      g.cells[k] = std::max(1, static_cast<int>(std::floor(L[k] / (2.0 * r_small + skin))));
      g.cells[k] = std::min(g.cells[k], 1024);
      g.edge[k] = L[k] / g.cells[k];
    }
    const std::size_t ncell = static_cast<std::size_t>(g.cells[0]) *
                              static_cast<std::size_t>(g.cells[1]) *
                              static_cast<std::size_t>(g.cells[2]);
    head_.assign(ncell, -1);
    next_.assign(ns, -1);
    large_.clear();
    cidx_.resize(ns);
    for (std::uint32_t s = 0; s < ns; ++s) {
      if (S.radius[s] > r_small) {
        large_.push_back(s);
        cidx_[s] = -1;
        continue;
      }
      const int c =
          g.index(g.cell_of(px_[s], 0, L), g.cell_of(py_[s], 1, L), g.cell_of(pz_[s], 2, L));
      cidx_[s] = c;
      const auto cu = static_cast<std::size_t>(c);
      next_[s] = head_[cu];
      head_[cu] = static_cast<std::int32_t>(s);
    }
    return g;
  }

  /// Sets the tangential history aside (sorted by key) and empties the list for the search (its
  /// memory kept for merge_found).
  void set_history_aside() {
    auto has_history = [](const Contact& c) {
      return c.ft[0] != 0.0 || c.ft[1] != 0.0 || c.ft[2] != 0.0 || c.sliding;
    };
    history_.clear();
    history_.reserve(static_cast<std::size_t>(
        std::count_if(pairs.begin(), pairs.end(), has_history)));  // exact: no doubling
    for (const auto& c : pairs)
      if (has_history(c)) history_.push_back({c.key(), {c.ft[0], c.ft[1], c.ft[2]}, c.sliding});
    std::sort(history_.begin(), history_.end(),
              [](const TangentialHistory& x, const TangentialHistory& y) { return x.key < y.key; });
    pairs.clear();
  }

  /// A pair the search found: its spheres (a < b) and image shift; in the order of Contact::key.
  struct Found {
    std::uint32_t a, b;
    std::int8_t shift[3];
    bool operator<(const Found& o) const noexcept { return a != o.a ? a < o.a : b < o.b; }
  };

  /// Appends the pair (a, b) of spheres of different bodies to `out` when it is within range
  /// r_a + r_b + skin in its minimum image.
  void consider(const PeriodicCell& cell, const Spheres& S, std::uint32_t a, std::uint32_t b,
                std::vector<Found>& out) const {
    if (S.body[a] == S.body[b]) return;
    if (a > b) std::swap(a, b);
    double d[3] = {px_[b] - px_[a], py_[b] - py_[a], pz_[b] - pz_[a]};
    int sh[3];
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      sh[k] = cell.image_shift(k, d[k]);
      d[k] += sh[k] * cell.length[static_cast<std::size_t>(k)];
      d2 += d[k] * d[k];
    }
    const double rc = S.radius[a] + S.radius[b] + skin;
    if (d2 >= rc * rc) return;
    Found f{a, b, {}};
    for (int k = 0; k < 3; ++k) f.shift[k] = static_cast<std::int8_t>(sh[k]);
    out.push_back(f);
  }

  /// The cell offsets of a stencil of half-width m along an axis of n cells (each cell once).
  static void stencil_offsets(int n, int m, std::vector<int>& out) {
    out.clear();
    if (2 * m + 1 >= n) {
      for (int o = 0; o < n; ++o) out.push_back(o);
      return;
    }
    for (int o = -m; o <= m; ++o) out.push_back(o);
  }

  /// All pairs in range, into `pairs` sorted by key: small-small over the 27-cell stencil (in
  /// parallel over the cells, each thread into its own list, sorted; the lists then merged, so
  /// the list is the same whatever the threads), large-small over a stencil as wide as the large
  /// sphere's range, large-large by brute force.
  void search_pairs(const PeriodicCell& cell, const Spheres& S, const Grid& g, double r_small) {
    const auto& nc = g.cells;
    const int threads = S.size() >= 4096 ? openmp_threads() : 1;
    found_.resize(static_cast<std::size_t>(threads) + 1);
#pragma omp parallel num_threads(threads)
    {
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      std::vector<Found>& out = found_[static_cast<std::size_t>(t)];
      out.clear();
      out.reserve(pairs.capacity() / static_cast<std::size_t>(threads) + 16);
      search_small_pairs(cell, S, g, out);
      std::sort(out.begin(), out.end());
    }
    std::vector<Found>& large = found_.back();
    large.clear();
    const auto& L = cell.length;
    std::array<std::vector<int>, 3> offm;
    for (std::uint32_t a : large_) {
      const std::array<int, 3> c{g.cell_of(px_[a], 0, L), g.cell_of(py_[a], 1, L),
                                 g.cell_of(pz_[a], 2, L)};
      std::array<bool, 3> all{};
      for (std::size_t k = 0; k < 3; ++k) {
        const int m = static_cast<int>(std::ceil((S.radius[a] + r_small + skin) / g.edge[k]));
        stencil_offsets(nc[k], m, offm[k]);
        all[k] = (2 * m + 1 >= nc[k]);
      }
      for (int oz : offm[2])
        for (int oy : offm[1])
          for (int ox : offm[0]) {
            const int qx = all[0] ? ox : wrap(c[0] + ox, nc[0]);
            const int qy = all[1] ? oy : wrap(c[1] + oy, nc[1]);
            const int qz = all[2] ? oz : wrap(c[2] + oz, nc[2]);
            const auto cell_index = static_cast<std::size_t>(g.index(qx, qy, qz));
            for (std::int32_t b = head_[cell_index]; b >= 0; b = next_[static_cast<std::size_t>(b)])
              consider(cell, S, a, static_cast<std::uint32_t>(b), large);
          }
    }
    for (std::size_t i = 0; i < large_.size(); ++i)
      for (std::size_t j = i + 1; j < large_.size(); ++j)
        consider(cell, S, large_[i], large_[j], large);
    std::sort(large.begin(), large.end());
    merge_found();
  }

  /// The small-small pairs of this thread's share of the cells (inside a parallel region): each
  /// pair of cells once where every axis has more than three cells (half the stencil), else the
  /// whole stencil with each sphere pair taken once (a < b).
  void search_small_pairs(const PeriodicCell& cell, const Spheres& S, const Grid& g,
                          std::vector<Found>& out) const {
    const auto& nc = g.cells;
    std::array<std::vector<int>, 3> off1;
    std::array<bool, 3> all1{};
    bool half = true;
    for (std::size_t k = 0; k < 3; ++k) {
      stencil_offsets(nc[k], 1, off1[k]);
      all1[k] = (3 >= nc[k]);
      half = half && !all1[k];
    }
    std::vector<std::array<int, 3>> stencil;  // the offsets, or on an axis of <= 3 cells the cells
    for (int oz : off1[2])
      for (int oy : off1[1])
        for (int ox : off1[0])
          if (!half || oz > 0 || (oz == 0 && (oy > 0 || (oy == 0 && ox >= 0))))
            stencil.push_back({ox, oy, oz});
    const int cells = nc[0] * nc[1] * nc[2];
#pragma omp for schedule(static) nowait
    for (int c0 = 0; c0 < cells; ++c0) {
      if (head_[static_cast<std::size_t>(c0)] < 0) continue;
      const int cx = c0 % nc[0], cy = (c0 / nc[0]) % nc[1], cz = c0 / (nc[0] * nc[1]);
      for (const auto& o : stencil) {
        const int qx = all1[0] ? o[0] : wrap(cx + o[0], nc[0]);
        const int qy = all1[1] ? o[1] : wrap(cy + o[1], nc[1]);
        const int qz = all1[2] ? o[2] : wrap(cz + o[2], nc[2]);
        const int c1 = g.index(qx, qy, qz);
        for (std::int32_t a = head_[static_cast<std::size_t>(c0)]; a >= 0;
             a = next_[static_cast<std::size_t>(a)]) {
          const auto ua = static_cast<std::uint32_t>(a);
          if (c1 == c0) {  // within the cell: each pair once
            for (std::int32_t b = next_[ua]; b >= 0; b = next_[static_cast<std::size_t>(b)])
              consider(cell, S, ua, static_cast<std::uint32_t>(b), out);
          } else {
            for (std::int32_t b = head_[static_cast<std::size_t>(c1)]; b >= 0;
                 b = next_[static_cast<std::size_t>(b)])
              if (half || a < b) consider(cell, S, ua, static_cast<std::uint32_t>(b), out);
          }
        }
      }
    }
  }

  /// The found lists (each sorted) merged into `pairs`, in key order, with no contact state. The
  /// list's memory is reused where it holds them all (a fresh page costs a page fault when first
  /// written, about 13 us where large_pages.hpp measured it: 22 ms for 88,000 pairs); else it
  /// grows to 1/8 more than they need, so that a list growing a little does not grow every build.
  void merge_found() {
    std::size_t total = 0;
    for (const auto& f : found_) total += f.size();
    pairs.clear();
    if (pairs.capacity() < total) pairs.reserve(total + total / 8 + 16);
    std::vector<std::size_t> at(found_.size(), 0);
    for (std::size_t n = 0; n < total; ++n) {
      std::size_t from = found_.size();  // the list whose next key is the least
      for (std::size_t t = 0; t < found_.size(); ++t)
        if (at[t] < found_[t].size() &&
            (from == found_.size() || found_[t][at[t]] < found_[from][at[from]]))
          from = t;
      const Found& f = found_[from][at[from]++];
      Contact c;
      c.a = f.a;
      c.b = f.b;
      for (int k = 0; k < 3; ++k) c.shift[k] = f.shift[k];
      pairs.push_back(c);
    }
  }

  /// Carries the tangential history over to the new list (both sorted by key); trims the list's
  /// memory where it is more than a quarter larger than the pairs (after many pairs left).
  void restore_history() {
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
    if (pairs.capacity() > pairs.size() + pairs.size() / 4 + 64)
      std::vector<Contact>(pairs.begin(), pairs.end()).swap(pairs);
  }

  /// rank_key_: the bodies' Morton codes through the cell (their centres, wrapped, on a 2^10 grid
  /// per axis) above their indices, sorted: the bodies along the curve, ties by index.
  void curve_keys(const PeriodicCell& cell, const Bodies& B) {
    const std::size_t nb = B.size();
    auto spread = [](std::uint64_t v) {  // the 10 bits of v to every third bit
      v &= 0x3ffu;
      v = (v | (v << 16)) & 0x30000ffULL;
      v = (v | (v << 8)) & 0x300f00fULL;
      v = (v | (v << 4)) & 0x30c30c3ULL;
      v = (v | (v << 2)) & 0x9249249ULL;
      return v;
    };
    auto quantised = [&cell](double p, std::size_t k) {
      const double q = std::floor(p / cell.length[k] * 1024.0);
      return static_cast<std::uint64_t>(std::min(std::max(q, 0.0), 1023.0));
    };
    rank_key_.resize(nb);
    for (std::size_t i = 0; i < nb; ++i) {
      const std::uint64_t code = spread(quantised(B.x[i], 0)) |
                                 (spread(quantised(B.y[i], 1)) << 1) |
                                 (spread(quantised(B.z[i], 2)) << 2);
      rank_key_[i] = (code << 32) | i;
    }
    std::sort(rank_key_.begin(), rank_key_.end());
  }

  /// Renumbers the bodies (a scene without clumps) in the order of curve_keys, if that is not
  /// already theirs; the current pairs follow (their history is carried over by key).
  void renumber_along_curve(const PeriodicCell& cell, Bodies& B, Spheres& S) {
    curve_keys(cell, B);
    const std::size_t nb = B.size();
    std::vector<std::uint32_t> order(nb);
    bool same = true;
    for (std::size_t k = 0; k < nb; ++k) {
      order[k] = static_cast<std::uint32_t>(rank_key_[k] & 0xffffffffULL);
      same = same && order[k] == k;
    }
    if (same) return;
    renumber_spheres(B, S, pairs, order);
    ++renumberings;
  }

  /// Ranks the bodies along the Morton curve (curve_keys; each its own index where the build
  /// has just numbered them along it) and stores the pairs in the order of their bodies' ranks
  /// (the lower, then the higher; ties by key).
  void order_along_curve(const PeriodicCell& cell, const Bodies& B, const Spheres& S,
                         bool numbered_along_curve) {
    const std::size_t nb = B.size();
    if (numbered_along_curve) {
      rank_as_numbered(nb);
    } else {
      body_rank.resize(nb);
      curve_keys(cell, B);
      for (std::size_t r = 0; r < nb; ++r)
        body_rank[rank_key_[r] & 0xffffffffULL] = static_cast<std::uint32_t>(r);
    }
    sort_by_ranks(S, 0, pairs.size());
  }

  /// Each body its own rank (bodies numbered along the curve).
  void rank_as_numbered(std::size_t nb) {
    body_rank.resize(nb);
    for (std::size_t i = 0; i < nb; ++i) body_rank[i] = static_cast<std::uint32_t>(i);
  }

  /// The pairs [p0, p1) in the order of their bodies' ranks (the lower, then the higher; ties by
  /// key).
  void sort_by_ranks(const Spheres& S, std::size_t p0, std::size_t p1) {
    const std::uint32_t* sb = S.body.data();
    const std::uint32_t* rk = body_rank.data();
    auto ranks = [sb, rk](const Contact& c) {
      const std::uint64_t ra = rk[sb[c.a]], rb = rk[sb[c.b]];
      return ra < rb ? (ra << 32) | rb : (rb << 32) | ra;
    };
    auto before = [&ranks](const Contact& x, const Contact& y) {
      const std::uint64_t kx = ranks(x), ky = ranks(y);
      return kx != ky ? kx < ky : x.key() < y.key();
    };
    // a list in key order over bodies numbered along the curve is in this order already
    const auto begin = pairs.begin() + static_cast<std::ptrdiff_t>(p0);
    const auto end = pairs.begin() + static_cast<std::ptrdiff_t>(p1);
    if (!std::is_sorted(begin, end, before)) std::sort(begin, end, before);
  }

  /// The positions the rebuild criterion compares with; the build's scratch released.
  void finish(const PeriodicCell& cell, const Bodies& B, const Spheres& S) {
    record_positions(B, S, rx_, ry_, rz_);
    ref_L_ = cell.length;
    for (auto* v : {&px_, &py_, &pz_, &tmp_r_}) std::vector<double>().swap(*v);
    for (auto* v : {&head_, &next_, &cidx_}) std::vector<std::int32_t>().swap(*v);
    std::vector<std::uint32_t>().swap(large_);
    std::vector<std::uint64_t>().swap(rank_key_);
    std::vector<TangentialHistory>().swap(history_);
    std::vector<std::uint32_t>().swap(body_offset);
    std::vector<std::uint32_t>().swap(body_entries);
    ++builds;
    ++revision;
    dirty = false;
  }

  double max_range_ = 0.0;
  bool numbered_along_curve_ = false;  ///< the last build numbered the bodies along the curve
  std::array<double, 3> ref_L_{1, 1, 1};
  std::vector<double> px_, py_, pz_, rx_, ry_, rz_, tmp_r_;
  std::vector<std::int32_t> head_, next_, cidx_;
  std::vector<std::uint32_t> large_;
  std::vector<std::uint64_t> rank_key_;
  /// The search's lists: one per thread, then the large spheres'.
  std::vector<std::vector<Found>> found_;
  std::uint64_t indexed_revision_ = 0;  ///< the revision body_offset / body_entries index
  struct TangentialHistory {
    std::uint64_t key;
    double ft[3];
    std::uint8_t sliding;
  };
  std::vector<TangentialHistory> history_;
};

}  // namespace gapstiff::dem
