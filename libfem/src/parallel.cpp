#include "cdem/fem/parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace cdem {

int set_threads(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
  return omp_get_max_threads();
#else
  (void)n;
  return 1;
#endif
}

}  // namespace cdem
