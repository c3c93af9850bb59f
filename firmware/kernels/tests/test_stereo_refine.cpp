// PS refinement of thesis section 3.2.3: bit-exact against the golden model of the stereo IP
// (ip/stereo/stereo_algo.h) on a Middlebury disparity map and on random maps, both uniqueness
// variants; counting.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "firmware/kernels/stereo_refine.h"
#include "tests/support/stereo_test_images.h"
#ifdef ZVP_HAVE_STEREO_ALGO
#include "ip/stereo/stereo_algo.h"
#endif

namespace zvp {
namespace {

using test::load_stereo_gray;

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

// One disparity map of Tsukuba (and its scores) by the golden algorithm, shared by the tests.
const std::vector<uint8_t>& tsukuba_disparity(unsigned& w, unsigned& h,
                                              const std::vector<uint32_t>** score = nullptr) {
  static unsigned sw = 0, sh = 0;
  static std::vector<uint8_t> disp;
  static std::vector<uint32_t> sc;
  if (disp.empty()) {
    const auto left = load_stereo_gray("tsukuba_left.png", sw, sh);
    const auto right = load_stereo_gray("tsukuba_right.png", sw, sh);
    StereoParams p;
    p.dmax = 15;
    disp = stereo_disparity(left.data(), right.data(), sw, sh, p, &sc);
  }
  w = sw, h = sh;
  if (score) *score = &sc;
  return disp;
}

std::vector<uint32_t> pack_words(const std::vector<uint8_t>& d, const std::vector<uint32_t>& s) {
  std::vector<uint32_t> w(d.size());
  for (size_t i = 0; i < d.size(); ++i) w[i] = stereo_stream::pack(d[i], s[i]);
  return w;
}

TEST(StereoRefine, EachStepEqualsGoldenOnTsukuba) {
  unsigned w, h;
  const std::vector<uint8_t>& disp = tsukuba_disparity(w, h);
  InstrMix mix;
  std::vector<uint8_t> gold = disp, mine = disp;
  stereo_uniqueness_check(gold, w, h);
  refine_uniqueness_check(mine.data(), w, h, 15, mix);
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
  EXPECT_EQ(refine_disparity(disp, w, h, 15, mix), stereo_refine(disp, w, h));
  EXPECT_EQ(mix.dram_read_bytes, size_t{w} * h);
  EXPECT_EQ(mix.dram_write_bytes, size_t{w} * h);
  EXPECT_EQ(mix.vfp + mix.neon + mix.mul + mix.div, 0u);
}

TEST(StereoRefine, KeepBestEqualsGoldenOnTsukuba) {
  unsigned w, h;
  const std::vector<uint32_t>* score = nullptr;
  const std::vector<uint8_t>& disp = tsukuba_disparity(w, h, &score);
  std::vector<uint8_t> gold = disp, all = disp, mine(disp.size());
  stereo_uniqueness_keep_best(gold, *score, w, h);
  InstrMix mix;
  refine_uniqueness_keep_best(pack_words(disp, *score).data(), mine.data(), w, h, 15, mix);
  ASSERT_EQ(mine, gold);
  // keep_best discards fewer pixels than discard_all: one claimant of each shared candidate stays.
  stereo_uniqueness_check(all, w, h);
  size_t holes_best = 0, holes_all = 0;
  for (size_t i = 0; i < gold.size(); ++i)
    holes_best += gold[i] == kStereoInvalid, holes_all += all[i] == kStereoInvalid;
  EXPECT_GT(holes_best, 500u);
  EXPECT_LT(holes_best, holes_all);
  // The whole T_r step: check + filling.
  InstrMix m2;
  StereoRefineOptions o;
  o.uniqueness = StereoUniqueness::kKeepBest;
  o.median = false;
  EXPECT_EQ(refine_check_fill(StereoUniqueness::kKeepBest, {}, pack_words(disp, *score), w, h, 15,
                              true, m2),
            stereo_refine(disp, score, w, h, o));
  EXPECT_EQ(m2.dram_read_bytes, 4 * size_t{w} * h);
  EXPECT_EQ(m2.dram_write_bytes, size_t{w} * h);
}

TEST(StereoRefine, RandomMapsEqualGoldenBothVariants) {
  const unsigned sizes[][2] = {{1, 1}, {1, 9}, {7, 1}, {5, 5}, {13, 6}, {64, 40}, {203, 3}};
  uint32_t seed = 1;
  for (const auto& sz : sizes) {
    for (unsigned dmax : {0u, 3u, 20u, 254u}) {
      const unsigned w = sz[0], h = sz[1];
      const auto m = random_map(w, h, dmax, 0.0, seed++);
      // Scores with many ties (0..3) so the first-claimant rule is exercised.
      std::mt19937 rng(seed);
      std::vector<uint32_t> sc(m.size());
      for (auto& x : sc) x = rng() % 4;
      InstrMix mix;
      std::vector<uint8_t> gold = m, mine = m, gbest = m, best(m.size());
      stereo_uniqueness_check(gold, w, h);
      refine_uniqueness_check(mine.data(), w, h, dmax, mix);
      ASSERT_EQ(mine, gold) << w << "x" << h << " dmax=" << dmax;
      stereo_uniqueness_keep_best(gbest, sc, w, h);
      refine_uniqueness_keep_best(pack_words(m, sc).data(), best.data(), w, h, dmax, mix);
      ASSERT_EQ(best, gbest) << w << "x" << h << " dmax=" << dmax;
    }
  }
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
  // keep_best: scores 9, 5, 3, 5, 1 -> column 2 (score 3) keeps candidate 1.
  std::vector<uint32_t> words(5);
  const uint32_t sc[5] = {9, 5, 3, 5, 1};
  for (unsigned c = 0; c < 5; ++c) words[c] = stereo_stream::pack(m[c], sc[c]);
  std::vector<uint8_t> best(5);
  refine_uniqueness_keep_best(words.data(), best.data(), 5, 1, 2, mix);
  EXPECT_EQ(best, (std::vector<uint8_t>{1, 255, 1, 255, 0}));
  // Equal best scores: the first claimant (column 1) wins.
  words[2] = stereo_stream::pack(1, 5);
  words[1] = stereo_stream::pack(0, 5);
  refine_uniqueness_keep_best(words.data(), best.data(), 5, 1, 2, mix);
  EXPECT_EQ(best, (std::vector<uint8_t>{1, 0, 255, 255, 0}));
  refine_uniqueness_check(m.data(), 5, 1, 2, mix);
  EXPECT_EQ(m, (std::vector<uint8_t>{1, 255, 255, 255, 0}));
  refine_fill_holes(m.data(), 5, 1, kRefineInvalid, mix);
  EXPECT_EQ(m, (std::vector<uint8_t>{1, 1, 1, 1, 0}));  // max(1, 0)
  std::vector<uint8_t> f = {255, 255, 3, 255, 7, 255};
  refine_fill_holes(f.data(), 6, 1, kRefineInvalid, mix);
  EXPECT_EQ(f, (std::vector<uint8_t>{3, 3, 3, 7, 7, 7}));
}

TEST(StereoRefine, UniquenessIsBranchFreeAndChecksItsInput) {
  // The same instruction counts whatever the map holds; about 12 instructions per pixel (two
  // passes of 5 plus loop control and table clearing) for discard_all, 15 for keep_best.
  const unsigned w = 640, h = 4;
  InstrMix a, b, c, d;
  auto m1 = random_map(w, h, 31, 0, 7), m2 = std::vector<uint8_t>(size_t{w} * h, 3);
  refine_uniqueness_check(m1.data(), w, h, 31, a);
  refine_uniqueness_check(m2.data(), w, h, 31, b);
  EXPECT_EQ(a.alu, b.alu);
  EXPECT_EQ(a.load, b.load);
  EXPECT_EQ(a.store, b.store);
  EXPECT_EQ(a.branch, b.branch);
  const double px = double(w) * h;
  EXPECT_GT(a.instructions() / px, 11.0);
  EXPECT_LT(a.instructions() / px, 12.5);
  EXPECT_LT(a.branch / px, 0.6);
  std::vector<uint32_t> words(size_t{w} * h, stereo_stream::pack(3, 100));
  std::vector<uint8_t> out(words.size());
  refine_uniqueness_keep_best(words.data(), out.data(), w, h, 31, c);
  for (auto& x : words) x = stereo_stream::pack(x & 7, 5);
  refine_uniqueness_keep_best(words.data(), out.data(), w, h, 31, d);
  EXPECT_EQ(c.instructions(), d.instructions());
  EXPECT_GT(c.instructions() / px, 13.0);
  EXPECT_LT(c.instructions() / px, 15.5);
  // A value the PL cannot produce (the invalid marker, or above dmax) is refused.
  m2[5] = kRefineInvalid;
  EXPECT_THROW(refine_uniqueness_check(m2.data(), w, h, 31, a), std::invalid_argument);
  m2[5] = 32;
  EXPECT_THROW(refine_uniqueness_check(m2.data(), w, h, 31, a), std::invalid_argument);
  EXPECT_THROW(refine_uniqueness_check(m1.data(), w, h, 255, a), std::invalid_argument);
  words[9] = stereo_stream::pack(40, 1);
  EXPECT_THROW(refine_uniqueness_keep_best(words.data(), out.data(), w, h, 31, c),
               std::invalid_argument);
}

TEST(StereoRefine, CountsOfAConstantMapScaleWithRows) {
  // Every row of a constant map executes the same path: the count is rows x per-row count.
  InstrMix m1, m2;
  std::vector<uint8_t> a(64 * 10, 4), b(64 * 20, 4);
  refine_disparity(a, 64, 10, 31, m1);
  refine_disparity(b, 64, 20, 31, m2);
  EXPECT_EQ(m2.alu, 2 * m1.alu);
  EXPECT_EQ(m2.load, 2 * m1.load);
  EXPECT_EQ(m2.store, 2 * m1.store);
  EXPECT_EQ(m2.branch, 2 * m1.branch);
  EXPECT_GT(m1.instructions(), 64u * 10 * 50);
  EXPECT_THROW(refine_disparity(a, 64, 11, 31, m1), std::invalid_argument);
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
  refine_uniqueness_check(d.data(), 640, 480, 15, uq);
  refine_fill_holes(d.data(), 640, 480, kRefineInvalid, fill);
  refine_median5x5(d.data(), out.data(), 640, 480, med);
  auto t1 = std::chrono::steady_clock::now();
  print_mix("uniqueness check 640x480", uq, 0);
  print_mix("filling 640x480", fill, 0);
  print_mix("median 5x5 640x480", med, 0);
  // keep_best on the scored words (scores scaled like the map).
  const std::vector<uint32_t>* score = nullptr;
  tsukuba_disparity(w, h, &score);
  cv::Mat ssrc(static_cast<int>(h), static_cast<int>(w), CV_32S,
               const_cast<uint32_t*>(score->data())),
      sbig;
  cv::resize(ssrc, sbig, cv::Size(640, 480), 0, 0, cv::INTER_NEAREST);
  std::vector<uint32_t> sc(reinterpret_cast<const uint32_t*>(sbig.data),
                           reinterpret_cast<const uint32_t*>(sbig.data) + sbig.total());
  InstrMix best, best_fill;
  std::vector<uint8_t> db(map.size());
  refine_uniqueness_keep_best(pack_words(map, sc).data(), db.data(), 640, 480, 15, best);
  refine_fill_holes(db.data(), 640, 480, kRefineInvalid, best_fill);
  print_mix("uniqueness keep_best 640x480", best, 0);
  print_mix("filling after keep_best", best_fill, 0);
  InstrMix all;
  const auto ref = refine_disparity(map, 640, 480, 15, all);
  print_mix("refinement 640x480 (total)", all, std::chrono::duration<double>(t1 - t0).count());
  EXPECT_EQ(ref, stereo_refine(map, 640, 480));
}
#endif

}  // namespace
}  // namespace zvp
