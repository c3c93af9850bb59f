#include "ip/iim/iim_sw.h"

namespace zvp {

SwIimCounts software_integral_image(const uint8_t* src, size_t src_stride, uint32_t* dst,
                                    size_t dst_stride, uint32_t m, uint32_t n) {
  SwIimCounts c;
  c.int_alu += 4;
  c.branches += 1;
  for (uint32_t x = 0; x < n; ++x) {
    const uint8_t* a = src + x * src_stride;
    uint32_t* out = dst + x * dst_stride;
    uint32_t rs = 0;  // eq. 9
    if (x == 0) {
      for (uint32_t y = 0; y < m; ++y) {
        rs += a[y];
        out[y] = rs;
      }
      c.loads += m;
      c.int_alu += 3ull * m;
    } else {
      const uint32_t* above = out - dst_stride;
      for (uint32_t y = 0; y < m; ++y) {
        rs += a[y];
        out[y] = above[y] + rs;  // eq. 10
      }
      c.loads += 2ull * m;
      c.int_alu += 4ull * m;
      c.bytes_loaded += 4ull * m;
    }
    c.stores += m;
    c.branches += m;
    c.bytes_loaded += m;
    c.bytes_stored += 4ull * m;
    c.int_alu += 4;
    c.branches += 1;
  }
  return c;
}

}  // namespace zvp
