// PS refinement of thesis section 3.2.3: bit-exact against the golden model of the stereo IP
// (ip/stereo/stereo_algo.h) on a Middlebury disparity map and on random maps; counting.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "firmware/kernels/stereo_refine.h"
#ifdef ZVP_HAVE_STEREO_ALGO
#include "ip/stereo/stereo_algo.h"
#endif

namespace zvp {
namespace {

std::vector<uint8_t> load_gray(const std::string& name, unsigned& w, unsigned& h) {
  const std::string path = std::string(ZVP_TEST_DATA) + "/stereo/" + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  w = static_cast<unsigned>(m.cols), h = static_cast<unsigned>(m.rows);
  return std::vector<uint8_t>(m.data, m.data + m.total());
}

// Random map with runs of holes, values 0..dmax, many repeated matches.
std::vector<uint8_t> random_map(unsigned w, unsigned h, unsigned dmax, double p_invalid,
                                uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<unsigned> d(0, dmax);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<uint8_t> m(size_t{w} * h);
  for (auto& x : m) x = u(rng) < p_invalid ? kRefineInvalid : static_cast<uint8_t>(d(rng));
  return m;
}

#ifdef ZVP_HAVE_STEREO_ALGO

TEST(StereoRefine, SameInvalidMarkerAsTheStereoIp) { EXPECT_EQ(kRefineInvalid, kStereoInvalid); }

// One disparity map of Tsukuba by the golden algorithm, shared by the tests of this file.
const std::vector<uint8_t>& tsukuba_disparity(unsigned& w, unsigned& h) {
  static unsigned sw = 0, sh = 0;
  static std::vector<uint8_t> disp;
  if (disp.empty()) {
    const auto left = load_gray("tsukuba_left.png", sw, sh);
    const auto right = load_gray("tsukuba_right.png", sw, sh);
    StereoParams p;
    p.dmax = 15;
    disp = stereo_disparity(left.data(), right.data(), sw, sh, p);
  }
  w = sw, h = sh;
  return disp;
}

TEST(StereoRefine, EachStepEqualsGoldenOnTsukuba) {
  unsigned w, h;
  const std::vector<uint8_t>& disp = tsukuba_disparity(w, h);
  InstrMix mix;
  std::vector<uint8_t> gold = disp, mine = disp;
  stereo_uniqueness_check(gold, w, h);
  refine_uniqueness_check(mine.data(), w, h, kRefineInvalid, mix);
  ASSERT_EQ(mine, gold);
  size_t holes = 0;
  for (uint8_t v : gold) holes += v == kStereoInvalid;
  EXPECT_GT(holes, 1000u);  // the check does discard pixels on a real map
  stereo_fill_holes(gold, w, h);
  refine_fill_holes(mine.data(), w, h, kRefineInvalid, mix);
  ASSERT_EQ(mine, gold);
  std::vector<uint8_t> out(gold.size());
  refine_median5x5(mine.data(), out.data(), w, h, mix);
  EXPECT_EQ(out, stereo_median5x5(gold, w, h));
}

TEST(StereoRefine, WholeRefinementEqualsGoldenOnTsukuba) {
  unsigned w, h;
  const std::vector<uint8_t>& disp = tsukuba_disparity(w, h);
  InstrMix mix;
  EXPECT_EQ(refine_disparity(disp, w, h, mix), stereo_refine(disp, w, h));
  EXPECT_EQ(mix.dram_read_bytes, size_t{w} * h);
  EXPECT_EQ(mix.dram_write_bytes, size_t{w} * h);
  EXPECT_EQ(mix.vfp + mix.neon + mix.mul + mix.div, 0u);
}

TEST(StereoRefine, RandomMapsWithHoleRunsEqualGolden) {
  const unsigned sizes[][2] = {{1, 1}, {1, 9}, {7, 1}, {5, 5}, {13, 6}, {64, 40}};
  uint32_t seed = 1;
  for (const auto& sz : sizes) {
    for (double pinv : {0.0, 0.3, 0.8, 1.0}) {
      const unsigned w = sz[0], h = sz[1];
      const auto m = random_map(w, h, 20, pinv, seed++);
      InstrMix mix;
      std::vector<uint8_t> gold = m, mine = m;
      stereo_uniqueness_check(gold, w, h);
      refine_uniqueness_check(mine.data(), w, h, kRefineInvalid, mix);
      ASSERT_EQ(mine, gold) << w << "x" << h << " p=" << pinv;
      stereo_fill_holes(gold, w, h);
      refine_fill_holes(mine.data(), w, h, kRefineInvalid, mix);
      ASSERT_EQ(mine, gold) << w << "x" << h << " p=" << pinv;
      // The median on unfilled maps too (255 is an ordinary value there).
      std::vector<uint8_t> out(m.size());
      refine_median5x5(m.data(), out.data(), w, h, mix);
      ASSERT_EQ(out, stereo_median5x5(m, w, h)) << w << "x" << h << " p=" << pinv;
    }
  }
}

#endif  // ZVP_HAVE_STEREO_ALGO

TEST(StereoRefine, UniquenessDiscardsSharedCandidates) {
  // Row: columns 1, 2 and 3 all match candidate 1 (d = 0, 1, 2); column 0 with d = 1 has no
  // candidate (d > c) and stays; column 4 alone matches candidate 4.
  std::vector<uint8_t> m = {1, 0, 1, 2, 0};
  InstrMix mix;
  refine_uniqueness_check(m.data(), 5, 1, kRefineInvalid, mix);
  EXPECT_EQ(m, (std::vector<uint8_t>{1, 255, 255, 255, 0}));
  refine_fill_holes(m.data(), 5, 1, kRefineInvalid, mix);
  EXPECT_EQ(m, (std::vector<uint8_t>{1, 1, 1, 1, 0}));  // max(1, 0)
  std::vector<uint8_t> f = {255, 255, 3, 255, 7, 255};
  refine_fill_holes(f.data(), 6, 1, kRefineInvalid, mix);
  EXPECT_EQ(f, (std::vector<uint8_t>{3, 3, 3, 7, 7, 7}));
}

TEST(StereoRefine, CountsOfAConstantMapScaleWithRows) {
  // Every row of a constant map executes the same path: the count is rows x per-row count.
  InstrMix m1, m2;
  std::vector<uint8_t> a(64 * 10, 4), b(64 * 20, 4);
  refine_disparity(a, 64, 10, m1);
  refine_disparity(b, 64, 20, m2);
  EXPECT_EQ(m2.alu, 2 * m1.alu);
  EXPECT_EQ(m2.load, 2 * m1.load);
  EXPECT_EQ(m2.store, 2 * m1.store);
  EXPECT_EQ(m2.branch, 2 * m1.branch);
  EXPECT_GT(m1.instructions(), 64u * 10 * 50);
  EXPECT_THROW(refine_disparity(a, 64, 11, m1), std::invalid_argument);
  EXPECT_THROW(refine_median5x5(a.data(), b.data(), 0, 5, m1), std::invalid_argument);
}

void print_mix(const char* name, const InstrMix& m, double seconds) {
  const CpiTable cpi;
  std::printf(
      "%-30s instr %10llu  alu %9llu load %9llu store %8llu branch %9llu  dram_rd %8llu "
      "dram_wr %8llu  instr/px %.1f  cycles(default CPI) %10.0f  host %.3f s\n",
      name, (unsigned long long)m.instructions(), (unsigned long long)m.alu,
      (unsigned long long)m.load, (unsigned long long)m.store, (unsigned long long)m.branch,
      (unsigned long long)m.dram_read_bytes, (unsigned long long)m.dram_write_bytes,
      m.instructions() / (640.0 * 480.0), cpi.cycles(m), seconds);
}

#ifdef ZVP_HAVE_STEREO_ALGO
TEST(Benchmark, Refinement640x480) {
  // The Tsukuba map scaled to 640x480 (nearest neighbour keeps real disparity statistics).
  unsigned w, h;
  const std::vector<uint8_t>& disp = tsukuba_disparity(w, h);
  cv::Mat src(static_cast<int>(h), static_cast<int>(w), CV_8U, const_cast<uint8_t*>(disp.data())),
      big;
  cv::resize(src, big, cv::Size(640, 480), 0, 0, cv::INTER_NEAREST);
  const std::vector<uint8_t> map(big.data, big.data + big.total());
  InstrMix uq, fill, med;
  std::vector<uint8_t> d = map, out(map.size());
  auto t0 = std::chrono::steady_clock::now();
  refine_uniqueness_check(d.data(), 640, 480, kRefineInvalid, uq);
  refine_fill_holes(d.data(), 640, 480, kRefineInvalid, fill);
  refine_median5x5(d.data(), out.data(), 640, 480, med);
  auto t1 = std::chrono::steady_clock::now();
  print_mix("uniqueness check 640x480", uq, 0);
  print_mix("filling 640x480", fill, 0);
  print_mix("median 5x5 640x480", med, 0);
  InstrMix all;
  const auto ref = refine_disparity(map, 640, 480, all);
  print_mix("refinement 640x480 (total)", all, std::chrono::duration<double>(t1 - t0).count());
  EXPECT_EQ(ref, stereo_refine(map, 640, 480));
}
#endif

}  // namespace
}  // namespace zvp
