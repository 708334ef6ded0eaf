#include "msdm/parallel.hpp"

#include <omp.h>

namespace msdm {

int max_threads() {
  return omp_get_max_threads();
}
bool in_parallel() {
  return omp_in_parallel() != 0;
}
void set_threads(int n) {
  omp_set_num_threads(n);
}

} // namespace msdm
