// StereoRectCore against the PS integer remap (remap_lut) of the same calibration, and its
// streaming behaviour (one pixel per cycle, line-buffer sizing).
#include <gtest/gtest.h>

#include <random>

#include "firmware/kernels/stereo_rectify.h"
#include "ip/stereo_rect/stereo_rect_core.h"
#include "platform/sim/cycle_engine.h"

namespace {

using namespace zvp;

std::vector<uint8_t> texture(unsigned w, unsigned h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(static_cast<size_t>(w) * h);
  for (unsigned r = 0; r < h; ++r)
    for (unsigned c = 0; c < w; ++c)
      v[r * w + c] = static_cast<uint8_t>((c * 7 + r * 3 + (rng() & 63)) & 0xFF);
  return v;
}

struct CoreRun {
  std::vector<uint8_t> out;
  uint64_t cycles = 0;
  std::vector<AxisBeat> beats;
};

CoreRun run_core(const StereoCalibration& cal, StereoSide side, const std::vector<uint8_t>& raw,
             unsigned line_rows, unsigned sink_interval = 1) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("in", 1, 4);
  AxisFifo& out = eng.make_fifo("out", 1, 4);
  InstrMix mix;
  RectifyOptions opt;
  opt.skip_zz_divide = true;
  StereoRectConfig cfg;
  cfg.line_rows = line_rows;
  StereoRectCore core(cfg, build_rectify_lut(cal, side, opt, mix), in, out);
  std::vector<AxisBeat> beats(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) beats[i].data[0] = raw[i], beats[i].keep = 1;
  VectorSource src(in, beats);
  VectorSink sink(out, sink_interval, raw.size());
  eng.add(&src);
  eng.add(&core);
  eng.add(&sink);
  core.start();
  CoreRun r;
  r.cycles = eng.run_until([&] { return sink.beats.size() >= raw.size() && !core.busy(); },
                           20ull * raw.size() + 100000);
  for (auto& b : sink.beats) r.out.push_back(static_cast<uint8_t>(b.data[0]));
  r.beats = sink.beats;
  return r;
}

TEST(StereoRectCore, BitExactWithPsRemapDefaultCalibrationBothSides) {
  const StereoCalibration cal = StereoCalibration::default_vga();
  const auto raw = texture(cal.width, cal.height, 7);
  for (StereoSide side : {StereoSide::kLeft, StereoSide::kRight}) {
    InstrMix mix;
    RectifyOptions opt;
    opt.skip_zz_divide = true;
    const RectifyLut lut = build_rectify_lut(cal, side, opt, mix);
    std::vector<uint8_t> ref(raw.size());
    remap_lut(lut, raw.data(), ref.data(), mix);
    const CoreRun r = run_core(cal, side, raw, 48);
    ASSERT_EQ(r.out.size(), ref.size());
    size_t diff = 0;
    for (size_t i = 0; i < ref.size(); ++i) diff += r.out[i] != ref[i];
    EXPECT_EQ(diff, 0u);
    EXPECT_EQ(r.beats.front().user, 1u);
    EXPECT_TRUE(r.beats.back().last);
    // One pixel per cycle: the frame takes the raw pixels plus the rows the map looks ahead.
    EXPECT_LT(r.cycles, raw.size() + 48ull * cal.width);
    EXPECT_GE(r.cycles, raw.size());
  }
}

TEST(StereoRectCore, IdentityCalibrationIsACopyAndBackPressureKeepsTheResult) {
  const StereoCalibration cal = StereoCalibration::identity(64, 24);
  const auto raw = texture(64, 24, 3);
  const CoreRun fast = run_core(cal, StereoSide::kLeft, raw, 4);
  const CoreRun slow = run_core(cal, StereoSide::kLeft, raw, 4, 3);
  EXPECT_EQ(fast.out, raw);
  EXPECT_EQ(slow.out, raw);
  EXPECT_GE(slow.cycles, 3ull * raw.size() - 3);
}

TEST(StereoRectCore, LineBufferTooSmallForTheCalibrationThrows) {
  const StereoCalibration cal = StereoCalibration::default_vga();
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("in", 1, 4);
  AxisFifo& out = eng.make_fifo("out", 1, 4);
  InstrMix mix;
  const RectifyLut lut = build_rectify_lut(cal, StereoSide::kLeft, RectifyOptions(), mix);
  StereoRectConfig cfg;
  cfg.line_rows = 2;
  EXPECT_THROW(StereoRectCore(cfg, lut, in, out), std::invalid_argument);
}

}  // namespace
