// Work split for one large run over OpenMP threads (numerics.threads). [0, n) is cut into
// `parts` contiguous ranges that depend on `parts` alone, never on how many threads the
// runtime actually grants, so a run's bits are a function of its spec. Built without OpenMP,
// the same parts run one after another and give the same bits.
#pragma once

#include <cstddef>

namespace wetsim {

struct PartRange {
  std::size_t begin, end;
};

// Part p of `parts` of [0, n).
inline PartRange part_range(std::size_t n, int parts, int p) {
  const std::size_t np = static_cast<std::size_t>(parts), pp = static_cast<std::size_t>(p);
  return {n * pp / np, n * (pp + 1) / np};
}

template <class F>
void for_parts(std::size_t n, int parts, F&& f) {
  if (parts <= 1) {
    f(0, std::size_t{0}, n);
    return;
  }
#pragma omp parallel for num_threads(parts) schedule(static, 1)
  for (int p = 0; p < parts; ++p) {
    const PartRange r = part_range(n, parts, p);
    f(p, r.begin, r.end);
  }
}

}  // namespace wetsim
