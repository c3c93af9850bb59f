// Plain reference for the 2D-table CCA: breadth-first flood fill over the same connectivity as
// the hardware (the modified 4-connected neighbourhood of thesis section 4.3.2 adds (x-1, y+1),
// i.e. the up-right pixel, and by symmetry the down-left one), plus bounding boxes.
// Written independently of the core: no raster-scan labels, no equivalence table.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

namespace zvp {
namespace cca2d_golden {

struct Box {
  unsigned min_row, max_row, min_col, max_col;
};

struct Result {
  std::vector<int> comp;   // per pixel: component index (0.., in order of first pixel), -1 = bg
  std::vector<Box> boxes;  // per component
};

inline Result flood_fill(const std::vector<uint8_t>& px, unsigned w, unsigned h) {
  static const int kDr[6] = {0, 0, -1, 1, -1, 1};
  static const int kDc[6] = {-1, 1, 0, 0, 1, -1};
  Result res;
  res.comp.assign(px.size(), -1);
  std::vector<size_t> queue;
  for (size_t seed = 0; seed < px.size(); ++seed) {
    if (!px[seed] || res.comp[seed] >= 0) continue;
    const int id = static_cast<int>(res.boxes.size());
    Box b{static_cast<unsigned>(seed / w), static_cast<unsigned>(seed / w),
          static_cast<unsigned>(seed % w), static_cast<unsigned>(seed % w)};
    queue.clear();
    queue.push_back(seed);
    res.comp[seed] = id;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int r = static_cast<int>(queue[q] / w), c = static_cast<int>(queue[q] % w);
      b.min_row = std::min(b.min_row, static_cast<unsigned>(r));
      b.max_row = std::max(b.max_row, static_cast<unsigned>(r));
      b.min_col = std::min(b.min_col, static_cast<unsigned>(c));
      b.max_col = std::max(b.max_col, static_cast<unsigned>(c));
      for (int k = 0; k < 6; ++k) {
        const int rr = r + kDr[k], cc = c + kDc[k];
        if (rr < 0 || cc < 0 || rr >= static_cast<int>(h) || cc >= static_cast<int>(w)) continue;
        const size_t n = static_cast<size_t>(rr) * w + static_cast<size_t>(cc);
        if (px[n] && res.comp[n] < 0) {
          res.comp[n] = id;
          queue.push_back(n);
        }
      }
    }
    res.boxes.push_back(b);
  }
  return res;
}

}  // namespace cca2d_golden
}  // namespace zvp
