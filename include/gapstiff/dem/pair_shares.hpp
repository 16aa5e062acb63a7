/// @file
/// The threads' shares of a pair list stored in the order of its pairs' lower body ranks
/// (neighbors.hpp): about as many pairs each, cut where the lower rank changes, so that each
/// body has one share that owns it: packs its record and holds its force row, to which the other
/// shares' ghost rows of it are added (streamed_forces.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gapstiff::dem {

/// Share t: the pairs [pair_at[t], pair_at[t + 1]) and the bodies of ranks
/// [rank_at[t], rank_at[t + 1]), among which are the lower ranks of all its pairs.
struct PairShares {
  std::vector<std::size_t> pair_at;
  std::vector<std::uint32_t> rank_at;
  [[nodiscard]] std::size_t count() const noexcept {
    return pair_at.empty() ? 0 : pair_at.size() - 1;
  }
};

/// `shares` shares of np pairs over nb bodies; lower(p) is pair p's lower rank, not decreasing
/// in p.
template <class LowerRank>
[[nodiscard]] PairShares split_pairs(std::size_t np, std::size_t nb, std::size_t shares,
                                     LowerRank lower) {
  PairShares s;
  s.pair_at.assign(shares + 1, np);
  s.rank_at.assign(shares + 1, static_cast<std::uint32_t>(nb));
  s.pair_at[0] = 0;
  s.rank_at[0] = 0;
  for (std::size_t t = 1; t < shares; ++t) {
    std::size_t p = std::max(s.pair_at[t - 1], np * t / shares);
    while (p > 0 && p < np && lower(p) == lower(p - 1)) ++p;
    s.pair_at[t] = p;
    if (p < np) s.rank_at[t] = lower(p);
  }
  return s;
}

}  // namespace gapstiff::dem
