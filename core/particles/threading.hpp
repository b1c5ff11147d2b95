/// \file threading.hpp
/// How a loop runs (a property of the call, never of the data), and the
/// OpenMP thread count where a loop must cut its work into chunks itself.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

namespace reefsph {

enum class Threading { serial, openmp };

/// Threads an OpenMP parallel region would get here (1 without OpenMP).
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

}  // namespace reefsph
