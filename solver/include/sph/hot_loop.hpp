// The hot pair loops in a portable build. A pass's loop over its rows is compiled twice, for the
// x86-64 baseline and for x86-64-v3 (AVX2, FMA), and the loader picks the one this CPU runs (GCC
// function multi-versioning, an ifunc): the default build stays portable (SPH_NATIVE off) and
// loses little against -march=native. A native build (SPH_NATIVE) compiles the loop once.
#pragma once

#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SPH_NATIVE_BUILD)
#define SPH_HOT_LOOP __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SPH_HOT_LOOP
#endif

namespace sph {

// The rows a pass computes: [0, count), or, with a list, list[0 .. count). Multi-rate steps
// (simulation.hpp) compute one level's rows and the rows around them; every other pass runs
// over a range, which a size converts to.
struct RowSet {
  std::size_t count = 0;
  const std::uint32_t* list = nullptr;

  RowSet(std::size_t n) : count(n) {}  // NOLINT: a size is the range [0, n)
  RowSet(const std::uint32_t* rows, std::size_t n) : count(n), list(rows) {}
  std::size_t operator[](std::size_t k) const { return list ? list[k] : k; }
};

// This thread's share [lo, hi) of [0, n), as `omp parallel for schedule(static)` would split it.
inline void thread_rows(std::size_t n, std::size_t& lo, std::size_t& hi) {
  const auto nt = static_cast<std::size_t>(omp_get_num_threads());
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  lo = n * t / nt;
  hi = n * (t + 1) / nt;
}

// Calls rows(lo, hi) for each thread's share of [0, n) and sums what the calls return (when
// they return a count). The loop itself then lives in a function that can be multi-versioned
// (an OpenMP region's body cannot).
template <class Rows>
auto parallel_rows(std::size_t n, Rows&& rows) {
  if constexpr (std::is_void_v<std::invoke_result_t<Rows&, std::size_t, std::size_t>>) {
#pragma omp parallel
    {
      std::size_t lo = 0, hi = 0;
      thread_rows(n, lo, hi);
      rows(lo, hi);
    }
  } else {
    std::uint64_t total = 0;
#pragma omp parallel reduction(+ : total)
    {
      std::size_t lo = 0, hi = 0;
      thread_rows(n, lo, hi);
      total += rows(lo, hi);
    }
    return total;
  }
}

// The same for rows(lo, hi) that return a double: the largest of the returns.
template <class Rows>
double parallel_rows_max(std::size_t n, Rows&& rows) {
  double largest = 0.0;
#pragma omp parallel reduction(max : largest)
  {
    std::size_t lo = 0, hi = 0;
    thread_rows(n, lo, hi);
    const double here = rows(lo, hi);
    largest = here > largest ? here : largest;
  }
  return largest;
}

}  // namespace sph
