#pragma once
// Deterministic parallel loops. Work is cut into chunks of a fixed size that does not depend on
// the thread count, each chunk is summed in order, and the chunk sums are added in order, so a
// reduction gives the same bits on 1 and 2 threads (docs/design.md "Threads").
#include <array>
#include <vector>

namespace cdem {

inline constexpr int kChunk = 2048;

inline int num_chunks(int n) { return (n + kChunk - 1) / kChunk; }

// Calls body(begin, end, sums) for each chunk, where sums is that chunk's K accumulators,
// in parallel; returns the K totals added chunk by chunk in order.
template <int K, class Body>
std::array<double, K> chunked_reduce(int n, Body&& body) {
  const int nc = num_chunks(n);
  std::vector<std::array<double, K>> part(nc);
#pragma omp parallel for schedule(static)
  for (int c = 0; c < nc; ++c) {
    part[c].fill(0.0);
    const int b = c * kChunk, e = b + kChunk < n ? b + kChunk : n;
    body(b, e, part[c]);
  }
  std::array<double, K> total{};
  for (const auto& p : part)
    for (int k = 0; k < K; ++k) total[k] += p[k];
  return total;
}

// Sets the OpenMP thread count (no-op without OpenMP); returns the count in force.
int set_threads(int n);

}  // namespace cdem
