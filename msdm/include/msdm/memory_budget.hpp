#pragma once
// What a case will need in memory, known before anything is allocated, so a size inside the
// documented ranges but beyond the machine is refused with the estimate (exit 2) instead of
// ending in std::bad_alloc, in `check` as in `run` (issue 19 #10).

#include "msdm/case_spec.hpp"
#include "msdm/g65_case.hpp"

#include <cstddef>
#include <string>

namespace msdm {

struct MemoryEstimate {
  std::size_t sites = 0;
  std::size_t bytes = 0; // peak resident bytes of one run
};

MemoryEstimate estimate_memory(const G65Case& c);
MemoryEstimate estimate_memory(const PressedSandCase& c);

// MemAvailable of /proc/meminfo (0 when unknown).
std::size_t available_memory_bytes();

// "8G", "512M", "1.5e9": bytes; throws InputError naming --max-memory otherwise.
std::size_t parse_memory_size(const std::string& text);

// Refuses (InputError, naming 'where' and the site count) when 'runs_at_once' runs of this
// estimate exceed 'limit_bytes' (0: the machine's available memory).
void check_memory(const MemoryEstimate& e, int runs_at_once, std::size_t limit_bytes,
                  const std::string& file);

} // namespace msdm
