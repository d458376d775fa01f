#include "state/spatial_order.h"

#include <algorithm>

namespace wetsim {

std::vector<int> cell_order(const State& s, const Box& box, int nc) {
  const int n = static_cast<int>(s.size());
  const double inv_cell = nc / box.L();
  std::vector<int> cell(n), count(static_cast<std::size_t>(nc) * nc + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>(s.x[i] * inv_cell), nc - 1);
    const int cy = std::min(static_cast<int>(s.y[i] * inv_cell), nc - 1);
    cell[i] = cy * nc + cx;
    ++count[cell[i] + 1];
  }
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[count[cell[i]]++] = i;
  return perm;
}

namespace {

template <class T>
void apply(std::vector<T>& v, const std::vector<int>& perm) {
  if (v.empty()) return;
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < perm.size(); ++k) out[k] = v[perm[k]];
  v.swap(out);
}

}  // namespace

void permute_disks(State& s, const std::vector<int>& perm) {
  apply(s.id, perm);
  apply(s.species, perm);
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.field_fy, &s.ref_x, &s.ref_y}) {
    apply(*v, perm);
  }
  apply(s.image_x, perm);
  apply(s.image_y, perm);
  for (auto& g : s.gear_x) apply(g, perm);
  for (auto& g : s.gear_y) apply(g, perm);
}

}  // namespace wetsim
