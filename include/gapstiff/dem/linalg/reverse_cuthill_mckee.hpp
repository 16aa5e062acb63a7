/// @file
/// The reverse Cuthill-McKee ordering of a graph (Cuthill and McKee 1969; George 1971): a
/// breadth-first numbering from a vertex of least degree, neighbours by increasing degree, each
/// connected component in turn, reversed. Neighbours get near numbers, so a sweep over the rows of
/// a matrix with that graph reads the rows it has just written from cache.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gapstiff::dem::linalg {

/// The reverse Cuthill-McKee order of a graph of m vertices given by its edges (`pairs`, each a
/// pair of vertex numbers < m): `order[new] = old`.
template <class Pairs>
std::vector<std::uint32_t> reverse_cuthill_mckee(std::size_t m, const Pairs& pairs) {
  std::vector<std::uint32_t> ptr(m + 1, 0), adj(2 * pairs.size());
  for (const auto& p : pairs) {
    ++ptr[p[0] + 1];
    ++ptr[p[1] + 1];
  }
  for (std::size_t i = 0; i < m; ++i) ptr[i + 1] += ptr[i];
  std::vector<std::uint32_t> fill(ptr.begin(), ptr.end() - 1);
  for (const auto& p : pairs) {
    adj[fill[p[0]]++] = p[1];
    adj[fill[p[1]]++] = p[0];
  }
  auto degree = [&ptr](std::uint32_t i) { return ptr[i + 1] - ptr[i]; };
  // bodies by degree: each component starts from its unnumbered body of least degree
  std::vector<std::uint32_t> by_degree(m);
  for (std::size_t i = 0; i < m; ++i) by_degree[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(by_degree.begin(), by_degree.end(),
                   [&degree](std::uint32_t a, std::uint32_t b) { return degree(a) < degree(b); });
  std::vector<char> seen(m, 0);
  std::vector<std::uint32_t> order, next;
  order.reserve(m);
  for (const std::uint32_t start : by_degree) {
    if (seen[start]) continue;
    std::size_t head = order.size();
    order.push_back(start);
    seen[start] = 1;
    while (head < order.size()) {
      const std::uint32_t v = order[head++];
      next.clear();
      for (auto k = ptr[v]; k < ptr[v + 1]; ++k)
        if (!seen[adj[k]]) {
          seen[adj[k]] = 1;
          next.push_back(adj[k]);
        }
      std::sort(next.begin(), next.end(),
                [&degree](std::uint32_t a, std::uint32_t b) { return degree(a) < degree(b); });
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace gapstiff::dem::linalg
