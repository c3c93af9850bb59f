#include "ip/cnn_simd/cnn_ref.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zvp {
namespace cnn_ref {

std::vector<int32_t> conv(const std::vector<uint8_t>& ifm, const std::vector<int8_t>& kern, int m,
                          int n, int h, int w, int k) {
  if (k < 1 || (k & 1) == 0)
    throw std::invalid_argument("cnn_ref::conv: K = " + std::to_string(k) + ", accepted odd >= 1");
  const int nr = (k - 1) / 2;
  std::vector<int32_t> out(static_cast<size_t>(n) * h * w, 0);
  for (int o = 0; o < n; ++o)
    for (int j = 0; j < m; ++j) {
      const uint8_t* in = ifm.data() + static_cast<size_t>(j) * h * w;
      const int8_t* ker = kern.data() + (static_cast<size_t>(o) * m + j) * k * k;
      int32_t* dst = out.data() + static_cast<size_t>(o) * h * w;
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
          int32_t acc = 0;
          for (int s = 0; s < k; ++s) {
            const int rr = r + s - nr;
            if (rr < 0 || rr >= h) continue;
            for (int t = 0; t < k; ++t) {
              const int cc = c + t - nr;
              if (cc < 0 || cc >= w) continue;
              acc += int32_t{in[rr * w + cc]} * ker[s * k + t];
            }
          }
          dst[r * w + c] += acc;
        }
    }
  return out;
}

std::vector<uint8_t> relu_quant(const std::vector<int32_t>& x, unsigned shift) {
  std::vector<uint8_t> out(x.size());
  for (size_t i = 0; i < x.size(); ++i) out[i] = relu_quant(x[i], shift);
  return out;
}

std::vector<uint8_t> pool2x2(const std::vector<uint8_t>& x, int c, int h, int w, Pool p) {
  if (p == Pool::kNone) return x;
  if (p == Pool::kStochastic)
    throw std::invalid_argument("cnn_ref::pool2x2: stochastic pooling is not modelled");
  const int ho = h / 2, wo = w / 2;
  std::vector<uint8_t> out(static_cast<size_t>(c) * ho * wo);
  for (int ch = 0; ch < c; ++ch)
    for (int r = 0; r < ho; ++r)
      for (int q = 0; q < wo; ++q) {
        const uint8_t* b = x.data() + (static_cast<size_t>(ch) * h + 2 * r) * w + 2 * q;
        const int v[4] = {b[0], b[1], b[w], b[w + 1]};
        int res;
        if (p == Pool::kMax) res = std::max(std::max(v[0], v[1]), std::max(v[2], v[3]));
        else res = (v[0] + v[1] + v[2] + v[3]) / 4;
        out[(static_cast<size_t>(ch) * ho + r) * wo + q] = static_cast<uint8_t>(res);
      }
  return out;
}

std::vector<uint8_t> conv_layer(const std::vector<uint8_t>& ifm, const std::vector<int8_t>& kern,
                                int m, int n, int h, int w, int k, unsigned shift, Pool p) {
  return pool2x2(relu_quant(conv(ifm, kern, m, n, h, w, k), shift), n, h, w, p);
}

std::vector<int32_t> fc(const std::vector<uint8_t>& in, const std::vector<int8_t>& weights, int mc,
                        int nc) {
  std::vector<int32_t> out(nc, 0);
  for (int j = 0; j < nc; ++j) {
    int32_t acc = 0;
    for (int i = 0; i < mc; ++i) acc += int32_t{in[i]} * weights[static_cast<size_t>(j) * mc + i];
    out[j] = acc;
  }
  return out;
}

std::vector<double> softmax(const std::vector<uint8_t>& v, unsigned nf) {
  const double scale = std::ldexp(1.0, -static_cast<int>(nf));
  std::vector<double> e(v.size());
  double sum = 0;
  for (size_t i = 0; i < v.size(); ++i) sum += (e[i] = std::exp(v[i] * scale));
  for (double& x : e) x /= sum;
  return e;
}

}  // namespace cnn_ref
}  // namespace zvp
