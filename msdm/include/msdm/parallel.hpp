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
// Whether the caller runs inside an active parallel region: there a loop runs on the calling
// thread (a nested region would be a team of one, with its set-up cost and nothing gained).
bool in_parallel();
void set_threads(int n);

// Loops too short to pay for waking a thread team run on the calling thread (a team that spins
// at a barrier on a busy machine costs more than the loop).
inline constexpr std::size_t kParallelMin = 1024;

// Whether a loop of 'units' independent pieces (with at least 'min_units' worth sharing) opens
// a parallel region. A region with if(false), or with a team of one, still costs libgomp a team
// set-up and a futex call: with dozens of small bodies per step that was about half of a
// rubber-wheel run. So the serial case calls the loop body directly, with no region at all.
// Every loop below gives the same bits on either path: its iterations write only their own
// indices and its sums are taken in a fixed order.
inline bool share_loop(std::size_t units, std::size_t min_units) {
  return units >= min_units && max_threads() > 1 && !in_parallel();
}

// body(i) for i in [0, n), shared among the threads when n >= min_units.
template <class Body> void shared_loop(std::size_t n, std::size_t min_units, Body&& body) {
  if (!share_loop(n, min_units)) {
    for (std::size_t i = 0; i < n; ++i)
      body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    body(i);
}

template <class Body> void parallel_for(std::size_t n, Body&& body) {
  shared_loop(n, kParallelMin, body);
}

inline constexpr std::size_t kReductionBlock = 4096;

// body(b) for b in [0, nblocks), shared among the threads when there are at least two blocks.
template <class Block> void parallel_blocks(std::size_t nblocks, Block&& body) {
  shared_loop(nblocks, 2, body);
}

// Calls chunk(b, e) on consecutive ranges of at most kChunk indices covering [begin, end),
// in parallel. Hot kernels take their arrays as __restrict parameters of 'chunk' so that
// the compiler vectorizes them (restrict is lost on pointers captured into OpenMP regions).
inline constexpr std::size_t kChunk = 2048;
template <class Chunk> void chunked_for(std::size_t begin, std::size_t end, Chunk&& chunk) {
  if (end <= begin)
    return;
  parallel_blocks((end - begin + kChunk - 1) / kChunk, [&](std::size_t k) {
    const std::size_t b = begin + k * kChunk;
    chunk(b, b + kChunk < end ? b + kChunk : end);
  });
}
// The same, summing the chunks' integer results (integer sums are exact in any order).
template <class Chunk>
std::size_t chunked_count(std::size_t begin, std::size_t end, Chunk&& chunk) {
  if (end <= begin)
    return 0;
  const std::size_t nchunks = (end - begin + kChunk - 1) / kChunk;
  std::size_t total = 0;
  if (!share_loop(nchunks, 2)) {
    for (std::size_t k = 0; k < nchunks; ++k) {
      const std::size_t b = begin + k * kChunk;
      total += chunk(b, b + kChunk < end ? b + kChunk : end);
    }
    return total;
  }
#pragma omp parallel for schedule(static) reduction(+ : total)
  for (std::size_t k = 0; k < nchunks; ++k) {
    const std::size_t b = begin + k * kChunk;
    total += chunk(b, b + kChunk < end ? b + kChunk : end);
  }
  return total;
}

// The same, the largest of the chunks' non-negative results (a maximum is exact in any order).
template <class Chunk> double chunked_max(std::size_t begin, std::size_t end, Chunk&& chunk) {
  if (end <= begin)
    return 0.0;
  const std::size_t nchunks = (end - begin + kChunk - 1) / kChunk;
  double largest = 0.0;
  if (!share_loop(nchunks, 2)) {
    for (std::size_t k = 0; k < nchunks; ++k) {
      const std::size_t b = begin + k * kChunk;
      const double v = chunk(b, b + kChunk < end ? b + kChunk : end);
      largest = v > largest ? v : largest;
    }
    return largest;
  }
#pragma omp parallel for schedule(static) reduction(max : largest)
  for (std::size_t k = 0; k < nchunks; ++k) {
    const std::size_t b = begin + k * kChunk;
    const double v = chunk(b, b + kChunk < end ? b + kChunk : end);
    largest = v > largest ? v : largest;
  }
  return largest;
}

template <class Term> double deterministic_sum(std::size_t n, Term&& term) {
  const std::size_t nblocks = (n + kReductionBlock - 1) / kReductionBlock;
  std::vector<double> partial(nblocks, 0.0);
  auto block = [&](std::size_t b) {
    const std::size_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
    double s = 0.0;
    for (std::size_t i = b * kReductionBlock; i < end; ++i)
      s += term(i);
    partial[b] = s;
  };
  parallel_blocks(nblocks, block);
  double total = 0.0;
  for (double p : partial)
    total += p;
  return total;
}

template <class Term> double deterministic_max(std::size_t n, Term&& term) {
  const std::size_t nblocks = (n + kReductionBlock - 1) / kReductionBlock;
  std::vector<double> partial(nblocks, 0.0);
  auto block = [&](std::size_t b) {
    const std::size_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
    double m = 0.0;
    for (std::size_t i = b * kReductionBlock; i < end; ++i) {
      const double v = term(i);
      m = v > m ? v : m;
    }
    partial[b] = m;
  };
  parallel_blocks(nblocks, block);
  double m = 0.0;
  for (double p : partial)
    m = p > m ? p : m;
  return m;
}

} // namespace msdm
