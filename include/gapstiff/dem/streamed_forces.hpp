/// @file
/// The step's force loop: the contact law of Eq. (6) (contact_law.hpp) over the neighbour list's
/// pairs in one pass that streams memory. The pairs are stored in the order of their bodies'
/// ranks along a space-filling curve (neighbors.hpp); each step the bodies' positions, velocities
/// and radii are packed in that rank order (one record per body), the pairs are walked in order
/// with their contact state updated in place, and each pair's force and torque are added to its
/// two bodies at once; the net forces are unpacked to the bodies at the end.
///
/// Threads: each takes a fixed contiguous share of the pairs, split where the pairs' lower rank
/// changes, and with it the bodies of those ranks. A share packs its own bodies' records and those
/// of its ghosts (the bodies of other shares its pairs reach, about 1,500 of 20,000 in a dense
/// packing on two threads) from the bodies, so no thread waits for another's records; it adds its
/// pairs' forces into its own rows, one per own body and one per ghost. After a barrier each thread
/// unpacks a near-equal run of the ranks (thread_range), each body its owner share's row, then the
/// other shares' ghost rows of it in share order. While a thread walks the pairs it reads and
/// writes its share's memory and its pairs' contacts only (as LAMMPS's ranks hold ghost atoms), and
/// every sum is taken in an order fixed by the pair order and the thread count, so a run is
/// bit-reproducible for a given build and thread count. On one thread every body's force and torque
/// is summed in the order of Simulation's reference loop (compute_forces, then gather). The shares
/// are the list's own where Simulation has split it (NeighborList::split_into_shares): in a scene
/// renumbered along the curve each share's bodies that are ghosts of earlier shares are then
/// numbered first, so the lines a thread reads of another's bodies are few and contiguous. There
/// the runs of the unpack are those in which the integration and the rebuild check take the bodies:
/// a thread moves the bodies whose forces it has just written, and the loops over the bodies stay
/// balanced although the first share, whose pairs also reach its ghosts among the second's bodies,
/// has fewer bodies than the second.
///
/// Where the CPU has AVX2 (asked at run time), the law is evaluated for four pairs at once with
/// the same operations in the same order as ContactLaw::update_contact (no fused multiply-add), so
/// it gives the same contact state, forces and torques as the scalar law; its stress and stiffness
/// sums are taken per lane, then over the lanes (they differ from the scalar sums in the last
/// bits). The pairs go through it in blocks: a first pass over a block settles the pairs apart
/// (about 40 % of a dense packing's list with the protocol's skin) by the law's first test, four
/// pairs at a time, so the four lanes of the law carry touching pairs only. The lanes load a
/// pair's records and contact state two doubles at a time (load_lanes) and store them back so.
/// The first pass hands each touching pair's |d|, 1 / |d| and R* on to the law (Lead), which
/// then starts its chain of dependent operations after them.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/contact_law.hpp"
#include "gapstiff/dem/neighbors.hpp"
#include "gapstiff/dem/particles.hpp"
#include "gapstiff/dem/simd.hpp"
#include "gapstiff/dem/tensor.hpp"
#include "gapstiff/dem/threads.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gapstiff::dem {

/// What a force evaluation gives besides the body forces and the contact state.
struct ForceSums {
  Tensor3 stress{};  ///< Love sum over the touching contacts / V, compression positive
  std::array<double, 3> axis_stiffness{};  ///< affine C_kk, Pa
  double max_kn = 0.0, max_kt = 0.0;       ///< stiffest contact
  double max_overlap = 0.0;                ///< largest overlap / the smaller radius
};

class StreamedForces {
 public:
  /// Whether the four-pair AVX2 law is used (the CPU has AVX2 and `allow_vector` is set).
  [[nodiscard]] bool vectorised() const noexcept { return allow_vector && simd::cpu_has_avx2(); }
  bool allow_vector = true;  ///< false: the scalar law for every pair
  /// Pairs each thread must have before a step starts another one (below about 2,000 per thread
  /// two threads step slower than one); 0: every OpenMP thread whatever the pairs.
  std::size_t min_pairs_per_thread = 4096;

  /// The threads a step over `pairs` pairs uses: the OpenMP threads, fewer on small lists.
  [[nodiscard]] int threads_for(std::size_t pairs) const noexcept {
    const auto most = static_cast<std::size_t>(openmp_threads());
    if (min_pairs_per_thread == 0) return static_cast<int>(most);
    return static_cast<int>(std::clamp<std::size_t>(pairs / min_pairs_per_thread, 1, most));
  }

  /// Bytes held by the packed records, the force rows, the pair indices and the shares.
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return b(state_) + b(offsets_) + b(acc_) + b(pair_row_) + b(pair_sphere_rank_) +
           b(sphere_rank_) + b(parts_) + b(body_of_rank_) + b(ghost_rank_) + b(shares_);
  }

  /// Contact forces and torques of every body (into B.fx ... B.tz) and the contact state of every
  /// pair (into NL.pairs) for the current positions and velocities over a step h.
  ForceSums compute(const PeriodicCell& cell, Bodies& B, const Spheres& S, NeighborList& NL,
                    const Material& m, double h) {
    const int threads = threads_for(NL.pairs.size());
    prepare(B, S, NL, threads);
    parts_.assign(static_cast<std::size_t>(threads), Partial{});
    const Context cx{ContactLaw(m), cell.length, cell.strain_rate, h};
    const bool clumps = B.clumps;
    const auto shares = static_cast<std::size_t>(threads);
#pragma omp parallel num_threads(threads)
    {
      std::size_t t = 0, nt = 1;  // this thread takes the shares t, t + nt, ...
#ifdef _OPENMP
      t = static_cast<std::size_t>(omp_get_thread_num());
      nt = static_cast<std::size_t>(omp_get_num_threads());
#endif
      if (clumps) {
        pack_offsets(S);
#pragma omp barrier
      }
      for (std::size_t u = t; u < shares; u += nt) {
        const Share& sh = shares_[u];
        pack(B, S, sh);
        const Rows rows{state_.data() + sh.row, acc_.data() + 6 * sh.row};
        std::fill(rows.acc, rows.acc + 6 * sh.rows(), 0.0);
        if (clumps)
          pair_range<true>(cx, NL.pairs.data(), sh.pair_begin, sh.pair_end, rows, parts_[u]);
        else
          pair_range<false>(cx, NL.pairs.data(), sh.pair_begin, sh.pair_end, rows, parts_[u]);
      }
#pragma omp barrier
      const ThreadRange mine = thread_range(B.size());  // by rank
      for (std::size_t u = 0; u < shares; ++u) unpack(B, u, mine);
    }
    ForceSums out;
    Partial all;
    for (const Partial& p : parts_) all.add(p);  // in share order: reproducible
    const double iv = 1.0 / cell.volume();
    for (std::size_t k = 0; k < 9; ++k) out.stress[k] = all.s[k] * iv;
    for (std::size_t k = 0; k < 3; ++k) out.axis_stiffness[k] = all.c[k] * iv;
    out.max_kn = all.kmax;
    out.max_kt = all.ktmax;
    out.max_overlap = all.ovl;
    return out;
  }

 private:
  /// One body's record: centre, radius (sphere scenes), velocity, spin. The four-pair law loads
  /// them two doubles at a time (load_lanes).
  struct Record {
    double x, y, z, r, vx, vy, vz, wx, wy, wz;
  };
  /// A clump scene's sphere record, in the order of the bodies' ranks: world offset, radius.
  struct SphereRecord {
    double ox, oy, oz, r;
  };
  /// A pair's two bodies as rows of its share, or its two spheres' ranks.
  struct PairRank {
    std::uint32_t a, b;
  };
  /// One thread's share of a step: the pairs [pair_begin, pair_end), whose lower-ranked bodies
  /// are the ranks [rank_begin, rank_end) it packs and unpacks; then its ghosts, the bodies of
  /// other shares its pairs reach (ghost_rank_[ghost_begin, ghost_end), in rank order). Its
  /// records and force rows start at `row`: its own bodies' in rank order, then its ghosts'.
  /// A thread reads and writes only its share's records and rows while it walks the pairs.
  struct Share {
    std::size_t pair_begin = 0, pair_end = 0;
    std::uint32_t rank_begin = 0, rank_end = 0;
    std::size_t ghost_begin = 0, ghost_end = 0;
    std::size_t row = 0;
    [[nodiscard]] std::size_t own() const noexcept { return rank_end - rank_begin; }
    [[nodiscard]] std::size_t rows() const noexcept { return own() + ghost_end - ghost_begin; }
  };
  /// A share's records and force rows (six per body: force, torque).
  struct Rows {
    const Record* rec;
    double* acc;
  };
  /// One share's sums (stress as in compute_forces: s_ij -= F_i D_j).
  struct Partial {
    double s[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    double c[3] = {0, 0, 0};
    double kmax = 0.0, ktmax = 0.0, ovl = 0.0;
    void add(const Partial& o) {
      for (std::size_t k = 0; k < 9; ++k) s[k] += o.s[k];
      for (std::size_t k = 0; k < 3; ++k) c[k] += o.c[k];
      kmax = std::max(kmax, o.kmax);
      ktmax = std::max(ktmax, o.ktmax);
      ovl = std::max(ovl, o.ovl);
    }
  };
  /// Pairs ahead whose second body's record and force row are fetched (24 measured faster than 8).
  static constexpr std::size_t prefetch_distance = 24;
  /// Pairs ahead whose contacts the first pass fetches (to be written): the list is walked in
  /// order, yet without it the first touch of each contact waits on memory.
  static constexpr std::size_t contact_prefetch = 64;
  /// A share's first row is a multiple of this, with a spare record at least between shares: no
  /// cache line holds two shares' records or rows.
  static constexpr std::size_t share_align = 32;
  struct Context {
    ContactLaw law;
    std::array<double, 3> L, ed;
    double h;
  };

  /// The shares and the pairs' rows, when the list, the scene or the thread count is not the
  /// one they were made for.
  void prepare(const Bodies& B, const Spheres& S, const NeighborList& NL, int threads) {
    if (NL.revision == revision_ && NL.pairs.data() == pairs_at_ &&
        NL.pairs.size() == pair_row_.size() && B.size() == body_of_rank_.size() &&
        S.size() == sphere_count_ && B.clumps == clumps_ &&
        shares_.size() == static_cast<std::size_t>(threads))
      return;
    const std::size_t nb = B.size(), ns = S.size(), np = NL.pairs.size();
    const std::uint32_t* body_rank = NL.body_rank.data();
    body_of_rank_.resize(nb);
    for (std::size_t i = 0; i < nb; ++i)
      body_of_rank_[body_rank[i]] = static_cast<std::uint32_t>(i);
    sphere_rank_.assign(B.clumps ? ns : 0, 0);
    if (B.clumps) {
      std::uint32_t next = 0;
      for (std::size_t r = 0; r < nb; ++r) {
        const std::uint32_t i = body_of_rank_[r];
        for (std::uint32_t s = B.sphere_begin[i]; s < B.sphere_begin[i] + B.sphere_count[i]; ++s)
          sphere_rank_[s] = next++;
      }
    }
    pair_row_.resize(np);  // the bodies' ranks first, their rows below
    pair_sphere_rank_.resize(B.clumps ? np : 0);
    for (std::size_t p = 0; p < np; ++p) {
      const Contact& c = NL.pairs[p];
      pair_row_[p] = {body_rank[S.body[c.a]], body_rank[S.body[c.b]]};
      if (B.clumps) pair_sphere_rank_[p] = {sphere_rank_[c.a], sphere_rank_[c.b]};
    }
    split(NL, static_cast<std::size_t>(threads), nb);
    find_ghosts(nb);
    offsets_.resize(B.clumps ? ns : 0);
    revision_ = NL.revision;
    pairs_at_ = NL.pairs.data();
    sphere_count_ = ns;
    clumps_ = B.clumps;
  }

  /// The shares' pairs and bodies (split_pairs, pair_shares.hpp): the list's own shares where
  /// NeighborList::split_into_shares made them for it and this thread count, else split here.
  void split(const NeighborList& NL, std::size_t threads, std::size_t nb) {
    const std::size_t np = pair_row_.size();
    auto lower = [this](std::size_t p) { return std::min(pair_row_[p].a, pair_row_[p].b); };
    const PairShares& made = NL.shares;
    const bool fits = NL.shares_revision == NL.revision && made.count() == threads &&
                      made.pair_at.back() == np && made.rank_at.back() == nb;
    const PairShares at = fits ? made : split_pairs(np, nb, threads, lower);
    shares_.assign(threads, Share{});
    for (std::size_t t = 0; t < threads; ++t) {
      Share& sh = shares_[t];
      sh.pair_begin = at.pair_at[t];
      sh.pair_end = at.pair_at[t + 1];
      sh.rank_begin = at.rank_at[t];
      sh.rank_end = at.rank_at[t + 1];
    }
  }

  /// Each share's ghosts (the ranks outside its own its pairs reach), its rows and the rows its
  /// pairs' bodies have in it.
  void find_ghosts(std::size_t nb) {
    constexpr std::uint32_t none = 0xffffffffU;
    std::vector<std::uint32_t> slot(nb, none);
    ghost_rank_.clear();
    std::size_t row = 0;
    for (Share& sh : shares_) {
      sh.ghost_begin = ghost_rank_.size();
      auto outside = [&sh](std::uint32_t r) { return r < sh.rank_begin || r >= sh.rank_end; };
      for (std::size_t p = sh.pair_begin; p < sh.pair_end; ++p)
        for (const std::uint32_t r : {pair_row_[p].a, pair_row_[p].b})
          if (outside(r) && slot[r] == none) {
            slot[r] = 0;  // seen; its row is set below
            ghost_rank_.push_back(r);
          }
      sh.ghost_end = ghost_rank_.size();
      const auto g0 = static_cast<std::ptrdiff_t>(sh.ghost_begin);
      std::sort(ghost_rank_.begin() + g0, ghost_rank_.end());
      for (std::size_t g = sh.ghost_begin; g < sh.ghost_end; ++g)
        slot[ghost_rank_[g]] = static_cast<std::uint32_t>(sh.own() + g - sh.ghost_begin);
      auto local = [&](std::uint32_t r) { return outside(r) ? slot[r] : r - sh.rank_begin; };
      for (std::size_t p = sh.pair_begin; p < sh.pair_end; ++p)
        pair_row_[p] = {local(pair_row_[p].a), local(pair_row_[p].b)};
      for (std::size_t g = sh.ghost_begin; g < sh.ghost_end; ++g) slot[ghost_rank_[g]] = none;
      sh.row = row;
      row += (sh.rows() + share_align) / share_align * share_align;
    }
    state_.resize(row);
    acc_.resize(6 * row);
  }

  /// A share's records: its own bodies' in rank order, then its ghosts'.
  void pack(const Bodies& B, const Spheres& S, const Share& sh) {
    Record* st = state_.data() + sh.row;
    for (std::uint32_t r = sh.rank_begin; r < sh.rank_end; ++r)
      pack_body(B, S, body_of_rank_[r], st[r - sh.rank_begin]);
    st += sh.own();
    for (std::size_t g = sh.ghost_begin; g < sh.ghost_end; ++g)
      pack_body(B, S, body_of_rank_[ghost_rank_[g]], st[g - sh.ghost_begin]);
  }
  [[gnu::always_inline]] static void pack_body(const Bodies& B, const Spheres& S, std::size_t i,
                                               Record& q) noexcept {
    q.x = B.x[i];
    q.y = B.y[i];
    q.z = B.z[i];
    q.vx = B.vx[i];
    q.vy = B.vy[i];
    q.vz = B.vz[i];
    q.wx = B.wx[i];
    q.wy = B.wy[i];
    q.wz = B.wz[i];
    q.r = B.clumps ? 0.0 : S.radius[i];
  }
  /// A clump scene's sphere records (inside a parallel region: each thread a share of them).
  void pack_offsets(const Spheres& S) {
    const auto ns = static_cast<std::int64_t>(S.size());
    SphereRecord* so = offsets_.data();
#pragma omp for schedule(static) nowait
    for (std::int64_t ss = 0; ss < ns; ++ss) {
      const auto s = static_cast<std::size_t>(ss);
      SphereRecord& q = so[sphere_rank_[s]];
      q.ox = S.ox[s];
      q.oy = S.oy[s];
      q.oz = S.oz[s];
      q.r = S.radius[s];
    }
  }
  /// The net force and torque of share u's own bodies of the ranks `ranks` into the bodies: its
  /// rows, then the other shares' ghost rows of them in share order (every share's pairs walked).
  /// A body's sum is the same whichever thread takes it.
  void unpack(Bodies& B, std::size_t u, const ThreadRange& ranks) {
    const Share& sh = shares_[u];
    const auto r0 = static_cast<std::uint32_t>(std::max<std::size_t>(sh.rank_begin, ranks.begin));
    const auto r1 = static_cast<std::uint32_t>(std::min<std::size_t>(sh.rank_end, ranks.end));
    if (r0 >= r1) return;
    const double* acc = acc_.data();
    double* const f[6] = {B.fx.data(), B.fy.data(), B.fz.data(),
                          B.tx.data(), B.ty.data(), B.tz.data()};
    for (std::uint32_t r = r0; r < r1; ++r) {
      const std::size_t i = body_of_rank_[r];
      const double* a = acc + 6 * (sh.row + r - sh.rank_begin);
      for (std::size_t k = 0; k < 6; ++k) f[k][i] = a[k];
    }
    for (const Share& o : shares_) {
      if (&o == &sh || o.ghost_begin == o.ghost_end) continue;
      const std::uint32_t* g0 = ghost_rank_.data() + o.ghost_begin;
      const std::uint32_t* g1 = ghost_rank_.data() + o.ghost_end;
      const std::uint32_t* from = std::lower_bound(g0, g1, r0);
      const std::uint32_t* to = std::lower_bound(from, g1, r1);
      for (const std::uint32_t* g = from; g < to; ++g) {
        const std::size_t i = body_of_rank_[*g];
        const double* a = acc + 6 * (o.row + o.own() + static_cast<std::size_t>(g - g0));
        for (std::size_t k = 0; k < 6; ++k) f[k][i] += a[k];
      }
    }
  }

  /// What the law needs of one pair, read from the records.
  template <bool Clumps>
  [[gnu::always_inline]] PairKinematics kinematics(const Context& cx, const Contact& c,
                                                   std::size_t p, const Record* rec,
                                                   double (&oa)[3],
                                                   double (&ob)[3]) const noexcept {
    const PairRank& q = pair_row_[p];
    const Record& A = rec[q.a];
    const Record& Bq = rec[q.b];
    PairKinematics k;
    k.branch = contact_branch(c, {A.x, A.y, A.z}, {Bq.x, Bq.y, Bq.z}, cx.L);
    if constexpr (Clumps) {
      const PairRank& qs = pair_sphere_rank_[p];
      const SphereRecord& sa = offsets_[qs.a];
      const SphereRecord& sb = offsets_[qs.b];
      oa[0] = sa.ox, oa[1] = sa.oy, oa[2] = sa.oz;
      ob[0] = sb.ox, ob[1] = sb.oy, ob[2] = sb.oz;
      k.offset_a = oa;
      k.offset_b = ob;
      k.radius_a = sa.r;
      k.radius_b = sb.r;
    } else {
      k.radius_a = A.r;
      k.radius_b = Bq.r;
    }
    k.velocity_a = {A.vx, A.vy, A.vz};
    k.spin_a = {A.wx, A.wy, A.wz};
    k.velocity_b = {Bq.vx, Bq.vy, Bq.vz};
    k.spin_b = {Bq.wx, Bq.wy, Bq.wz};
    k.strain_rate = cx.ed;
    return k;
  }

  /// A touching pair's share: the stress, stiffness and overlap sums in the order of
  /// compute_forces, then the force and torque on both bodies as gather takes them.
  [[gnu::always_inline]] static void add_pair(const Contact& c, const Vector3& D, double ra,
                                              double rb, const double* oa, const double* ob,
                                              double kn, double kt, const PairRank& q, double* acc,
                                              Partial& part) noexcept {
    const Vector3 F = {-c.fn * c.n[0] + c.ft[0], -c.fn * c.n[1] + c.ft[1],
                       -c.fn * c.n[2] + c.ft[2]};
    double* s = part.s;
    s[0] -= F[0] * D[0];
    s[1] -= F[0] * D[1];
    s[2] -= F[0] * D[2];
    s[3] -= F[1] * D[0];
    s[4] -= F[1] * D[1];
    s[5] -= F[1] * D[2];
    s[6] -= F[2] * D[0];
    s[7] -= F[2] * D[1];
    s[8] -= F[2] * D[2];
    part.c[0] += kn * c.n[0] * c.n[0] * D[0] * D[0];
    part.c[1] += kn * c.n[1] * c.n[1] * D[1] * D[1];
    part.c[2] += kn * c.n[2] * c.n[2] * D[2] * D[2];
    part.kmax = std::max(part.kmax, kn);
    part.ktmax = std::max(part.ktmax, kt);
    part.ovl = std::max(part.ovl, c.delta / std::min(ra, rb));
    if (!(c.delta > 0.0)) return;  // as gather: no force on the bodies at a zero overlap
    const ContactAction on_a = contact_action(c, false, ra, oa);
    const ContactAction on_b = contact_action(c, true, rb, ob);
    add_action(on_a, acc + 6 * static_cast<std::size_t>(q.a));
    add_action(on_b, acc + 6 * static_cast<std::size_t>(q.b));
  }
  [[gnu::always_inline]] static void add_action(const ContactAction& act, double* o) noexcept {
    const Vector3& f = act.force;
    const Vector3& a = act.arm;
    o[0] += f[0];
    o[1] += f[1];
    o[2] += f[2];
    o[3] += a[1] * f[2] - a[2] * f[1];
    o[4] += a[2] * f[0] - a[0] * f[2];
    o[5] += a[0] * f[1] - a[1] * f[0];
  }

  /// The pairs [p0, p1): the law, the contact state, the sums and the body forces.
  template <bool Clumps>
  void pair_range(const Context& cx, Contact* P, std::size_t p0, std::size_t p1, const Rows& rows,
                  Partial& part) const {
    std::size_t p = p0;
#ifdef GAPSTIFF_DEM_AVX2
    if (vectorised()) p = four_pair_range<Clumps>(cx, P, p0, p1, rows, part);
#endif
    for (; p < p1; ++p) scalar_pair<Clumps>(cx, P, p, rows, part);
  }

  /// Pair p by the scalar law: its state, and its sums and body forces where it touches.
  template <bool Clumps>
  [[gnu::always_inline]] void scalar_pair(const Context& cx, Contact* P, std::size_t p,
                                          const Rows& rows, Partial& part) const {
    Contact& c = P[p];
    double oa[3], ob[3];
    const PairKinematics k = kinematics<Clumps>(cx, c, p, rows.rec, oa, ob);
    const PairForce f = cx.law.update_contact(k, cx.h, c);
    if (f.touching)
      add_pair(c, k.branch, k.radius_a, k.radius_b, k.offset_a, k.offset_b, f.stiffness.kn,
               f.stiffness.kt, pair_row_[p], rows.acc, part);
  }

  /// What the law takes first of a touching pair, found by the first test: |d|, 1 / |d| and
  /// R* = ra rb / rs (the operations of ContactLaw::update_contact).
  struct Lead {
    double dist, inv, Rs;
  };
  /// Whether pair p is apart, by the scalar law's first test (ContactLaw::separation). Writes
  /// its overlap rs - |d| (a touching pair's is written again by the law) and, if it is apart,
  /// clears its force and history as the law does; `lead` gets the pair's Lead. Without a branch
  /// on the outcome: whether a pair touches follows no pattern the CPU could predict.
  template <bool Clumps>
  [[gnu::always_inline]] bool pair_apart(const Context& cx, Contact& c, std::size_t p,
                                         const Record* rec, Lead& lead) const noexcept {
    double oa[3], ob[3];
    const PairKinematics k = kinematics<Clumps>(cx, c, p, rec, oa, ob);
    const ContactLaw::Separation sep = ContactLaw::separation(k);
    const bool away = sep.d2 >= sep.rs * sep.rs;
    lead.dist = std::sqrt(sep.d2);
    lead.inv = 1.0 / lead.dist;
    lead.Rs = k.radius_a * k.radius_b / sep.rs;
    c.delta = sep.rs - lead.dist;
    if (away & ContactLaw::holds_force(c)) ContactLaw::clear_force(c);  // a contact just broken
    return away;
  }

#ifdef GAPSTIFF_DEM_AVX2
  using v4 = simd::v4;
  using m4 = simd::m4;

  /// The four-pair law's sums of add_pair, one per lane.
  struct LaneSums {
    v4 stress[9], axis[3], kmax, ktmax, ovl;
  };
  static constexpr std::size_t block_pairs = 256;  ///< pairs sorted into apart and touching at once

  // The lanes load and store a contact's state as eight doubles in a row (delta, fn, n, ft) and
  // its image shift with the sliding flag as four bytes.
  static_assert(offsetof(Contact, fn) == offsetof(Contact, delta) + 8 &&
                    offsetof(Contact, n) == offsetof(Contact, delta) + 16 &&
                    offsetof(Contact, ft) == offsetof(Contact, delta) + 40,
                "delta, fn, n and ft follow each other");
  static_assert(offsetof(Contact, sliding) == offsetof(Contact, shift) + 3,
                "the sliding flag follows the shift");
  static_assert(offsetof(Record, r) == 3 * sizeof(double) &&
                    offsetof(Record, vx) == 4 * sizeof(double),
                "a record is centre, radius, velocity, spin");
  static_assert(offsetof(SphereRecord, r) == 3 * sizeof(double), "an offset record ends in r");

  /// The eight doubles of a contact's state: delta, fn, n[0..3), ft[0..3).
  [[gnu::always_inline]] static double* contact_state(Contact& c) noexcept {
    return reinterpret_cast<double*>(reinterpret_cast<unsigned char*>(&c) +
                                     offsetof(Contact, delta));
  }

  /// Pair j's two doubles p[j][at], p[j][at + 1], as lane j of `first` and of `second`.
  [[gnu::always_inline]] __attribute__((target("avx2"))) static void load_lanes(
      const double* const (&p)[4], std::size_t at, v4& first, v4& second) noexcept {
    const __m256d even = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[0] + at)),
                                              _mm_loadu_pd(p[2] + at), 1);
    const __m256d odd = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[1] + at)),
                                             _mm_loadu_pd(p[3] + at), 1);
    first = _mm256_unpacklo_pd(even, odd);
    second = _mm256_unpackhi_pd(even, odd);
  }
  /// Lane j of two vectors side by side: lanes 0 and 2 in `even`, 1 and 3 in `odd`.
  struct LanePairs {
    __m256d even, odd;
  };
  [[gnu::always_inline]] __attribute__((target("avx2"))) static LanePairs side_by_side(
      v4 first, v4 second) noexcept {
    return {_mm256_unpacklo_pd(first, second), _mm256_unpackhi_pd(first, second)};
  }
  [[gnu::always_inline]] __attribute__((target("avx2"))) static __m128d lane(const LanePairs& x,
                                                                             int j) noexcept {
    const __m256d v = (j & 1) != 0 ? x.odd : x.even;
    return (j & 2) != 0 ? _mm256_extractf128_pd(v, 1) : _mm256_castpd256_pd128(v);
  }

  /// Four pairs as the lanes see them: their contacts, their bodies' ranks and records.
  struct FourPairs {
    Contact* c[4];
    PairRank q[4];
    const double* A[4];
    const double* B[4];
  };
  [[nodiscard, gnu::always_inline]] FourPairs lanes_of(Contact* P, const std::size_t (&pj)[4],
                                                       const Record* rec) const noexcept {
    FourPairs l;
    for (std::size_t j = 0; j < 4; ++j) {
      l.c[j] = P + pj[j];
      l.q[j] = pair_row_[pj[j]];
      l.A[j] = &rec[l.q[j].a].x;
      l.B[j] = &rec[l.q[j].b].x;
    }
    return l;
  }

  /// The four pairs' geometry: the branches D (contact_branch), the sphere centres' separations
  /// d (ContactLaw::separation), the radii and, with clumps, the spheres' offsets.
  struct LaneGeometry {
    v4 D[3], d[3], ra, rb, oa[3], ob[3];
  };
  template <bool Clumps>
  [[nodiscard, gnu::always_inline]] __attribute__((target("avx2"))) LaneGeometry lane_geometry(
      const Context& cx, const FourPairs& l, const std::size_t (&pj)[4]) const noexcept {
    LaneGeometry g;
    v4 xa[3], xb[3];
    load_lanes(l.A, 0, xa[0], xa[1]);
    load_lanes(l.A, 2, xa[2], g.ra);
    load_lanes(l.B, 0, xb[0], xb[1]);
    load_lanes(l.B, 2, xb[2], g.rb);
    std::int32_t w[4];  // the shift's three bytes, then the sliding flag
    for (std::size_t j = 0; j < 4; ++j)
      std::memcpy(&w[j], reinterpret_cast<const unsigned char*>(l.c[j]) + offsetof(Contact, shift),
                  sizeof w[j]);
    const __m128i sw = _mm_set_epi32(w[3], w[2], w[1], w[0]);
    const v4 shift[3] = {_mm256_cvtepi32_pd(_mm_srai_epi32(_mm_slli_epi32(sw, 24), 24)),
                         _mm256_cvtepi32_pd(_mm_srai_epi32(_mm_slli_epi32(sw, 16), 24)),
                         _mm256_cvtepi32_pd(_mm_srai_epi32(_mm_slli_epi32(sw, 8), 24))};
    for (std::size_t k = 0; k < 3; ++k) g.D[k] = xb[k] + shift[k] * cx.L[k] - xa[k];
    if constexpr (Clumps) {
      const double *sa[4], *sb[4];
      for (std::size_t j = 0; j < 4; ++j) {
        const PairRank& qs = pair_sphere_rank_[pj[j]];
        sa[j] = &offsets_[qs.a].ox;
        sb[j] = &offsets_[qs.b].ox;
      }
      load_lanes(sa, 0, g.oa[0], g.oa[1]);
      load_lanes(sa, 2, g.oa[2], g.ra);
      load_lanes(sb, 0, g.ob[0], g.ob[1]);
      load_lanes(sb, 2, g.ob[2], g.rb);
      for (std::size_t k = 0; k < 3; ++k) g.d[k] = g.D[k] + g.ob[k] - g.oa[k];
    } else {
      for (std::size_t k = 0; k < 3; ++k) g.d[k] = g.D[k];
    }
    return g;
  }

  /// The Lead of four pairs, a lane each.
  struct LaneLead {
    v4 dist, inv, Rs;
  };
  /// A block's touching pairs waiting for the four-pair law, with their Lead.
  struct Waiting {
    std::size_t pair[block_pairs + 3];
    double dist[block_pairs + 3], inv[block_pairs + 3], Rs[block_pairs + 3];
    std::size_t count = 0;
    /// Writes pair p in the next place and keeps it there if it touches (no branch on that).
    [[gnu::always_inline]] void offer(std::size_t p, const Lead& lead, bool touches) noexcept {
      pair[count] = p;
      dist[count] = lead.dist;
      inv[count] = lead.inv;
      Rs[count] = lead.Rs;
      count += touches ? std::size_t{1} : std::size_t{0};
    }
    /// The Lead of the four pairs from place k.
    [[nodiscard, gnu::always_inline]] __attribute__((target("avx2"))) LaneLead lanes(
        std::size_t k) const noexcept {
      return {_mm256_loadu_pd(dist + k), _mm256_loadu_pd(inv + k), _mm256_loadu_pd(Rs + k)};
    }
    /// Drops the first k (the law has taken them); the rest move to the front.
    void drop(std::size_t k) noexcept {
      for (double* a : {dist, inv, Rs}) std::copy(a + k, a + count, a);
      std::copy(pair + k, pair + count, pair);
      count -= k;
    }
  };
  /// pair_apart for the pairs p .. p+3 at once: their overlaps, and the contacts among them
  /// just broken cleared, and their Lead. Returns the touching ones as bits (pair p + j at bit j).
  template <bool Clumps>
  [[gnu::always_inline]] __attribute__((target("avx2"))) unsigned four_apart(
      const Context& cx, Contact* P, std::size_t p, const Record* rec,
      LaneLead& lead) const noexcept {
    const std::size_t pj[4] = {p, p + 1, p + 2, p + 3};
    const FourPairs l = lanes_of(P, pj, rec);
    const LaneGeometry g = lane_geometry<Clumps>(cx, l, pj);
    const v4 rs = g.ra + g.rb;
    const v4 d2 = g.d[0] * g.d[0] + g.d[1] * g.d[1] + g.d[2] * g.d[2];
    lead.dist = _mm256_sqrt_pd(d2);
    lead.inv = 1.0 / lead.dist;
    lead.Rs = g.ra * g.rb / rs;
    const v4 delta = rs - lead.dist;
    const auto apart =
        static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, rs * rs, _CMP_GE_OQ)));
    unsigned broken = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      l.c[j]->delta = delta[j];
      broken |= static_cast<unsigned>(ContactLaw::holds_force(*l.c[j])) << j;
    }
    broken &= apart;
    if (broken != 0)
      for (std::size_t j = 0; j < 4; ++j)
        if ((broken >> j) & 1u) ContactLaw::clear_force(*l.c[j]);
    return ~apart & 0xFu;
  }

  /// The pairs [p0, p1) in blocks of block_pairs. In a block, the pairs apart get their state at
  /// once (four_apart, the scalar law's first test four pairs at a time); the touching ones then
  /// take the four-pair law four at a time, in pair order, the last of a block waiting for the
  /// next block's. The first test hands each touching pair's Lead on to the law, so that the
  /// square root and divisions it begins with are off the law's chain of dependent operations.
  /// The last touching pairs of the range (fewer than four) take the scalar law. Returns p1.
  template <bool Clumps>
  __attribute__((target("avx2"))) std::size_t four_pair_range(const Context& cx, Contact* P,
                                                              std::size_t p0, std::size_t p1,
                                                              const Rows& rows,
                                                              Partial& part) const {
    LaneSums sums{};
    Waiting waiting;
    for (std::size_t b0 = p0; b0 < p1; b0 += block_pairs) {
      const std::size_t b1 = std::min(p1, b0 + block_pairs);
      std::size_t p = b0;
      for (; p + 4 <= b1; p += 4) {
        for (std::size_t j = 0; j < 4; ++j)
          if (p + j + prefetch_distance < p1) {
            const PairRank& ahead = pair_row_[p + j + prefetch_distance];
            __builtin_prefetch(rows.rec + ahead.b);
            __builtin_prefetch(rows.acc + 6 * static_cast<std::size_t>(ahead.b));
          }
        if (p + contact_prefetch + 4 <= p1) {
          const auto* ahead = reinterpret_cast<const char*>(P + p + contact_prefetch);
          for (std::size_t k = 0; k < 4 * sizeof(Contact); k += 64)
            __builtin_prefetch(ahead + k, 1);
        }
        LaneLead lead;
        const unsigned touch = four_apart<Clumps>(cx, P, p, rows.rec, lead);
        for (std::size_t j = 0; j < 4; ++j)
          waiting.offer(p + j, Lead{lead.dist[j], lead.inv[j], lead.Rs[j]},
                        ((touch >> j) & 1u) != 0);
      }
      for (; p < b1; ++p) {
        Lead lead;
        const bool away = pair_apart<Clumps>(cx, P[p], p, rows.rec, lead);
        waiting.offer(p, lead, !away);
      }
      std::size_t k = 0;
      for (; k + 4 <= waiting.count; k += 4)
        four_pairs<Clumps>(cx, P, waiting.pair + k, waiting.lanes(k), rows, sums);
      waiting.drop(k);
    }
    for (std::size_t k = 0; k < waiting.count; ++k)
      scalar_pair<Clumps>(cx, P, waiting.pair[k], rows, part);
    for (int j = 0; j < 4; ++j) {  // the lanes' sums, in lane order
      for (std::size_t k = 0; k < 9; ++k) part.s[k] += sums.stress[k][j];
      for (std::size_t k = 0; k < 3; ++k) part.c[k] += sums.axis[k][j];
      part.kmax = std::max(part.kmax, sums.kmax[j]);
      part.ktmax = std::max(part.ktmax, sums.ktmax[j]);
      part.ovl = std::max(part.ovl, sums.ovl[j]);
    }
    return p1;
  }

  /// ContactLaw::update_contact for the four touching pairs ix[0..4) at once (AVX2; four_apart
  /// has settled the pairs apart and found their Lead), the same operations in the same order;
  /// then each pair's state, sums and body forces in pair order.
  template <bool Clumps>
  [[gnu::always_inline]] __attribute__((target("avx2"))) void four_pairs(
      const Context& cx, Contact* P, const std::size_t* ix, const LaneLead& lead, const Rows& rows,
      LaneSums& sums) const {
    const double knr = cx.law.normal_per_root(), ktr = cx.law.tangential_per_root();
    const double mu = cx.law.friction(), h = cx.h;
    const std::size_t pj[4] = {ix[0], ix[1], ix[2], ix[3]};
    const FourPairs l = lanes_of(P, pj, rows.rec);
    const LaneGeometry g = lane_geometry<Clumps>(cx, l, pj);
    const v4(&D)[3] = g.D;
    const v4(&d)[3] = g.d;
    const v4 &ra = g.ra, &rb = g.rb;
    v4 va[3], wa[3], vb[3], wb[3], t[3], n2;
    load_lanes(l.A, 4, va[0], va[1]);
    load_lanes(l.A, 6, va[2], wa[0]);
    load_lanes(l.A, 8, wa[1], wa[2]);
    load_lanes(l.B, 4, vb[0], vb[1]);
    load_lanes(l.B, 6, vb[2], wb[0]);
    load_lanes(l.B, 8, wb[1], wb[2]);
    double* cs[4];
    const double* cr[4];
    for (std::size_t j = 0; j < 4; ++j) cr[j] = cs[j] = contact_state(*l.c[j]);
    load_lanes(cr, 4, n2, t[0]);
    load_lanes(cr, 6, t[1], t[2]);
    const v4 rs = ra + rb;
    const v4 delta = rs - lead.dist;
    const v4 n[3] = {d[0] * lead.inv, d[1] * lead.inv, d[2] * lead.inv};
    const v4 sq = _mm256_sqrt_pd(lead.Rs * delta);
    const v4 kn = knr * sq, kt = ktr * sq;
    const v4 fn = kn * delta * (2.0 / 3.0);
    const v4 la = ra - 0.5 * delta, lb = -(rb - 0.5 * delta);
    v4 arm_a[3], arm_b[3];
    for (std::size_t q = 0; q < 3; ++q) {
      if constexpr (Clumps) {
        arm_a[q] = g.oa[q] + la * n[q];
        arm_b[q] = g.ob[q] + lb * n[q];
      } else {
        arm_a[q] = la * n[q];
        arm_b[q] = lb * n[q];
      }
    }
    v4 vr[3];
    {
      const v4 pa[3] = {va[0] + wa[1] * arm_a[2] - wa[2] * arm_a[1],
                        va[1] + wa[2] * arm_a[0] - wa[0] * arm_a[2],
                        va[2] + wa[0] * arm_a[1] - wa[1] * arm_a[0]};
      const v4 pb[3] = {vb[0] + wb[1] * arm_b[2] - wb[2] * arm_b[1],
                        vb[1] + wb[2] * arm_b[0] - wb[0] * arm_b[2],
                        vb[2] + wb[0] * arm_b[1] - wb[1] * arm_b[0]};
      for (std::size_t q = 0; q < 3; ++q) vr[q] = pb[q] - pa[q] + cx.ed[q] * D[q];
    }
    const v4 vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
    {  // the tangential force into the new tangent plane, its magnitude kept
      const v4 t2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
      const v4 tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
      v4 u[3];
      for (std::size_t q = 0; q < 3; ++q) u[q] = t[q] - tn * n[q];
      const v4 u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
      const v4 s = _mm256_sqrt_pd(t2 / u2);
      const v4 zero = {0.0, 0.0, 0.0, 0.0};
      const m4 turn = t2 > zero, scale = u2 > zero;
      for (std::size_t q = 0; q < 3; ++q) t[q] = turn ? (scale ? u[q] * s : u[q]) : t[q];
    }
    for (std::size_t q = 0; q < 3; ++q) t[q] += kt * (vr[q] - vn * n[q]) * h;
    const v4 cap = mu * fn;
    const v4 f2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    const m4 sliding = f2 > cap * cap;
    const auto slides = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(sliding)));
    if (slides != 0) {  // mostly none of the four in a packing at rest: then t is kept as it is
      const v4 nought = {0.0, 0.0, 0.0, 0.0};
      const v4 s = f2 > nought ? cap / _mm256_sqrt_pd(f2) : nought;
      for (v4& tq : t) tq = sliding ? tq * s : tq;
    }
    // the force on a, the torques on both bodies (the arms of contact_action), the sums
    const v4 zero = {0.0, 0.0, 0.0, 0.0};
    const m4 pushing = delta > zero;
    v4 F[3], Fb[3], Ta[3], Tb[3];
    for (std::size_t q = 0; q < 3; ++q) {
      F[q] = (-fn) * n[q] + t[q];
      Fb[q] = -1.0 * F[q];
    }
    Ta[0] = arm_a[1] * F[2] - arm_a[2] * F[1];
    Ta[1] = arm_a[2] * F[0] - arm_a[0] * F[2];
    Ta[2] = arm_a[0] * F[1] - arm_a[1] * F[0];
    Tb[0] = arm_b[1] * Fb[2] - arm_b[2] * Fb[1];
    Tb[1] = arm_b[2] * Fb[0] - arm_b[0] * Fb[2];
    Tb[2] = arm_b[0] * Fb[1] - arm_b[1] * Fb[0];
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t q = 0; q < 3; ++q) sums.stress[3 * r + q] -= F[r] * D[q];
    for (std::size_t q = 0; q < 3; ++q) sums.axis[q] += kn * n[q] * n[q] * D[q] * D[q];
    const v4 ov = delta / (ra < rb ? ra : rb);
    sums.kmax = sums.kmax < kn ? kn : sums.kmax;
    sums.ktmax = sums.ktmax < kt ? kt : sums.ktmax;
    sums.ovl = sums.ovl < ov ? ov : sums.ovl;
    // the contact state, then the forces and torques on both bodies, lane by lane in pair order
    const LanePairs state[4] = {side_by_side(delta, fn), side_by_side(n[0], n[1]),
                                side_by_side(n[2], t[0]), side_by_side(t[1], t[2])};
    const auto pushes = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(pushing)));
    const LanePairs on_a[3] = {side_by_side(F[0], F[1]), side_by_side(F[2], Ta[0]),
                               side_by_side(Ta[1], Ta[2])};
    const LanePairs on_b[3] = {side_by_side(Fb[0], Fb[1]), side_by_side(Fb[2], Tb[0]),
                               side_by_side(Tb[1], Tb[2])};
#pragma GCC unroll 4
    for (int j = 0; j < 4; ++j) {
      const auto u = static_cast<std::size_t>(j);
      for (std::size_t k = 0; k < 4; ++k) _mm_storeu_pd(cs[u] + 2 * k, lane(state[k], j));
      l.c[u]->sliding = static_cast<std::uint8_t>((slides >> u) & 1u);
      if (((pushes >> u) & 1u) == 0) continue;
      double* fa = rows.acc + 6 * static_cast<std::size_t>(l.q[u].a);
      double* fb = rows.acc + 6 * static_cast<std::size_t>(l.q[u].b);
      for (std::size_t k = 0; k < 3; ++k)
        _mm_storeu_pd(fa + 2 * k, _mm_add_pd(_mm_loadu_pd(fa + 2 * k), lane(on_a[k], j)));
      for (std::size_t k = 0; k < 3; ++k)
        _mm_storeu_pd(fb + 2 * k, _mm_add_pd(_mm_loadu_pd(fb + 2 * k), lane(on_b[k], j)));
    }
  }
#endif

  std::vector<Record> state_;
  std::vector<SphereRecord> offsets_;
  std::vector<double> acc_;
  std::vector<PairRank> pair_row_, pair_sphere_rank_;
  std::vector<std::uint32_t> sphere_rank_, body_of_rank_, ghost_rank_;
  std::vector<Share> shares_;
  std::vector<Partial> parts_;
  std::uint64_t revision_ = 0;
  const Contact* pairs_at_ = nullptr;
  std::size_t sphere_count_ = 0;
  bool clumps_ = false;
};

}  // namespace gapstiff::dem
