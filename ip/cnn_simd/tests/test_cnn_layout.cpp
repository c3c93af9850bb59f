// Figure 5.3 / 5.4 / equation (15) packing and the stream layouts.
#include <gtest/gtest.h>

#include <random>

#include "ip/cnn_simd/cnn_layout.h"

using namespace zvp;
namespace cl = zvp::cnn_layout;

namespace {
std::vector<uint8_t> random_maps(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(n);
  for (auto& x : v) x = static_cast<uint8_t>(rng());
  return v;
}
std::vector<int8_t> random_kernels(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<int8_t> v(n);
  for (auto& x : v) x = static_cast<int8_t>(rng());
  return v;
}
}  // namespace

// The first words of Figure 5.3: ifp_j(0,0) ifp_j(0,1) ifp_j+1(0,0) ifp_j+1(0,1) from the
// lowest byte address up.
TEST(CnnLayout, IfmapWordOrderFigure53) {
  const uint8_t a[2 * 4] = {1, 2, 3, 4, 5, 6, 7, 8};
  const uint8_t b[2 * 4] = {11, 12, 13, 14, 15, 16, 17, 18};
  const auto w = cl::pack_ifmap_pair(a, b, 2, 4);
  ASSERT_EQ(w.size(), 4u);  // H x W/2 locations
  EXPECT_EQ(w[0], 0x0C0B0201u);
  EXPECT_EQ(w[1], 0x0E0D0403u);
  EXPECT_EQ(w[3], 0x12110807u);  // (H-1, W-2), (H-1, W-1)
}

TEST(CnnLayout, FmapsRoundTripOddM) {
  const int m = 5, h = 6, w = 10;
  const auto maps = random_maps(m * h * w, 1);
  const auto words = cl::pack_fmaps(maps, m, h, w);
  EXPECT_EQ(words.size(), 3u * h * w / 2);  // odd M padded with a zero map
  EXPECT_EQ(cl::unpack_fmaps(words, m, h, w), maps);
  EXPECT_EQ(words.back() >> 16, 0u);  // the padded map is zero
}

// Equation (15) with T_M = 8 places C^n(s,t) entries where kernel_byte_offset says, and the
// last entry of the figure sits at BCAddr + 8*(K*K-1) + (T_N-1)*8*K*K.
TEST(CnnLayout, KernelAddressEquation15) {
  const int k = 3, t_m = 8, t_n = 2;
  for (int n = 0; n < t_n; ++n)
    for (int s = 0; s < k; ++s)
      for (int t = 0; t < k; ++t)
        EXPECT_EQ(cl::eq15_caddr(0, n, s, t, k, t_m), cl::kernel_byte_offset(n, s, t, 0, k, t_m));
  EXPECT_EQ(cl::eq15_caddr(0, 1, 2, 2, k, t_m), 8u * 8 + 8u * 9);
  EXPECT_EQ(cl::eq15_caddr(0, 1, 0, 1, 3, 16), 2u * (8 + 72));  // T_M = 16: two words per entry
  EXPECT_EQ(cl::kernel_block_words(k, t_m, t_n), 18u);
}

TEST(CnnLayout, KernelWordHoldsEightHomologousCoefficients) {
  const int m = 8, n = 2, k = 3;
  std::vector<int8_t> kern(n * m * k * k, 0);
  for (int j = 0; j < m; ++j) kern[((1 * m + j) * k + 0) * k + 1] = static_cast<int8_t>(-1 - j);
  const auto words = cl::pack_kernel_block(kern, m, n, k, 8, 2, 0, 0);
  // entry n=1, s=0, t=1 is word 9 + 1 = 10; byte j = C_j^1(0,1)
  EXPECT_EQ(words[10], 0xF8F9FAFBFCFDFEFFull);
  for (size_t i = 0; i < words.size(); ++i)
    if (i != 10) {
      EXPECT_EQ(words[i], 0u) << i;
    }
}

TEST(CnnLayout, KernelBlockRoundTripAndPadding) {
  const int m = 12, n = 4, k = 5, t_m = 8, t_n = 2;
  const auto kern = random_kernels(n * m * k * k, 2);
  for (int ng = 0; ng < n / t_n; ++ng)
    for (int mg = 0; mg < 2; ++mg) {
      const auto words = cl::pack_kernel_block(kern, m, n, k, t_m, t_n, mg, ng);
      const auto back = cl::unpack_kernel_block(words, k, t_m, t_n);
      for (int nl = 0; nl < t_n; ++nl)
        for (int ml = 0; ml < t_m; ++ml)
          for (int st = 0; st < k * k; ++st) {
            const int gm = mg * t_m + ml, gn = ng * t_n + nl;
            const int8_t want = gm < m ? kern[(gn * m + gm) * k * k + st] : 0;
            EXPECT_EQ(back[(nl * t_m + ml) * k * k + st], want);
          }
    }
}

// Input beats carry the Figure 5.3 words of the group side by side; output decoding inverts the
// same layout.
TEST(CnnLayout, StreamBeatsMatchFigure53Words) {
  const int m = 8, h = 4, w = 6, t_m = 8;
  const auto maps = random_maps(m * h * w, 3);
  const auto words = cl::pack_fmaps(maps, m, h, w);
  const auto beats = cl::ifmap_group_beats(maps, m, h, w, t_m, 0);
  ASSERT_EQ(beats.size(), size_t(h * w / 2));
  for (size_t i = 0; i < beats.size(); ++i)
    for (int p = 0; p < 4; ++p) {
      const uint32_t word = static_cast<uint32_t>(beats[i].data[p / 2] >> (32 * (p % 2)));
      EXPECT_EQ(word, words[p * h * w / 2 + i]);
    }
  EXPECT_TRUE(beats.back().last);
  EXPECT_FALSE(beats.front().last);
  // The same beats read as an output stream of T_N = 8 give the maps back.
  EXPECT_EQ(cl::decode_output_beats(beats, m, h, w, 8), maps);
}
