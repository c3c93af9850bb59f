// Plain int8 reference of the layers the SIMD CNN accelerator and the PS run (thesis sections
// 5.1-5.2.4): written as the textbook loops, independent of the packed data paths of the core.
//
// Number formats (section 5.2): ifmaps/ofmaps unsigned 8 bit, kernels signed 8 bit, sums int32.
// Quantization as the thesis describes it (Figure 5.9 and the FC pseudo-code of Figure 5.11):
// ReLU, then an arithmetic right shift by `shift`; the result saturates to 0..255 (the thesis
// only shows the shift; saturation is what an 8-bit output register of the R&Q module needs).
#pragma once
#include <cstdint>
#include <vector>

namespace zvp {
namespace cnn_ref {

enum class Pool : uint8_t { kNone = 0, kMax = 1, kAvg = 2, kStochastic = 3 };

// K x K convolution, stride 1, zero padding (K-1)/2, no bias. ifm [M][H][W], kern [N][M][K][K];
// returns [N][H][W] int32.
std::vector<int32_t> conv(const std::vector<uint8_t>& ifm, const std::vector<int8_t>& kern, int m,
                          int n, int h, int w, int k);

// ReLU + quantization of one sum.
inline uint8_t relu_quant(int32_t x, unsigned shift) {
  if (x <= 0) return 0;
  const int32_t q = x >> shift;
  return static_cast<uint8_t>(q > 255 ? 255 : q);
}
std::vector<uint8_t> relu_quant(const std::vector<int32_t>& x, unsigned shift);

// 2 x 2 pooling, stride 2, on [C][H][W] (H, W even). Average = floor of the mean of the four.
std::vector<uint8_t> pool2x2(const std::vector<uint8_t>& x, int c, int h, int w, Pool p);

// CONV + ReLU & quantization + optional pooling: what one accelerator layer outputs.
std::vector<uint8_t> conv_layer(const std::vector<uint8_t>& ifm, const std::vector<int8_t>& kern,
                                int m, int n, int h, int w, int k, unsigned shift, Pool p);

// Fully connected layer (section 5.2.4): in [Mc] (the flattened ifmaps), weights [Nc][Mc];
// returns the int32 sums.
std::vector<int32_t> fc(const std::vector<uint8_t>& in, const std::vector<int8_t>& weights, int mc,
                        int nc);
// Equation (18): L_i = exp(v_i / 2^nf) / sum_j exp(v_j / 2^nf).
std::vector<double> softmax(const std::vector<uint8_t>& v, unsigned nf);

}  // namespace cnn_ref
}  // namespace zvp
