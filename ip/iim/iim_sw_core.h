// The loop of the software integral image (iim_sw.h, eq. 9-10) with no C++ library: the same
// source is the host function (counting into SwIimCounts) and the Cortex-A9 program of
// firmware/arm (NoIimCounts: every count compiles away).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace zvp {
namespace iim_sw_core {

struct NoIimCounts {
  struct Nothing {
    constexpr Nothing& operator+=(uint64_t) { return *this; }
  };
  Nothing int_alu, loads, stores, branches, bytes_loaded, bytes_stored;
};

// dst(x, y) = IIM(x, y) of the m x n (width x height) 8-bit image src, strides in elements;
// C has the members of SwIimCounts (iim_sw.h, which documents the counting model).
template <class C>
void integral_image(const uint8_t* src, size_t src_stride, uint32_t* dst, size_t dst_stride,
                    uint32_t m, uint32_t n, C& c) {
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
}

}  // namespace iim_sw_core
}  // namespace zvp
