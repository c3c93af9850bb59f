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
