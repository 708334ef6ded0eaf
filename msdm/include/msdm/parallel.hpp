#pragma once
// Thread-count-independent parallel loops and reductions.
//
// A run must be bit-identical for any number of threads. Loops whose iterations write only
// their own index are safe under any schedule; sums are not, because floating-point addition
// is not associative. deterministic_sum() therefore splits the range into blocks of a fixed
// size (independent of the thread count), sums each block in index order and then adds the
// block sums in order.

#include <cstddef>
#include <vector>

namespace msdm {

int max_threads();
void set_threads(int n);

template <class Body> void parallel_for(std::size_t n, Body&& body) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    body(i);
}

inline constexpr std::size_t kReductionBlock = 4096;

template <class Term> double deterministic_sum(std::size_t n, Term&& term) {
  const std::size_t nblocks = (n + kReductionBlock - 1) / kReductionBlock;
  std::vector<double> partial(nblocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nblocks; ++b) {
    const std::size_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
    double s = 0.0;
    for (std::size_t i = b * kReductionBlock; i < end; ++i)
      s += term(i);
    partial[b] = s;
  }
  double total = 0.0;
  for (double p : partial)
    total += p;
  return total;
}

template <class Term> double deterministic_max(std::size_t n, Term&& term) {
  const std::size_t nblocks = (n + kReductionBlock - 1) / kReductionBlock;
  std::vector<double> partial(nblocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nblocks; ++b) {
    const std::size_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
    double m = 0.0;
    for (std::size_t i = b * kReductionBlock; i < end; ++i) {
      const double v = term(i);
      m = v > m ? v : m;
    }
    partial[b] = m;
  }
  double m = 0.0;
  for (double p : partial)
    m = p > m ? p : m;
  return m;
}

} // namespace msdm
