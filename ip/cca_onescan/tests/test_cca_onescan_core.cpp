// Cycle core of the one-scan CCA (thesis 4.5.2, Figures 4.15-4.16): bit-exact against the
// algorithmic model and OpenCV, the Figure 4.13 table states, exact cycle counts, stream
// throttling, label overflow, bad input and the register map.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "cca_onescan_core.h"
#include "cca_onescan_model.h"
#include "cca_onescan_regs.h"
#include "cca_onescan_test_util.h"
#include "platform/sim/stats.h"

namespace zvp {
namespace {

namespace regs = cca_onescan_regs;
using cca_test::Image;

Image figure_4_13() {
  return cca_test::from_ascii({
      ".....#",
      "..##.#",
      ".#####",
      "###...",
  });
}

// Isolated pixels on a 2x2 grid: every provisional label is a component, no collision.
Image dots(unsigned w, unsigned h) {
  Image im(w, h);
  for (unsigned y = 0; y < h; y += 2)
    for (unsigned x = 0; x < w; x += 2) im.set(x, y);
  return im;
}

void expect_core_equals_model(const CcaOneScanConfig& cfg, const Image& im,
                              const std::string& what) {
  const CcaOneScanResult ref = cca_onescan_model(im.px.data(), cfg);
  const cca_test::CoreRun run = cca_test::run_core(cfg, im);
  ASSERT_TRUE(run.got_trailer) << what;
  EXPECT_TRUE(run.components == ref.components) << what;
  EXPECT_EQ(run.summary, ref.summary) << what;
}

TEST(CcaOneScanCore, Figure413TableStates) {
  const Image im = figure_4_13();
  CcaOneScanConfig cfg = cca_test::config_for(im, 8);
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 1, 2);
  AxisFifo& out = eng.make_fifo("m_axis", kCcaRecordBytes, 2);
  CcaOneScanCore core(cfg, in, out);
  VectorSource src(in, cca_test::to_beats(im));
  VectorSink sink(out);
  eng.add(&src);
  eng.add(&core);
  eng.add(&sink);
  core.regs().write(regs::kCtrl, regs::kCtrlStart);
  // Pixel k is taken in cycle 1 + k and leaves Extract Features in cycle 4 + k.
  auto run_past_pixel = [&](unsigned x, unsigned y) {
    while (eng.cycle() < 5 + y * im.w + x) eng.step();
  };
  auto tl = [&](uint32_t l) { return core.translator(l); };
  auto ft = [&](uint32_t l) { return core.feature(l).area; };
  run_past_pixel(5, 0);  // (b) end of the first row
  EXPECT_EQ(core.labels_used(), 1u);
  EXPECT_EQ(tl(1), 1u);
  EXPECT_EQ(ft(1), 1u);
  run_past_pixel(2, 2);  // (c) collision (2, 3): TL(3) = 2, FT(2) = 2 + 1 + 1
  EXPECT_EQ(core.labels_used(), 3u);
  EXPECT_EQ(tl(1), 1u);
  EXPECT_EQ(tl(2), 2u);
  EXPECT_EQ(tl(3), 2u);
  EXPECT_EQ(ft(1), 2u);
  EXPECT_EQ(ft(2), 4u);
  EXPECT_EQ(ft(3), 0u);
  run_past_pixel(5, 2);  // (d) collision (1, 2): TL(2) = 1, FT(1) = 2 + 6 + 1
  EXPECT_EQ(tl(2), 1u);
  EXPECT_EQ(tl(3), 2u);
  EXPECT_EQ(ft(1), 9u);
  EXPECT_EQ(ft(2), 0u);
  run_past_pixel(1, 3);  // (e) collision (2, 4): TL(4) = 2, FT(1) = 9 + 1 + 1
  EXPECT_EQ(core.labels_used(), 4u);
  EXPECT_EQ(tl(1), 1u);
  EXPECT_EQ(tl(2), 1u);
  EXPECT_EQ(tl(3), 2u);
  EXPECT_EQ(tl(4), 2u);
  EXPECT_EQ(ft(1), 11u);
  EXPECT_EQ(ft(4), 0u);
  run_past_pixel(2, 3);  // (f) neighbours labelled 2: TL(2) = 1 is assigned, FT(1) = 12
  EXPECT_EQ(ft(1), 12u);
  EXPECT_EQ(ft(2) + ft(3) + ft(4), 0u);
  EXPECT_EQ(core.collisions, 3u);
  EXPECT_EQ(core.merges, 3u);
  while (sink.beats.empty() || !sink.beats.back().last) eng.step();
  ASSERT_EQ(sink.beats.size(), 2u);
  EXPECT_EQ(cca_decode_component(sink.beats[0]).area, 12u);
  // The scan restored the tables for the next frame.
  for (uint32_t l = 1; l <= 4; ++l) {
    EXPECT_EQ(tl(l), l);
    EXPECT_EQ(ft(l), 0u);
  }
}

TEST(CcaOneScanCore, MatchesModelAndOpenCvOnRandomImages) {
  for (unsigned permille : {100u, 250u, 900u})
    for (uint32_t seed = 1; seed <= 4; ++seed) {
      const Image im = cca_test::random_image(80, 60, permille, seed);
      const auto run = cca_test::run_core(cca_test::config_for(im), im);
      EXPECT_TRUE(cca_test::without_labels(run.components) == cca_test::opencv_components(im))
          << "density " << permille << " seed " << seed;
      expect_core_equals_model(cca_test::config_for(im), im, "random");
    }
}

TEST(CcaOneScanCore, BitExactWithModelAtEveryDensity) {
  for (unsigned permille : {400u, 500u, 600u, 700u})
    for (uint32_t seed = 1; seed <= 4; ++seed)
      expect_core_equals_model(cca_test::config_for(Image(48, 40)),
                               cca_test::random_image(48, 40, permille, seed),
                               "density " + std::to_string(permille));
}

TEST(CcaOneScanCore, MatchesOpenCvOnSpiralsCombsAndChains) {
  std::vector<std::pair<std::string, Image>> pats = {
      {"spiral", cca_test::spiral(63, 47)},
      {"spiral x2", cca_test::scale(cca_test::spiral(31, 23), 2)},
      {"mirrored spiral", cca_test::mirror(cca_test::spiral(63, 47))},
      {"comb", cca_test::comb(64, 32, 2)},
      {"mirrored comb", cca_test::mirror(cca_test::comb(64, 32, 3))},
      {"chain", cca_test::chain(40)},
      {"mirrored chain", cca_test::mirror(cca_test::chain(40))},
  };
  for (const auto& [name, im] : pats) {
    const auto run = cca_test::run_core(cca_test::config_for(im, 256), im);
    EXPECT_TRUE(cca_test::without_labels(run.components) == cca_test::opencv_components(im))
        << name;
    EXPECT_EQ(run.summary.components, cca_test::opencv_components(im).size()) << name;
  }
}

TEST(CcaOneScanCore, FeaturesCanBeDisabled) {
  const Image im = cca_test::random_image(40, 30, 200, 3);
  CcaOneScanConfig cfg = cca_test::config_for(im);
  cfg.bbox = false;
  cfg.centroid = false;
  const auto run = cca_test::run_core(cfg, im);
  const auto ref = cca_test::opencv_components(im);
  ASSERT_EQ(run.components.size(), ref.size());
  for (size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(run.components[i].area, ref[i].area);
    EXPECT_EQ(run.components[i].xmax, 0);
    EXPECT_EQ(run.components[i].sum_x, 0u);
  }
  expect_core_equals_model(cfg, im, "area only");
}

// Frame time: the first pixel is taken in cycle 1 (the source's first beat becomes visible
// then), one pixel per cycle, 3 pipeline cycles, U scan cycles (U = labels assigned) and one
// trailer cycle: DONE is set in cycle 1 + n*m + 3 + U.
TEST(CcaOneScanCore, ExactCycleCount) {
  const Image im = cca_test::random_image(64, 48, 300, 9);
  const auto run = cca_test::run_core(cca_test::config_for(im), im);
  const uint64_t n_m = 64 * 48, u = run.summary.labels_used;
  ASSERT_GT(u, 100u);
  EXPECT_EQ(run.done_cycle, 1 + n_m + 3 + u);
  EXPECT_EQ(run.trailer_cycle, run.done_cycle + 1);
  EXPECT_EQ(run.starve, 1u);  // cycle 0, before the first beat is visible
  EXPECT_EQ(run.stall, 0u);
}

TEST(CcaOneScanCore, ExactCycleCountEmptyFrame) {
  const Image im(16, 4);
  const auto run = cca_test::run_core(cca_test::config_for(im), im);
  EXPECT_EQ(run.done_cycle, 1u + 64 + 3);
  EXPECT_TRUE(run.components.empty());
  EXPECT_EQ(run.summary, (CcaSummary{0, 0, 0, 0}));
}

TEST(CcaOneScanCore, ThrottledOutput) {
  const Image im = dots(32, 8);  // 64 components
  const CcaOneScanConfig cfg = cca_test::config_for(im, 256);
  const auto fast = cca_test::run_core(cfg, im);
  const unsigned k = 5;
  const auto slow = cca_test::run_core(cfg, im, 1, k);
  const uint64_t r = 64, scan_start = 1 + 256 + 3;
  ASSERT_EQ(slow.components.size(), r);
  EXPECT_EQ(slow.components, fast.components);
  // The sink takes the first record the cycle after the scan sends it, then one every k.
  ASSERT_EQ(slow.beat_cycles.size(), r + 1);
  for (uint64_t i = 0; i <= r; ++i) EXPECT_EQ(slow.beat_cycles[i], scan_start + 1 + i * k);
  EXPECT_EQ(fast.trailer_cycle, scan_start + r + 1);
  EXPECT_EQ(fast.stall, 0u);
  EXPECT_EQ(slow.stall, slow.done_cycle - fast.done_cycle);
  // Two-slot FIFO: from the third record on, each record waits k - 1 cycles for a slot.
  // Two-slot FIFO: beats 0..2 go out unhindered, each later one (records 3..r-1 and the
  // trailer) waits k - 1 cycles for the slot the sink frees.
  EXPECT_EQ(slow.stall, (r - 2) * (k - 1));
}

TEST(CcaOneScanCore, StarvedInput) {
  const Image im = cca_test::random_image(40, 20, 400, 5);
  const CcaOneScanConfig cfg = cca_test::config_for(im);
  const auto fast = cca_test::run_core(cfg, im);
  const unsigned k = 3;
  const auto slow = cca_test::run_core(cfg, im, k, 1);
  const uint64_t n_m = 40 * 20;
  // Results do not depend on input timing (the TL bypass makes bubbles invisible).
  EXPECT_EQ(slow.components, fast.components);
  EXPECT_EQ(slow.summary, fast.summary);
  EXPECT_EQ(slow.done_cycle, 1 + (n_m - 1) * k + 4 + slow.summary.labels_used);
  EXPECT_EQ(slow.starve, 1 + (n_m - 1) * (k - 1));
  EXPECT_EQ(slow.starve - fast.starve, slow.done_cycle - fast.done_cycle);
}

TEST(CcaOneScanCore, LabelOverflowIsDefinedAndSticky) {
  const Image im = dots(24, 2);  // 12 isolated pixels, N_L = 8 -> 7 labels
  const CcaOneScanConfig cfg = cca_test::config_for(im, 8);
  const auto run = cca_test::run_core(cfg, im);
  EXPECT_EQ(run.components.size(), 7u);
  EXPECT_EQ(run.overflow, 5u);
  EXPECT_EQ(run.summary, (CcaSummary{7, 7, 5, kSummaryOverflow}));
  EXPECT_EQ(run.status, regs::kStatusDone | regs::kStatusOverflow);
  EXPECT_EQ(run.overflow_count, 5u);
  EXPECT_EQ(run.num_labels, 7u);
  EXPECT_EQ(run.num_components, 7u);
  // Dense random frames with few labels: still bit-exact with the model, no crash.
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const Image r = cca_test::random_image(64, 48, 300, seed);
    CcaOneScanConfig c = cca_test::config_for(r, 64);
    expect_core_equals_model(c, r, "overflow seed " + std::to_string(seed));
    EXPECT_GT(cca_test::run_core(c, r).overflow, 0u);
  }
}

TEST(CcaOneScanCore, NonBinaryPixelSetsStatusError) {
  Image im = figure_4_13();
  im.at(3, 1) = 128;
  const auto run = cca_test::run_core(cca_test::config_for(im), im);
  EXPECT_EQ(run.pixel_errors, 1u);
  EXPECT_EQ(run.status, regs::kStatusDone | regs::kStatusPixelErr);
  EXPECT_EQ(run.summary.flags, kSummaryPixelErr);
  Image bg = figure_4_13();
  bg.at(3, 1) = 0;
  EXPECT_EQ(run.components, cca_onescan_model(bg.px.data(), cca_test::config_for(bg)).components);
}

TEST(CcaOneScanCore, TlastMismatchSetsStatusError) {
  const Image im = figure_4_13();
  auto beats = cca_test::to_beats(im);
  beats.back().last = false;
  beats[5].last = true;
  const auto run = cca_test::run_core(cca_test::config_for(im), beats);
  EXPECT_EQ(run.tlast_errors, 2u);
  EXPECT_EQ(run.status, regs::kStatusDone | regs::kStatusTlastErr);
  EXPECT_EQ(run.components.size(), 1u);
}

struct Rig {
  explicit Rig(const CcaOneScanConfig& cfg)
      : in(eng.make_fifo("s_axis", 1, 2)),
        out(eng.make_fifo("m_axis", kCcaRecordBytes, 4)),
        core(cfg, in, out) {
    eng.add(&core);
  }
  uint32_t rd(uint32_t off) {
    uint32_t v = 0;
    EXPECT_EQ(core.regs().read(off, v), RegStatus::Ok);
    return v;
  }
  CycleEngine eng;
  AxisFifo& in;
  AxisFifo& out;
  CcaOneScanCore core;
};

TEST(CcaOneScanCore, FrameLargerThanMaximumIsRefused) {
  CcaOneScanConfig cfg;
  cfg.max_width = cfg.width = 16;
  cfg.max_height = cfg.height = 8;
  Rig rig(cfg);
  rig.core.regs().write(regs::kWidth, 17);
  rig.core.regs().write(regs::kCtrl, regs::kCtrlStart);
  AxisBeat b;
  b.data[0] = 255;
  rig.in.try_push(b);
  for (int i = 0; i < 10; ++i) rig.eng.step();
  EXPECT_EQ(rig.rd(regs::kStatus), regs::kStatusSizeErr);
  EXPECT_FALSE(rig.core.busy());
  EXPECT_EQ(rig.in.occupancy(), 1u);  // nothing consumed
  EXPECT_EQ(rig.core.pixels, 0u);
}

TEST(CcaOneScanCore, RegisterMap) {
  CcaOneScanConfig cfg;
  cfg.n_labels = 128;
  cfg.centroid = false;
  Rig rig(cfg);
  EXPECT_EQ(rig.rd(regs::kCtrl), regs::kCtrlIrqEn);
  EXPECT_EQ(rig.rd(regs::kWidth), 640u);
  EXPECT_EQ(rig.rd(regs::kHeight), 480u);
  EXPECT_EQ(rig.rd(regs::kLabelCapacity), 128u);
  EXPECT_EQ(rig.rd(regs::kFeatures), regs::kFeatureArea | regs::kFeatureBbox);
  uint32_t v = 0;
  EXPECT_EQ(rig.core.regs().read(0x24, v), RegStatus::AddressError);
  EXPECT_EQ(rig.core.regs().read(0x06, v), RegStatus::AddressError);
  rig.core.regs().write(regs::kNumComponents, 5);  // read-only
  EXPECT_EQ(rig.rd(regs::kNumComponents), 0u);
}

// Two frames back to back through one core; DONE is write-1-to-clear and gates irq with IRQ_EN.
TEST(CcaOneScanCore, TwoFramesAndInterrupt) {
  const Image a = cca_test::random_image(32, 16, 250, 1),
              b = cca_test::random_image(32, 16, 150, 2);
  const CcaOneScanConfig cfg = cca_test::config_for(a, 256);
  Rig rig(cfg);
  auto beats = cca_test::to_beats(a);
  for (const auto& x : cca_test::to_beats(b)) beats.push_back(x);
  VectorSource src(rig.in, beats);
  VectorSink sink(rig.out);
  rig.eng.add(&src);
  rig.eng.add(&sink);
  rig.core.regs().write(regs::kCtrl, regs::kCtrlStart);  // IRQ_EN dropped: no interrupt
  while (!(rig.rd(regs::kStatus) & regs::kStatusDone)) {
    EXPECT_FALSE(rig.core.irq());
    rig.eng.step();
  }
  EXPECT_FALSE(rig.core.irq());
  rig.core.regs().write(regs::kCtrl, regs::kCtrlIrqEn);
  EXPECT_TRUE(rig.core.irq());
  rig.core.regs().write(regs::kStatus, regs::kStatusDone);
  EXPECT_FALSE(rig.core.irq());
  const auto ra = cca_onescan_model(a.px.data(), cfg);
  EXPECT_EQ(rig.rd(regs::kNumComponents), ra.summary.components);
  rig.core.regs().write(regs::kCtrl, regs::kCtrlStart | regs::kCtrlIrqEn);
  while (!rig.core.irq()) rig.eng.step();
  for (int i = 0; i < 4; ++i) rig.eng.step();
  std::vector<CcaComponent> got[2];
  int f = 0;
  for (const auto& beat : sink.beats) {
    if (cca_is_summary(beat))
      ++f;
    else
      got[f].push_back(cca_decode_component(beat));
  }
  ASSERT_EQ(f, 2);
  EXPECT_EQ(got[0], ra.components);
  EXPECT_EQ(got[1], cca_onescan_model(b.px.data(), cfg).components);
  EXPECT_EQ(rig.core.frames, 2u);
}

TEST(CcaOneScanCore, RejectsNarrowResultStream) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 1, 2);
  AxisFifo& out = eng.make_fifo("m_axis", 8, 2);
  EXPECT_THROW(CcaOneScanCore(CcaOneScanConfig{}, in, out), std::invalid_argument);
}

TEST(CcaOneScanCore, RegistersStats) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 1, 2);
  AxisFifo& out = eng.make_fifo("m_axis", kCcaRecordBytes, 2);
  CcaOneScanCore core(CcaOneScanConfig{}, in, out);
  StatsRegistry reg;
  core.register_stats(reg, "cca");
  ASSERT_NE(reg.find("cca.collisions"), nullptr);
  EXPECT_EQ(reg.find("cca.stall_cycles")->unit, "cycles");
  EXPECT_EQ(reg.get("cca.cycles_per_pixel"), 0.0);
}

// 640x480, a 5 % random frame (about 13.6 k components, so N_L = 65536 to avoid overflow).
// Times only the simulation loop (the 307 k input beats are built beforehand).
TEST(CcaOneScanCore, Benchmark640x480) {
  const Image im = cca_test::random_image(640, 480, 50, 11);
  CcaOneScanConfig cfg;
  cfg.n_labels = 65536;
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 1, 2);
  AxisFifo& out = eng.make_fifo("m_axis", kCcaRecordBytes, 2);
  CcaOneScanCore core(cfg, in, out);
  VectorSource src(in, cca_test::to_beats(im));
  VectorSink sink(out);
  sink.beats.reserve(1 << 15);
  sink.cycles.reserve(1 << 15);
  eng.add(&src);
  eng.add(&core);
  eng.add(&sink);
  core.regs().write(regs::kCtrl, regs::kCtrlStart | regs::kCtrlIrqEn);
  const auto t0 = std::chrono::steady_clock::now();
  while (!core.irq()) eng.step();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const uint64_t cycles = eng.cycle();
  EXPECT_EQ(cycles, 1 + 640 * 480 + 3 + core.labels_used() + 1);
  EXPECT_EQ(core.overflow_pixels, 0u);
  std::printf("cca_onescan 640x480: %llu cycles, %u labels, %.4f s, %.1f M cycles/s\n",
              static_cast<unsigned long long>(cycles), core.labels_used(), s, cycles / s / 1e6);
}

}  // namespace
}  // namespace zvp
