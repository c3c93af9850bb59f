// Section 4.4.2 experiment on real data: GTSRB signs placed in 640x480 frames and segmented,
// labeled with N_L = 64. Checks the labeling against the flood-fill reference and prints the
// 2D-table update cycles, the quantity of Table 4.2.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include "ip/cca_2dtable/cca_2dtable_core.h"
#include "ip/cca_2dtable/cca_2dtable_golden.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {
namespace {

// The project keeps its own copy of the GTSRB sample in tests/data/gtsrb.
const std::string kGtsrbDir = std::string(ZVP_TEST_DATA) + "/gtsrb";

// Lean stream ends (no 80-byte beat per pixel kept): a source of 16-bit TDATA words and a sink
// that keeps TDATA only.
class WordSource final : public Tickable {
 public:
  WordSource(AxisFifo& out, const std::vector<uint16_t>& words) : out_(out), w_(words) {}
  void tick(uint64_t) override {
    if (pos_ == w_.size()) return;
    AxisBeat b;
    b.data[0] = w_[pos_];
    b.last = pos_ + 1 == w_.size();
    if (out_.try_push(b)) ++pos_;
  }

 private:
  AxisFifo& out_;
  const std::vector<uint16_t>& w_;
  size_t pos_ = 0;
};

class WordSink final : public Tickable {
 public:
  explicit WordSink(AxisFifo& in) : in_(in) {}
  void tick(uint64_t) override {
    AxisBeat b;
    if (in_.can_pop() && in_.try_pop(b)) words.push_back(static_cast<uint16_t>(b.data[0]));
  }
  std::vector<uint16_t> words;

 private:
  AxisFifo& in_;
};

// Red-rim segmentation (the thesis does its own in Matlab; any binary segmentation will do,
// the point is realistic object shapes).
std::vector<uint8_t> sign_frame(const cv::Mat& rgb32, unsigned w, unsigned h, unsigned x0,
                                unsigned y0, unsigned scale) {
  cv::Mat big;
  cv::resize(rgb32, big, cv::Size(), scale, scale, cv::INTER_LINEAR);
  std::vector<uint8_t> f(static_cast<size_t>(w) * h, 0);
  for (int r = 0; r < big.rows; ++r)
    for (int c = 0; c < big.cols; ++c) {
      const cv::Vec3b p = big.at<cv::Vec3b>(r, c);  // imread gives BGR
      const int b = p[0], g = p[1], red = p[2];
      if (red > 90 && red > g + 40 && red > b + 40) f[static_cast<size_t>(y0 + r) * w + x0 + c] = 1;
    }
  return f;
}

TEST(Cca2dGtsrb, SignsLabeledLikeFloodFill) {
  if (!std::ifstream(kGtsrbDir + "/00000.png").good())
    FAIL() << "GTSRB sample not found at " << kGtsrbDir;
  const unsigned w = 640, h = 480, nl = 64, scale = 3;
  std::mt19937 rng(4242);
  std::printf("[ TABLE4.2 ] image  objects  prov.labels  update_cycles  lut_cycles\n");
  int checked = 0;
  for (int i = 0; i < 20; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/%05d.png", i);
    const cv::Mat img = cv::imread(kGtsrbDir + name, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << name;
    const unsigned x0 = rng() % (w - 32 * scale), y0 = rng() % (h - 32 * scale);
    const auto px = sign_frame(img, w, h, x0, y0, scale);

    CycleEngine eng;
    AxisFifo& s = eng.make_fifo("s_axis", 1, 2);
    AxisFifo& m = eng.make_fifo("m_axis", 2, 2);
    AxisFifo& ss = eng.make_fifo("s_axis_slice", 2, 2);
    AxisFifo& ms = eng.make_fifo("m_axis_slice", 2, 2);
    Cca2dConfig cfg;
    cfg.width = w;
    cfg.height = h;
    cfg.num_labels = nl;
    cfg.validate_frame(px, w, h);
    Cca2dTableCore core(cfg, s, m, ss, ms);
    const std::vector<uint16_t> in(px.begin(), px.end());
    WordSource src(s, in);
    WordSink prov(m);
    eng.add(&core);
    eng.add(&src);
    eng.add(&prov);
    core.regs().write(cca2d::kCtrl, cca2d::kCtrlStart);
    eng.run_until([&] { return core.done() && prov.words.size() == px.size(); }, 2000000);
    ASSERT_TRUE(core.done());
    std::printf("[ TABLE4.2 ] %s  %7llu  %11llu  %13llu  %10llu%s\n", name + 1,
                static_cast<unsigned long long>(core.objects),
                static_cast<unsigned long long>(core.labels_used),
                static_cast<unsigned long long>(core.update_cycles),
                static_cast<unsigned long long>(core.lut_cycles),
                core.overflows ? "  (overflow)" : "");
    EXPECT_EQ(core.label_cycles, static_cast<uint64_t>(w) * h + 3);
    if (core.overflows) continue;
    // Slice pass and comparison with the flood fill, component for component.
    WordSource src2(ss, prov.words);
    WordSink fin(ms);
    eng.add(&src2);
    eng.add(&fin);
    eng.run_until([&] { return fin.words.size() == px.size(); }, 2000000);
    ASSERT_EQ(fin.words.size(), px.size());
    const auto gold = cca2d_golden::flood_fill(px, w, h);
    std::map<int, unsigned> g2c;
    std::map<unsigned, int> c2g;
    for (size_t k = 0; k < px.size(); ++k) {
      if (!px[k]) continue;
      const unsigned c = fin.words[k] & 0xFF;
      ASSERT_EQ(g2c.emplace(gold.comp[k], c).first->second, c) << name << " pixel " << k;
      ASSERT_EQ(c2g.emplace(c, gold.comp[k]).first->second, gold.comp[k]) << name;
    }
    EXPECT_EQ(core.objects, gold.boxes.size()) << name;
    for (const auto& kv : g2c) {
      const CcaBox& b = core.features().box(kv.second);
      const auto& gb = gold.boxes[kv.first];
      EXPECT_EQ(b.min_row, gb.min_row);
      EXPECT_EQ(b.max_row, gb.max_row);
      EXPECT_EQ(b.min_col, gb.min_col);
      EXPECT_EQ(b.max_col, gb.max_col);
    }
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace zvp
