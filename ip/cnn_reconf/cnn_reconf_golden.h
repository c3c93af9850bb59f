// Plain reference for the reconfigurable CNN accelerator (thesis section 5.4): the textbook loops
// of a K x K convolution with stride and zero padding, which ip/cnn_simd/cnn_ref.h (stride 1,
// padding (K-1)/2 only) does not cover, and a 2x2 max pooling that keeps a partial last window
// (ceil mode, as the pooling of VGG-S). ReLU + quantization reuse cnn_ref::relu_quant.
// Independent of the core's data path: no line buffers, no packing.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "ip/cnn_simd/cnn_ref.h"

namespace zvp {
namespace cnn_reconf_golden {

inline int conv_out(int size, int k, int stride, int pad) {
  return (size + 2 * pad - k) / stride + 1;
}

// ifm [M][H][W] uint8, kern [N][M][K][K] int8 -> [N][Ho][Wo] int32.
inline std::vector<int32_t> conv(const std::vector<uint8_t>& ifm, const std::vector<int8_t>& kern,
                                 int m, int n, int h, int w, int k, int stride, int pad) {
  const int ho = conv_out(h, k, stride, pad), wo = conv_out(w, k, stride, pad);
  std::vector<int32_t> out(static_cast<size_t>(n) * ho * wo, 0);
  for (int o = 0; o < n; ++o)
    for (int r = 0; r < ho; ++r)
      for (int c = 0; c < wo; ++c) {
        int32_t acc = 0;
        for (int j = 0; j < m; ++j)
          for (int s = 0; s < k; ++s) {
            const int y = r * stride - pad + s;
            if (y < 0 || y >= h) continue;
            for (int t = 0; t < k; ++t) {
              const int x = c * stride - pad + t;
              if (x < 0 || x >= w) continue;
              acc += int32_t{ifm[(static_cast<size_t>(j) * h + y) * w + x]} *
                     kern[((static_cast<size_t>(o) * m + j) * k + s) * k + t];
            }
          }
        out[(static_cast<size_t>(o) * ho + r) * wo + c] = acc;
      }
  return out;
}

// 2x2 max pooling, stride 2, output ceil(h/2) x ceil(w/2) (a partial window takes the max of
// the values it has).
inline std::vector<uint8_t> maxpool2x2_ceil(const std::vector<uint8_t>& x, int c, int h, int w) {
  const int ho = (h + 1) / 2, wo = (w + 1) / 2;
  std::vector<uint8_t> out(static_cast<size_t>(c) * ho * wo, 0);
  for (int ch = 0; ch < c; ++ch)
    for (int r = 0; r < h; ++r)
      for (int q = 0; q < w; ++q) {
        uint8_t& d = out[(static_cast<size_t>(ch) * ho + r / 2) * wo + q / 2];
        d = std::max(d, x[(static_cast<size_t>(ch) * h + r) * w + q]);
      }
  return out;
}

// CONV + ReLU & quantization + optional 2x2 max pooling: what one accelerator layer outputs.
inline std::vector<uint8_t> layer(const std::vector<uint8_t>& ifm, const std::vector<int8_t>& kern,
                                  int m, int n, int h, int w, int k, int stride, int pad,
                                  unsigned shift, bool pool) {
  const int ho = conv_out(h, k, stride, pad), wo = conv_out(w, k, stride, pad);
  std::vector<uint8_t> q = cnn_ref::relu_quant(conv(ifm, kern, m, n, h, w, k, stride, pad), shift);
  return pool ? maxpool2x2_ceil(q, n, ho, wo) : q;
}

}  // namespace cnn_reconf_golden
}  // namespace zvp
