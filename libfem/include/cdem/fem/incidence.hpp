#pragma once
// Point-to-element incidences as compressed rows: for each point, the entries 3 e + corner of the
// triangles that hold it, in element order. Every gather (forces, stresses onto nodes or particles)
// walks these rows, so its sums are taken in a fixed order on any number of threads.
#include <array>
#include <vector>

namespace cdem {

inline void corner_incidence(int points, const std::vector<std::array<int, 3>>& tri, std::vector<int>& start,
                             std::vector<int>& inc) {
  const int ne = static_cast<int>(tri.size());
  start.assign(points + 1, 0);
  for (const auto& t : tri)
    for (int k = 0; k < 3; ++k) ++start[t[k] + 1];
  for (int n = 0; n < points; ++n) start[n + 1] += start[n];
  inc.assign(3 * ne, 0);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int e = 0; e < ne; ++e)
    for (int k = 0; k < 3; ++k) inc[fill[tri[e][k]]++] = 3 * e + k;
}

}  // namespace cdem
