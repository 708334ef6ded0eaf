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

// Loops too short to pay for waking a thread team run on the calling thread (a team that spins
// at a barrier on a busy machine costs more than the loop).
inline constexpr std::size_t kParallelMin = 1024;

template <class Body> void parallel_for(std::size_t n, Body&& body) {
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i)
    body(i);
}

inline constexpr std::size_t kReductionBlock = 4096;

// Calls chunk(b, e) on consecutive ranges of at most kChunk indices covering [begin, end),
// in parallel. Hot kernels take their arrays as __restrict parameters of 'chunk' so that
// the compiler vectorizes them (restrict is lost on pointers captured into OpenMP regions).
inline constexpr std::size_t kChunk = 2048;
template <class Chunk> void chunked_for(std::size_t begin, std::size_t end, Chunk&& chunk) {
  if (end <= begin)
    return;
  const std::size_t nchunks = (end - begin + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(static) if (nchunks > 1)
  for (std::size_t k = 0; k < nchunks; ++k) {
    const std::size_t b = begin + k * kChunk;
    chunk(b, b + kChunk < end ? b + kChunk : end);
  }
}
// The same, summing the chunks' integer results (integer sums are exact in any order).
template <class Chunk>
std::size_t chunked_count(std::size_t begin, std::size_t end, Chunk&& chunk) {
  if (end <= begin)
    return 0;
  const std::size_t nchunks = (end - begin + kChunk - 1) / kChunk;
  std::size_t total = 0;
#pragma omp parallel for schedule(static) reduction(+ : total) if (nchunks > 1)
  for (std::size_t k = 0; k < nchunks; ++k) {
    const std::size_t b = begin + k * kChunk;
    total += chunk(b, b + kChunk < end ? b + kChunk : end);
  }
  return total;
}

template <class Term> double deterministic_sum(std::size_t n, Term&& term) {
  const std::size_t nblocks = (n + kReductionBlock - 1) / kReductionBlock;
  std::vector<double> partial(nblocks, 0.0);
#pragma omp parallel for schedule(static) if (nblocks > 1)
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
#pragma omp parallel for schedule(static) if (nblocks > 1)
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
