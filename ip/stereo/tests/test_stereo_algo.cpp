// Golden-model checks: arithmetic helpers, refinement helpers, accuracy on Middlebury.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "ip/stereo/stereo_algo.h"

namespace {

std::vector<uint8_t> load_gray(const std::string& name, unsigned& w, unsigned& h) {
  const std::string path = std::string(ZVP_TEST_DATA) + "/stereo/" + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  w = static_cast<unsigned>(m.cols);
  h = static_cast<unsigned>(m.rows);
  return std::vector<uint8_t>(m.data, m.data + m.total());
}

struct Rates {
  double raw, refined;
};

Rates nonocc_rates(const std::string& set, unsigned dmax, double scale, unsigned wt, unsigned w) {
  unsigned width, height;
  auto left = load_gray(set + "_left.png", width, height);
  auto right = load_gray(set + "_right.png", width, height);
  auto gt = load_gray(set + "_gt.png", width, height);
  auto mask = load_gray(set + "_nonocc.png", width, height);
  zvp::StereoParams p;
  p.wt = wt;
  p.w = w;
  p.dmin = 0;
  p.dmax = dmax;
  auto t0 = std::chrono::steady_clock::now();
  auto disp = zvp::stereo_disparity(left.data(), right.data(), width, height, p);
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto ref = zvp::stereo_refine(disp, width, height);
  Rates r{zvp::stereo_bad_pixel_percent(disp, gt, mask, scale),
          zvp::stereo_bad_pixel_percent(ref, gt, mask, scale)};
  std::printf("%s WT=%u W=%u d=0..%u: nonocc error raw %.2f %%, refined %.2f %% (%.2f s)\n",
              set.c_str(), wt, w, dmax, r.raw, r.refined, secs);
  return r;
}

}  // namespace

// Table 3.1 "New" rows report the complete algorithm, steps i)-v) of section 3.2, i.e. with the
// refinement; the raw winner-take-all rate is printed beside it.
TEST(StereoAlgo, TsukubaNonoccErrorWithinBound) {
  Rates r = nonocc_rates("tsukuba", 15, 16.0, 5, 5);
  EXPECT_LE(r.refined, 1.5 * 8.84);  // Table 3.1, New, WT = W = 5, Tsukuba Nonocc
}

TEST(StereoAlgo, ConesNonoccErrorWithinBound) {
  Rates r = nonocc_rates("cones", 59, 4.0, 5, 5);
  EXPECT_LE(r.refined, 1.5 * 9.26);  // Table 3.1, New, WT = W = 5, Cones Nonocc
}

TEST(StereoAlgo, PrintedTwentyOneBitNumeratorDegradesTsukuba) {
  // With the ap_uint<21> numerator printed in Figure 3.12 the numerator wraps for poor
  // candidates, which then look good: the error rate rises well above the worst-case sizing.
  Rates wide = nonocc_rates("tsukuba", 15, 16.0, 5, 5);
  unsigned width, height;
  auto left = load_gray("tsukuba_left.png", width, height);
  auto right = load_gray("tsukuba_right.png", width, height);
  auto gt = load_gray("tsukuba_gt.png", width, height);
  auto mask = load_gray("tsukuba_nonocc.png", width, height);
  zvp::StereoParams p;
  p.dmax = 15;
  p.diss_int_bits = 21;
  auto disp = zvp::stereo_disparity(left.data(), right.data(), width, height, p);
  const double narrow = zvp::stereo_bad_pixel_percent(disp, gt, mask, 16.0);
  std::printf("tsukuba with 21 integer bits: nonocc error raw %.2f %%\n", narrow);
  EXPECT_GT(narrow, wide.raw + 5.0);
}

TEST(StereoAlgo, WeightCodesOfFigure39) {
  const unsigned expect[] = {16, 12, 8, 8, 4, 4, 4, 4, 2, 2, 2, 2, 1, 1, 1, 1, 0};
  for (unsigned q = 0; q < 17; ++q)
    for (unsigned lo = 0; lo < 4; ++lo) EXPECT_EQ(zvp::stereo_weight(4 * q + lo), expect[q]) << q;
  EXPECT_EQ(zvp::stereo_weight(255), 0u);
}

TEST(StereoAlgo, UfixedDivisionTruncatesAtSixFractionalBits) {
  EXPECT_EQ(zvp::stereo_ufixed_div(1, 3, 21, 6), 21u);  // 0.328125
  EXPECT_EQ(zvp::stereo_ufixed_div(2, 3, 21, 6), 42u);  // 0.65625, not rounded to 43
  EXPECT_EQ(zvp::stereo_ufixed_div(256, 256, 21, 6), 64u);
  EXPECT_EQ(zvp::stereo_ufixed_div((1u << 21) + 6, 3, 21, 6), 128u);  // numerator wraps
  EXPECT_EQ(zvp::stereo_ufixed_div((1u << 21) + 6, 3, 23, 6), ((1ull << 27) + 384) / 3);
}

TEST(StereoAlgo, FindsAGlobalShiftWithTheLeftReferenceConvention) {
  // right(x) = left(x + 3): a left pixel at column y matches the right pixel at y - 3.
  const unsigned w = 64, h = 20;
  std::vector<uint8_t> left(w * h), right(w * h);
  uint32_t v = 12345;
  for (auto& px : left) {
    v = v * 1103515245u + 12345u;
    px = static_cast<uint8_t>((v >> 16) & 0xFF);
  }
  for (unsigned r = 0; r < h; ++r)
    for (unsigned c = 0; c < w; ++c) right[r * w + c] = left[r * w + std::min(c + 3, w - 1)];
  zvp::StereoParams p;
  p.dmax = 7;
  auto d = zvp::stereo_disparity(left.data(), right.data(), w, h, p);
  for (unsigned r = 3; r < h - 3; ++r)
    for (unsigned c = 12; c < w - 6; ++c) ASSERT_EQ(d[r * w + c], 3) << r << "," << c;
}

TEST(StereoAlgo, UniquenessCheckDiscardsEveryCollidingPixel) {
  // Row 0: columns 4 and 5 both match candidate column 3; row 1 has no collision.
  std::vector<uint8_t> d = {0, 0, 0, 0, 1, 2, 0, 0,  //
                            1, 1, 1, 1, 1, 1, 1, 1};
  zvp::stereo_uniqueness_check(d, 8, 2);
  const std::vector<uint8_t> expect = {0, 0, 0, 255, 255, 255, 0, 0,  //
                                       1, 1, 1, 1,   1,   1,   1, 1};
  EXPECT_EQ(d, expect);
}

TEST(StereoAlgo, FillTakesTheLargerNearestValidNeighbour) {
  std::vector<uint8_t> d = {255, 4, 255, 255, 9, 255, 2, 255};
  zvp::stereo_fill_holes(d, 8, 1);
  const std::vector<uint8_t> expect = {4, 4, 9, 9, 9, 9, 2, 2};
  EXPECT_EQ(d, expect);
}

TEST(StereoAlgo, MedianMatchesOpenCv) {
  const unsigned w = 37, h = 23;
  std::vector<uint8_t> img(w * h);
  uint32_t v = 7;
  for (auto& px : img) {
    v = v * 1664525u + 1013904223u;
    px = static_cast<uint8_t>(v >> 24);
  }
  cv::Mat src(h, w, CV_8U, img.data()), ref;
  cv::medianBlur(src, ref, 5);
  auto out = zvp::stereo_median5x5(img, w, h);
  EXPECT_EQ(out, std::vector<uint8_t>(ref.data, ref.data + ref.total()));
}

TEST(StereoAlgo, RejectsBadParameters) {
  zvp::StereoParams p;
  p.wt = 6;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = zvp::StereoParams();
  p.dmin = 5;
  p.dmax = 4;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = zvp::StereoParams();
  p.diss_int_bits = 41;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

namespace {

// Equations (4)-(6) evaluated one pixel and one disparity at a time, straight from the
// conventions of stereo_algo.h (stream positions, pixel 0 outside the frame, the zero vector of
// a centre outside it): the definition the streamed, vectorised stereo_disparity must equal.
struct DirectModel {
  const std::vector<uint8_t>& l;
  const std::vector<uint8_t>& r;
  long m, n_pix;
  zvp::StereoParams p;

  static int px(const std::vector<uint8_t>& img, long k) {
    return k >= 0 && k < static_cast<long>(img.size()) ? img[k] : 0;
  }
  // Census elements (sign x weight) and the six region counts of position k.
  std::vector<int> vec(const std::vector<uint8_t>& img, long k) const {
    const int st = static_cast<int>(p.st());
    std::vector<int> e(p.wt * p.wt + 6, 0);
    if (k < 0 || k >= n_pix) return e;
    const int c = px(img, k);
    int at = 0;
    for (int dy = st; dy >= -st; --dy)
      for (int dx = st; dx >= -st; --dx, ++at) {
        const int q = px(img, k + dy * m + dx);
        const int w = static_cast<int>(zvp::stereo_weight(static_cast<unsigned>(std::abs(q - c))));
        e[at] = q >= c ? w : -w;
        if ((dy == 0 && dx == 0) || q < c) continue;
        const int g = dx == 0 ? 2 : dy == 0 ? 3 : dy < 0 ? (dx < 0 ? 0 : 1) : (dx < 0 ? 4 : 5);
        ++e[p.wt * p.wt + g];
      }
    return e;
  }
  unsigned mc(long k, unsigned d) const {
    const auto a = vec(l, k), b = vec(r, k - d);
    unsigned s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += static_cast<unsigned>(std::abs(a[i] - b[i]));
    return s;
  }
  uint64_t diss(long j, unsigned d) const {
    const int s = static_cast<int>(p.s());
    uint64_t num = 0, den = 0;
    for (int dy = -s; dy <= s; ++dy)
      for (int dx = -s; dx <= s; ++dx) {
        const long o = dy * m + dx;
        const unsigned wp = zvp::stereo_weight(static_cast<unsigned>(std::abs(px(l, j + o) - px(l, j))));
        const unsigned wq = zvp::stereo_weight(static_cast<unsigned>(std::abs(px(r, j - d + o) - px(r, j - d))));
        num += uint64_t{wp} * wq * mc(j + o, d);
        den += wp * wq;
      }
    return zvp::stereo_ufixed_div(num, den, p.int_bits(), p.diss_frac_bits);
  }
};

}  // namespace

TEST(StereoAlgo, StreamedModelEqualsTheDirectFormulas) {
  const unsigned width = 41, height = 9;
  std::vector<uint8_t> left(width * height), right(width * height);
  uint32_t x = 12345;
  for (size_t i = 0; i < left.size(); ++i) {
    x = x * 1103515245u + 12345u;
    left[i] = static_cast<uint8_t>(96 + (i % width) * 2 + ((x >> 16) % 40));  // a ramp with noise
  }
  for (size_t i = 0; i < right.size(); ++i) right[i] = i % width >= 3 ? left[i - 3] : static_cast<uint8_t>(x >> 24);
  struct Case {
    unsigned wt, w, dmin, dmax, int_bits, frac_bits;
  };
  // dr not a multiple of 16, dmin > 0, WT != W, a wrapping numerator, the widest format (its
  // quotient past 2^53), the largest windows.
  const Case cases[] = {{5, 5, 0, 31, 0, 6}, {3, 7, 3, 20, 0, 6}, {7, 3, 0, 16, 0, 6},
                        {5, 5, 0, 15, 12, 6}, {9, 5, 2, 18, 40, 11}, {15, 15, 0, 5, 0, 6}};
  for (const Case& c : cases) {
    zvp::StereoParams p;
    p.wt = c.wt, p.w = c.w, p.dmin = c.dmin, p.dmax = c.dmax;
    p.diss_int_bits = c.int_bits, p.diss_frac_bits = c.frac_bits;
    std::vector<uint32_t> score;
    const auto disp = zvp::stereo_disparity(left.data(), right.data(), width, height, p, &score);
    const DirectModel ref{left, right, width, static_cast<long>(width) * height, p};
    unsigned mismatches = 0;
    for (long j = 0; j < ref.n_pix; ++j) {
      uint64_t best = 0;
      unsigned best_d = p.dmin;
      for (unsigned d = p.dmin; d <= p.dmax; ++d) {
        const uint64_t v = ref.diss(j, d);
        if (d == p.dmin || v < best) best = v, best_d = d;
      }
      const auto want_score = static_cast<uint32_t>(std::min<uint64_t>(best, zvp::stereo_stream::kScoreMax));
      if (disp[j] != best_d || score[j] != want_score) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0u) << "WT " << c.wt << " W " << c.w << " d " << c.dmin << ".." << c.dmax << " int "
                              << c.int_bits << " frac " << c.frac_bits;
  }
}
