// Algorithmic model of the one-scan CCA (thesis 4.5.1, Figure 4.12) against OpenCV and the
// Figure 4.13 example; configuration checks and the record format.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "cca_onescan_model.h"
#include "cca_onescan_test_util.h"

namespace zvp {
namespace {

using cca_test::Image;

// Figure 4.13(a): the 6x4 image whose labels the thesis shows.
Image figure_4_13() {
  return cca_test::from_ascii({
      ".....#",
      "..##.#",
      ".#####",
      "###...",
  });
}

std::string invalid_message(const CcaOneScanConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

CcaOneScanResult model(const Image& im, unsigned n_labels = 4096) {
  return cca_onescan_model(im.px.data(), cca_test::config_for(im, n_labels));
}

TEST(CcaOneScanConfig, AcceptsThesisConfigurations) {
  for (unsigned nl : {64u, 128u, 256u}) {
    CcaOneScanConfig c;
    c.n_labels = nl;
    EXPECT_NO_THROW(c.validate());
  }
}

TEST(CcaOneScanConfig, RejectsUnsupportedLabelCount) {
  CcaOneScanConfig c;
  c.n_labels = 100;
  EXPECT_EQ(invalid_message(c),
            "cca_onescan: n_labels = 100, accepted a power of two 4..65536 (e.g. 64, 128, 256)");
  c.n_labels = 2;
  EXPECT_NE(invalid_message(c).find("n_labels = 2"), std::string::npos);
  c.n_labels = 131072;
  EXPECT_NE(invalid_message(c).find("n_labels = 131072"), std::string::npos);
}

TEST(CcaOneScanConfig, RejectsFrameLargerThanConfigured) {
  CcaOneScanConfig c;
  c.width = 641;
  EXPECT_EQ(invalid_message(c),
            "cca_onescan: width = 641, accepted 2..max_width (640): frame larger than the "
            "configured maximum");
  c.width = 640;
  c.height = 481;
  EXPECT_NE(invalid_message(c).find("height = 481"), std::string::npos);
  c.height = 480;
  c.max_width = 1;
  EXPECT_NE(invalid_message(c).find("max_width = 1, accepted 2..16384"), std::string::npos);
}

TEST(CcaOneScanRecord, ComponentAndTrailerRoundTrip) {
  CcaComponent c;
  c.label = 65535;
  c.area = 307200;
  c.xmin = 1;
  c.xmax = 639;
  c.ymin = 2;
  c.ymax = 479;
  c.sum_x = 98304000ull;
  c.sum_y = (1ull << 40) + 5;
  const AxisBeat b = cca_encode_component(c);
  EXPECT_FALSE(b.last);
  EXPECT_EQ(b.keep, 0xFFFFFFFFull);
  EXPECT_FALSE(cca_is_summary(b));
  EXPECT_EQ(cca_decode_component(b), c);
  CcaSummary s{12, 255, 7, kSummaryOverflow | kSummaryTlastErr};
  const AxisBeat t = cca_encode_summary(s);
  EXPECT_TRUE(t.last);
  EXPECT_TRUE(cca_is_summary(t));
  EXPECT_EQ(cca_decode_summary(t), s);
  EXPECT_EQ(t.data[0], (uint64_t{12} << 32) | (uint64_t{5} << 16));
}

TEST(CcaOneScanModel, Figure413FinalResult) {
  const CcaOneScanResult r = model(figure_4_13());
  ASSERT_EQ(r.components.size(), 1u);
  const CcaComponent& c = r.components[0];
  EXPECT_EQ(c.label, 1u);
  EXPECT_EQ(c.area, 12u);  // FT(1) = 11 + 1 = 12 in Figure 4.13(f)
  EXPECT_EQ(c.xmin, 0);
  EXPECT_EQ(c.xmax, 5);
  EXPECT_EQ(c.ymin, 0);
  EXPECT_EQ(c.ymax, 3);
  EXPECT_EQ(r.summary.labels_used, 4u);
  EXPECT_EQ(cca_test::without_labels(r.components), cca_test::opencv_components(figure_4_13()));
}

void expect_matches_opencv(const Image& im, const std::string& what) {
  const CcaOneScanResult r = model(im);
  const auto ref = cca_test::opencv_components(im);
  EXPECT_EQ(r.summary.components, ref.size()) << what;
  EXPECT_EQ(r.summary.flags, 0u) << what;
  EXPECT_TRUE(cca_test::without_labels(r.components) == ref) << what;
}

// Densities below and above the percolation band, where the modelled rules agree with OpenCV
// on these frames. From about 30 % to 80 % foreground some frames diverge (KnownDivergence*).
TEST(CcaOneScanModel, MatchesOpenCvOnRandomImages) {
  for (unsigned permille : {50u, 100u, 200u, 250u, 850u, 900u, 950u})
    for (uint32_t seed = 1; seed <= 20; ++seed)
      expect_matches_opencv(
          cca_test::random_image(64, 48, permille, seed),
          "density " + std::to_string(permille) + "/1000 seed " + std::to_string(seed));
}

TEST(CcaOneScanModel, MatchesOpenCvOnSpirals) {
  for (unsigned f : {1u, 2u, 3u}) {
    const Image s = cca_test::scale(cca_test::spiral(41, 31), f);
    ASSERT_EQ(cca_test::opencv_components(s).size(), 1u);
    expect_matches_opencv(s, "spiral x" + std::to_string(f));
    expect_matches_opencv(cca_test::mirror(s), "mirrored spiral x" + std::to_string(f));
  }
}

TEST(CcaOneScanModel, MatchesOpenCvOnCombsAndChains) {
  for (unsigned pitch : {2u, 3u, 5u}) {
    const Image c = cca_test::comb(64, 40, pitch);
    expect_matches_opencv(c, "comb pitch " + std::to_string(pitch));
    expect_matches_opencv(cca_test::mirror(c), "mirrored comb pitch " + std::to_string(pitch));
  }
  for (unsigned bars : {4u, 16u, 60u}) {
    const Image c = cca_test::chain(bars);
    ASSERT_EQ(cca_test::opencv_components(c).size(), 1u);
    expect_matches_opencv(c, "chain " + std::to_string(bars));
    expect_matches_opencv(cca_test::mirror(c), "mirrored chain " + std::to_string(bars));
  }
}

// The rules of Figure 4.12 overwrite TL(MAX) even when MAX = TL(Lx) is no longer a root, which
// drops the older link MAX -> TL(MAX). In this 4x8 frame (one component of 26 pixels) the write
// TL(3) = 1 at (3,2) loses TL(3) = 2, so label 2 keeps collecting its own pixels after its
// entry was merged: the accelerator reports 24 + 2 pixels.
TEST(CcaOneScanModel, KnownDivergenceLostTranslatorLink) {
  const Image im = cca_test::from_ascii({
      "###.###.",
      "##.#.###",
      "#.######",
      "#####.##",
  });
  ASSERT_EQ(cca_test::opencv_components(im).size(), 1u);
  EXPECT_EQ(cca_test::opencv_components(im)[0].area, 26u);
  const CcaOneScanResult r = model(im);
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.components[0].label, 1u);
  EXPECT_EQ(r.components[0].area, 24u);
  EXPECT_EQ(r.components[1].label, 2u);
  EXPECT_EQ(r.components[1].area, 2u);
  EXPECT_EQ(r.summary.labels_used, 4u);
}

// Random frames at the percolation density (about 60 % foreground, long tangled components)
// are where that divergence shows; the count pins the behaviour of the modelled rules.
TEST(CcaOneScanModel, KnownDivergenceCountAtPercolationDensity) {
  unsigned differ = 0;
  for (uint32_t seed = 1; seed <= 100; ++seed) {
    const Image im = cca_test::random_image(32, 32, 600, seed);
    if (cca_test::without_labels(model(im).components) != cca_test::opencv_components(im)) ++differ;
  }
  EXPECT_EQ(differ, 18u);
}

TEST(CcaOneScanModel, OverflowDropsPixelsWithoutLabels) {
  // 12 isolated pixels, N_L = 8: labels 1..7 are assigned, the last 5 pixels are dropped.
  Image im(24, 2);
  for (unsigned x = 0; x < 24; x += 2) im.set(x, 0);
  const CcaOneScanResult r = model(im, 8);
  EXPECT_EQ(r.components.size(), 7u);
  EXPECT_EQ(r.summary.labels_used, 7u);
  EXPECT_EQ(r.summary.overflow_pixels, 5u);
  EXPECT_EQ(r.summary.flags, kSummaryOverflow);
  EXPECT_EQ(r.components.back().xmin, 12);
}

TEST(CcaOneScanModel, NonBinaryPixelIsBackgroundAndFlagged) {
  Image im = figure_4_13();
  im.at(5, 0) = 1;  // neither 0 nor 255
  const CcaOneScanResult r = model(im);
  EXPECT_EQ(r.summary.flags, kSummaryPixelErr);
  Image bg = figure_4_13();
  bg.at(5, 0) = 0;
  EXPECT_EQ(r.components, model(bg).components);
}

}  // namespace
}  // namespace zvp
