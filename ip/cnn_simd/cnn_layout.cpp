#include "ip/cnn_simd/cnn_layout.h"

#include <stdexcept>
#include <string>

namespace zvp {
namespace cnn_layout {

namespace {
void require_even_width(int w) {
  if (w <= 0 || (w & 1))
    throw std::invalid_argument("cnn_layout: W = " + std::to_string(w) +
                                ", accepted even values > 0 (two values per 16-bit half)");
}
}  // namespace

std::vector<uint32_t> pack_ifmap_pair(const uint8_t* fm_j, const uint8_t* fm_j1, int h, int w) {
  require_even_width(w);
  std::vector<uint32_t> out;
  out.reserve(static_cast<size_t>(h) * w / 2);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; c += 2) {
      const size_t i = static_cast<size_t>(r) * w + c;
      out.push_back(pack_word(fm_j[i], fm_j[i + 1], fm_j1[i], fm_j1[i + 1]));
    }
  return out;
}

void unpack_ifmap_pair(const std::vector<uint32_t>& words, int h, int w, uint8_t* fm_j,
                       uint8_t* fm_j1) {
  require_even_width(w);
  if (words.size() < static_cast<size_t>(h) * w / 2)
    throw std::invalid_argument("cnn_layout: " + std::to_string(words.size()) +
                                " words, a pair of " + std::to_string(h) + "x" +
                                std::to_string(w) + " maps needs " + std::to_string(h * w / 2));
  size_t k = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; c += 2, ++k) {
      const size_t i = static_cast<size_t>(r) * w + c;
      const uint32_t v = words[k];
      fm_j[i] = static_cast<uint8_t>(v);
      fm_j[i + 1] = static_cast<uint8_t>(v >> 8);
      fm_j1[i] = static_cast<uint8_t>(v >> 16);
      fm_j1[i + 1] = static_cast<uint8_t>(v >> 24);
    }
}

std::vector<uint32_t> pack_fmaps(const std::vector<uint8_t>& maps, int m, int h, int w) {
  const size_t plane = static_cast<size_t>(h) * w;
  const std::vector<uint8_t> zero(plane, 0);
  std::vector<uint32_t> out;
  for (int j = 0; j < m; j += 2) {
    const uint8_t* a = maps.data() + j * plane;
    const uint8_t* b = j + 1 < m ? maps.data() + (j + 1) * plane : zero.data();
    const auto words = pack_ifmap_pair(a, b, h, w);
    out.insert(out.end(), words.begin(), words.end());
  }
  return out;
}

std::vector<uint8_t> unpack_fmaps(const std::vector<uint32_t>& words, int m, int h, int w) {
  const size_t plane = static_cast<size_t>(h) * w;
  const int pairs = (m + 1) / 2;
  std::vector<uint8_t> out(pairs * 2 * plane, 0);
  const size_t per_pair = plane / 2;
  for (int p = 0; p < pairs; ++p) {
    std::vector<uint32_t> part(words.begin() + p * per_pair, words.begin() + (p + 1) * per_pair);
    unpack_ifmap_pair(part, h, w, out.data() + 2 * p * plane, out.data() + (2 * p + 1) * plane);
  }
  out.resize(m * plane);
  return out;
}

size_t kernel_block_words(int k, int t_m, int t_n) {
  return (static_cast<size_t>(k) * k * t_m * t_n + 7) / 8;
}

std::vector<uint64_t> pack_kernel_block(const std::vector<int8_t>& kern, int m, int n, int k,
                                        int t_m, int t_n, int mg, int ng) {
  std::vector<uint64_t> words(kernel_block_words(k, t_m, t_n), 0);
  for (int nl = 0; nl < t_n; ++nl)
    for (int s = 0; s < k; ++s)
      for (int t = 0; t < k; ++t)
        for (int ml = 0; ml < t_m; ++ml) {
          const int gm = mg * t_m + ml, gn = ng * t_n + nl;
          if (gm >= m || gn >= n) continue;
          const uint8_t c = static_cast<uint8_t>(
              kern[((static_cast<size_t>(gn) * m + gm) * k + s) * k + t]);
          const size_t off = kernel_byte_offset(nl, s, t, ml, k, t_m);
          words[off / 8] |= uint64_t{c} << (8 * (off % 8));
        }
  return words;
}

std::vector<int8_t> unpack_kernel_block(const std::vector<uint64_t>& words, int k, int t_m,
                                        int t_n) {
  std::vector<int8_t> out(static_cast<size_t>(t_n) * t_m * k * k);
  for (int nl = 0; nl < t_n; ++nl)
    for (int ml = 0; ml < t_m; ++ml)
      for (int s = 0; s < k; ++s)
        for (int t = 0; t < k; ++t) {
          const size_t off = kernel_byte_offset(nl, s, t, ml, k, t_m);
          out[((static_cast<size_t>(nl) * t_m + ml) * k + s) * k + t] =
              static_cast<int8_t>(words.at(off / 8) >> (8 * (off % 8)));
        }
  return out;
}

std::vector<AxisBeat> ifmap_group_beats(const std::vector<uint8_t>& maps, int m, int h, int w,
                                        int t_m, int mg) {
  require_even_width(w);
  const size_t plane = static_cast<size_t>(h) * w;
  std::vector<AxisBeat> beats(plane / 2);
  size_t i = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; c += 2, ++i) {
      AxisBeat& b = beats[i];
      b.keep = t_m * 2 >= 64 ? ~0ull : (1ull << (t_m * 2)) - 1;
      for (int p = 0; p < t_m / 2; ++p)
        for (int half = 0; half < 2; ++half) {
          const int j = mg * t_m + 2 * p + half;
          if (j >= m) continue;
          const uint8_t* fm = maps.data() + j * plane + static_cast<size_t>(r) * w + c;
          set_beat_byte(b, 4 * p + 2 * half, fm[0]);
          set_beat_byte(b, 4 * p + 2 * half + 1, fm[1]);
        }
      b.last = (i + 1 == beats.size());
      b.user = (i == 0) ? 1u : 0u;
    }
  return beats;
}

std::vector<AxisBeat> layer_input_beats(const std::vector<uint8_t>& maps, int m, int n, int h,
                                        int w, int t_m, int t_n) {
  const int mgs = (m + t_m - 1) / t_m, ngs = n / t_n;
  std::vector<AxisBeat> out;
  for (int ng = 0; ng < ngs; ++ng)
    for (int mg = 0; mg < mgs; ++mg) {
      const auto b = ifmap_group_beats(maps, m, h, w, t_m, mg);
      out.insert(out.end(), b.begin(), b.end());
    }
  return out;
}

std::vector<AxisBeat> layer_kernel_beats(const std::vector<int8_t>& kern, int m, int n, int k,
                                         int t_m, int t_n) {
  const int mgs = (m + t_m - 1) / t_m, ngs = n / t_n;
  std::vector<AxisBeat> out;
  for (int ng = 0; ng < ngs; ++ng)
    for (int mg = 0; mg < mgs; ++mg) {
      const auto words = pack_kernel_block(kern, m, n, k, t_m, t_n, mg, ng);
      for (size_t i = 0; i < words.size(); ++i) {
        AxisBeat b;
        b.data[0] = words[i];
        b.keep = 0xFF;
        b.last = (i + 1 == words.size());
        out.push_back(b);
      }
    }
  return out;
}

std::vector<uint8_t> decode_output_beats(const std::vector<AxisBeat>& beats, int n, int ho,
                                         int wo, int t_n) {
  require_even_width(wo);
  const size_t plane = static_cast<size_t>(ho) * wo;
  const size_t per_group = plane / 2;
  std::vector<uint8_t> out(static_cast<size_t>(n) * plane, 0);
  for (size_t i = 0; i < beats.size() && i < per_group * (n / t_n); ++i) {
    const int ng = static_cast<int>(i / per_group);
    const size_t pos = i % per_group;
    const size_t r = pos / (wo / 2), c = 2 * (pos % (wo / 2));
    for (int q = 0; q < t_n / 2; ++q)
      for (int half = 0; half < 2; ++half) {
        const int j = ng * t_n + 2 * q + half;
        uint8_t* fm = out.data() + j * plane + r * wo + c;
        fm[0] = beat_byte(beats[i], 4 * q + 2 * half);
        fm[1] = beat_byte(beats[i], 4 * q + 2 * half + 1);
      }
  }
  return out;
}

}  // namespace cnn_layout
}  // namespace zvp
