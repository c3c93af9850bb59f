#include "cca_onescan_model.h"

#include <algorithm>

namespace zvp {

namespace {

struct Entry {
  uint32_t area = 0;
  uint32_t xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  uint64_t sx = 0, sy = 0;
};

void add_pixel(Entry& e, uint32_t x, uint32_t y) {
  if (e.area == 0) {
    e.xmin = e.xmax = x;
    e.ymin = e.ymax = y;
  } else {
    e.xmin = std::min(e.xmin, x);
    e.xmax = std::max(e.xmax, x);
    e.ymin = std::min(e.ymin, y);
    e.ymax = std::max(e.ymax, y);
  }
  ++e.area;
  e.sx += x;
  e.sy += y;
}

void absorb(Entry& dst, const Entry& src) {
  if (src.area == 0) return;
  if (dst.area == 0) {
    dst = src;
    return;
  }
  dst.area += src.area;
  dst.xmin = std::min(dst.xmin, src.xmin);
  dst.xmax = std::max(dst.xmax, src.xmax);
  dst.ymin = std::min(dst.ymin, src.ymin);
  dst.ymax = std::max(dst.ymax, src.ymax);
  dst.sx += src.sx;
  dst.sy += src.sy;
}

}  // namespace

CcaOneScanResult cca_onescan_model(const uint8_t* pixels, const CcaOneScanConfig& cfg) {
  cfg.validate();
  const uint32_t m = cfg.width, n = cfg.height, nl = cfg.n_labels;
  std::vector<uint32_t> tl(nl);
  for (uint32_t l = 0; l < nl; ++l) tl[l] = l;  // TL(L) = L for every unused label
  std::vector<Entry> ft(nl);
  std::vector<uint32_t> above(m, 0);  // labels of the previous row, as stored translated
  uint32_t new_label = 1;
  CcaOneScanResult res;

  for (uint32_t i = 0; i < n; ++i) {
    uint32_t left = 0;
    for (uint32_t j = 0; j < m; ++j) {
      const uint8_t v = pixels[static_cast<size_t>(i) * m + j];
      if (v != kCcaBackground && v != kCcaForeground) res.summary.flags |= kSummaryPixelErr;
      const uint32_t lx = i ? above[j] : 0;  // up neighbour
      const uint32_t ly = j ? left : 0;      // left neighbour
      uint32_t lj = 0;
      if (v == kCcaForeground) {
        if (lx == 0 && ly == 0) {
          if (new_label < nl) {
            lj = new_label++;
            add_pixel(ft[lj], j, i);
          } else {
            ++res.summary.overflow_pixels;  // no label left: the pixel stays background
            res.summary.flags |= kSummaryOverflow;
          }
        } else if (lx != 0 && ly != 0 && lx != ly && tl[lx] != tl[ly]) {
          // Collision: the smaller translated label wins; the features of the two entries
          // reached through a second translation are merged into the smaller one.
          const uint32_t a = tl[lx], b = tl[ly];
          const uint32_t mn = std::min(a, b), mx = std::max(a, b);
          lj = mn;
          const uint32_t r1 = tl[mn], r2 = tl[mx];
          const uint32_t lmin = std::min(r1, r2), lmax = std::max(r1, r2);
          if (lmin != lmax) {
            absorb(ft[lmin], ft[lmax]);
            ft[lmax] = Entry{};
          }
          add_pixel(ft[lmin], j, i);
          tl[mx] = mn;
        } else {
          lj = tl[lx != 0 ? lx : ly];
          add_pixel(ft[tl[lj]], j, i);
        }
      }
      above[j] = tl[lj];  // the line buffer receives the label translated once more
      left = lj;
    }
  }

  res.summary.labels_used = new_label - 1;
  for (uint32_t l = 1; l < new_label; ++l) {
    const Entry& e = ft[l];
    if (e.area == 0) continue;
    CcaComponent c;
    c.label = l;
    c.area = e.area;
    if (cfg.bbox) {
      c.xmin = static_cast<uint16_t>(e.xmin);
      c.xmax = static_cast<uint16_t>(e.xmax);
      c.ymin = static_cast<uint16_t>(e.ymin);
      c.ymax = static_cast<uint16_t>(e.ymax);
    }
    if (cfg.centroid) {
      c.sum_x = e.sx;
      c.sum_y = e.sy;
    }
    res.components.push_back(c);
  }
  res.summary.components = static_cast<uint32_t>(res.components.size());
  return res;
}

}  // namespace zvp
