// IimCore against cv::integral, and its timing against the step count of thesis section 3.5.2.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "ip/iim/iim_core.h"
#include "ip/iim/iim_regs.h"
#include "ip/iim/iim_width.h"
#include "ip/iim/tests/iim_test_util.h"
#include "platform/sim/stats.h"

using namespace zvp;
using namespace zvp::iim_test;

namespace {

// Pipeline latency of the modelled datapath beyond the wavefront steps: one cycle for the SIMD
// Composition / DSP input registers, one for DSP_1 (which adds the row buffer to row 0), two for
// Concat Data (pack register + output stream register).
constexpr uint64_t kLatency = 4;

// Wavefront steps of the four-row, two-column scheme of Figure 3.18: m*n/8 input beats plus the
// three steps by which row 3 of a group trails row 0.
uint64_t model_steps(uint64_t m, uint64_t n) { return m * n / 8 + 3; }

// S_num of section 3.5.2.
uint64_t thesis_steps(uint64_t m, uint64_t n) { return m / 2 + m * n / 8 + 1; }

IimConfig config_for(uint32_t m, uint32_t n) {
  IimConfig c;
  c.width = m;
  c.height = n;
  c.max_width = m < 1920 ? 1920 : m;
  c.max_height = n < 1080 ? 1080 : n;
  return c;
}

}  // namespace

// ---------------------------------------------------------------- bit-exact vs cv::integral

class IimBitExact : public ::testing::TestWithParam<std::tuple<int, int, bool>> {};

TEST_P(IimBitExact, MatchesCvIntegral) {
  const auto [m, n, saturated] = GetParam();
  const cv::Mat img = saturated ? cv::Mat(n, m, CV_8U, cv::Scalar(255))
                                : random_image(m, n, static_cast<unsigned>(m * 7 + n));
  Rig rig(config_for(m, n), img);
  rig.run();
  ASSERT_FALSE(rig.core->busy());
  const uint64_t beats = static_cast<uint64_t>(m) * n / 8;
  for (int r = 0; r < 4; ++r) ASSERT_EQ(rig.sinks[r]->beats.size(), beats) << "stream " << r;
  EXPECT_EQ(count_mismatches(rig.collected(m, n), reference_iim(img)), 0u);
  EXPECT_EQ(rig.core->overflow_values, 0u);
  EXPECT_EQ(rig.core->rs_lane_carries, 0u);
  EXPECT_EQ(rig.core->tlast_mismatches, 0u);
  EXPECT_EQ(rig.core->beats_in, beats);
  EXPECT_EQ(rig.core->beats_out, 4 * beats);
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, IimBitExact,
    ::testing::Values(std::make_tuple(320, 240, false), std::make_tuple(320, 240, true),
                      std::make_tuple(640, 480, false), std::make_tuple(640, 480, true),
                      std::make_tuple(1280, 720, false), std::make_tuple(1280, 720, true),
                      std::make_tuple(1920, 1080, false), std::make_tuple(1920, 1080, true)),
    [](const ::testing::TestParamInfo<IimBitExact::ParamType>& i) {
      return std::to_string(std::get<0>(i.param)) + "x" + std::to_string(std::get<1>(i.param)) +
             (std::get<2>(i.param) ? "_all255" : "_random");
    });

// ---------------------------------------------------------------- timing

// Full rate: first input beat to last output beat = wavefront steps + pipeline latency, exactly;
// nothing stalls or starves, and the datapath advances in every frame cycle.
TEST(IimTiming, CyclesPerFrameAtFullRate) {
  for (auto [m, n] : {std::make_pair(320, 240), std::make_pair(640, 480), std::make_pair(1280, 720),
                      std::make_pair(1920, 1080), std::make_pair(10, 8), std::make_pair(64, 4)}) {
    const cv::Mat img = random_image(m, n, 11);
    Rig rig(config_for(m, n), img);
    rig.run();
    const IimCore& c = *rig.core;
    EXPECT_EQ(c.last_frame_cycles, model_steps(m, n) + kLatency) << m << "x" << n;
    EXPECT_EQ(c.stall_cycles, 0u);
    EXPECT_EQ(c.starve_cycles, 0u);
    EXPECT_EQ(c.start_wait_cycles, 1u);  // the source's first beat is visible one cycle later
    EXPECT_EQ(c.advances, c.last_frame_cycles);
    EXPECT_EQ(count_mismatches(rig.collected(m, n), reference_iim(img)), 0u);
  }
}

// The 4x4 frame of Figure 3.18: the five steps of the figure (S_num = m/2 + m*n/8 + 1 = 5) plus
// the pipeline latency. (For one group of four rows and m = 4 the figure's schedule and the
// modelled wavefront, m*n/8 + 3, coincide; see README.md for wider frames.)
TEST(IimTiming, Figure318Example4x4) {
  ASSERT_EQ(thesis_steps(4, 4), model_steps(4, 4));
  const cv::Mat img = random_image(4, 4, 3);
  Rig rig(config_for(4, 4), img);
  rig.run();
  EXPECT_EQ(rig.core->last_frame_cycles, thesis_steps(4, 4) + kLatency);
  EXPECT_EQ(count_mismatches(rig.collected(4, 4), reference_iim(img)), 0u);
}

// Boundary: the frame is not done one cycle before the expected end, and is done at it.
TEST(IimTiming, DoneExactlyAtLastCycle) {
  const int m = 640, n = 480;
  Rig rig(config_for(m, n), random_image(m, n, 4));
  rig.start();
  // Cycle 0: START, no beat yet; cycle 1: first beat accepted; last beat pushed in cycle
  // 1 + frame - 1.
  const uint64_t last = 1 + model_steps(m, n) + kLatency - 1;
  rig.eng.run_until([] { return false; }, last);  // cycles 0..last-1
  EXPECT_TRUE(rig.core->busy());
  EXPECT_FALSE(rig.core->irq());
  rig.eng.step();  // cycle `last`
  EXPECT_FALSE(rig.core->busy());
}

// Concat Data: the four streams start one cycle apart; stream r's first beat is pushed 4 + r
// cycles after the first input beat (seen by the sink one cycle later), and every stream then
// delivers one beat per cycle.
TEST(IimTiming, OutputStreamsSkewedByOneCycle) {
  const int m = 64, n = 8;
  Rig rig(config_for(m, n), random_image(m, n, 5));
  rig.run();
  const uint64_t first_in = 1;
  for (int r = 0; r < 4; ++r) {
    const auto& cyc = rig.sinks[r]->cycles;
    ASSERT_EQ(cyc.size(), static_cast<size_t>(m / 2 * n / 4));
    EXPECT_EQ(cyc.front(), first_in + 4 + r + 1) << "stream " << r;
    for (size_t i = 1; i < cyc.size(); ++i) ASSERT_EQ(cyc[i], cyc[i - 1] + 1);
  }
}

// Starved input: one beat every k cycles. The datapath advances only with a beat, so the frame
// takes (B-1)*k + 1 cycles of input plus the 7 cycles of drain after the last beat; the core's
// starve counter holds exactly the frozen cycles.
TEST(IimTiming, StarvedInput) {
  const int m = 640, n = 480;
  const unsigned k = 3;
  const uint64_t beats = m * n / 8;
  const cv::Mat img = random_image(m, n, 6);
  Rig rig(config_for(m, n), img, k, 1);
  rig.run();
  const IimCore& c = *rig.core;
  EXPECT_EQ(c.last_frame_cycles, (beats - 1) * k + 1 + (kLatency + 3));
  EXPECT_EQ(c.starve_cycles, (beats - 1) * (k - 1));
  EXPECT_EQ(c.stall_cycles, 0u);
  EXPECT_EQ(c.last_frame_cycles, model_steps(m, n) + kLatency + c.starve_cycles);
  EXPECT_GE(rig.in->starve_cycles, c.starve_cycles);
  EXPECT_EQ(count_mismatches(rig.collected(m, n), reference_iim(img)), 0u);
}

// Throttled output: every sink accepts one beat every k cycles (FIFOs of depth 2). Each stream
// then delivers one beat per k cycles without a gap once it started, so the frame is k cycles per
// beat: (B-1)*k plus a constant. The constant (6 for k = 3, depth 2) comes from the start-up:
// stream 0 fills its FIFO first and freezes the datapath before stream 3 pushed its first beat,
// which reaches its sink at first beat + 10 instead of + 8; the last push is two beats (the FIFO
// depth) before the sink's last accept. The stall counter holds exactly the frozen cycles.
TEST(IimTiming, ThrottledOutput) {
  const unsigned k = 3;
  for (auto [m, n] : {std::make_pair(640, 480), std::make_pair(20, 8)}) {
    const uint64_t beats = static_cast<uint64_t>(m) * n / 8;
    const cv::Mat img = random_image(m, n, 7);
    Rig rig(config_for(m, n), img, 1, k);
    rig.run();
    const IimCore& c = *rig.core;
    EXPECT_EQ(c.last_frame_cycles, (beats - 1) * k + 6) << m << "x" << n;
    EXPECT_EQ(c.last_frame_cycles, model_steps(m, n) + kLatency + c.stall_cycles);
    EXPECT_EQ(c.starve_cycles, 0u);
    const auto& cyc = rig.sinks[3]->cycles;
    EXPECT_EQ(cyc.front(), 1 + 10u);
    for (size_t i = 1; i < cyc.size(); ++i) ASSERT_EQ(cyc[i], cyc[i - 1] + k);
    EXPECT_GT(rig.out[0]->stall_cycles, 0u);
    EXPECT_EQ(count_mismatches(rig.collected(m, n), reference_iim(img)), 0u);
  }
}

// ---------------------------------------------------------------- output width and overflow

// out_bits below eq. 13 is refused unless allowed; when allowed, a frame whose sums do not fit
// sets the sticky STATUS.OVERFLOW and counts every value that did not fit; the lanes carry the
// value modulo 2^out_bits.
TEST(IimOverflow, NarrowOutputFlagsAndCounts) {
  const int m = 640, n = 480;
  IimConfig cfg = config_for(m, n);
  cfg.out_bits = 24;  // eq. 13 needs 27 for 640x480
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg.allow_narrow_output = true;
  const cv::Mat img(n, m, CV_8U, cv::Scalar(255));
  Rig rig(cfg, img);
  rig.run();
  const cv::Mat ref = reference_iim(img);
  uint64_t expect_ovf = 0;
  cv::Mat wrapped = ref.clone();
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < m; ++x) {
      const uint32_t v = static_cast<uint32_t>(ref.at<int32_t>(y, x));
      if (v >= (1u << 24)) ++expect_ovf;
      wrapped.at<int32_t>(y, x) = static_cast<int32_t>(v & 0xFFFFFFu);
    }
  ASSERT_GT(expect_ovf, 0u);
  EXPECT_EQ(rig.core->overflow_values, expect_ovf);
  EXPECT_EQ(rig.core->overflow_frames, 1u);
  EXPECT_EQ(count_mismatches(rig.collected(m, n), wrapped), 0u);
  uint32_t v = 0;
  rig.core->regs().read(iim_regs::kStatus, v);
  EXPECT_EQ(v & iim_regs::kStatusOverflow, iim_regs::kStatusOverflow);
  rig.core->regs().read(iim_regs::kOvfCount, v);
  EXPECT_EQ(v, static_cast<uint32_t>(expect_ovf));
  // Write 1 to clear.
  rig.core->regs().write(iim_regs::kStatus, iim_regs::kStatusOverflow);
  rig.core->regs().read(iim_regs::kStatus, v);
  EXPECT_EQ(v & iim_regs::kStatusOverflow, 0u);
}

// A dark frame fits the narrow lane: no flag.
TEST(IimOverflow, DarkFrameFitsNarrowLane) {
  const int m = 640, n = 480;
  IimConfig cfg = config_for(m, n);
  cfg.out_bits = 24;
  cfg.allow_narrow_output = true;
  const cv::Mat img(n, m, CV_8U, cv::Scalar(54));  // 640*480*54 = 16588800 < 2^24
  Rig rig(cfg, img);
  rig.run();
  EXPECT_EQ(rig.core->overflow_values, 0u);
  EXPECT_EQ(rig.core->regs().get(iim_regs::kStatus) & iim_regs::kStatusOverflow, 0u);
  EXPECT_EQ(count_mismatches(rig.collected(m, n), reference_iim(img)), 0u);
}

// ---------------------------------------------------------------- registers and IRQ

TEST(IimRegs, StartDoneIdleAndIrq) {
  const int m = 32, n = 8;
  Rig rig(config_for(m, n), random_image(m, n, 8));
  RegBank& regs = rig.core->regs();
  uint32_t v = 0;
  regs.read(iim_regs::kCtrl, v);
  EXPECT_EQ(v, iim_regs::kCtrlIdle);
  regs.read(iim_regs::kWidth, v);
  EXPECT_EQ(v, 32u);
  regs.read(iim_regs::kOutBits, v);
  EXPECT_EQ(v, 32u);
  regs.write(iim_regs::kIer, iim_regs::kIrqDone);
  // Without START nothing is consumed.
  rig.eng.run_until([] { return false; }, 50);
  EXPECT_EQ(rig.core->beats_in, 0u);
  rig.start();
  regs.read(iim_regs::kCtrl, v);
  EXPECT_EQ(v, 0u);  // busy: neither idle nor done
  rig.eng.run_until([&] { return rig.core->irq(); }, 10000);
  EXPECT_FALSE(rig.core->busy());
  regs.read(iim_regs::kCtrl, v);
  EXPECT_EQ(v, iim_regs::kCtrlDone | iim_regs::kCtrlIdle);
  regs.read(iim_regs::kFrameCycles, v);
  EXPECT_EQ(v, model_steps(m, n) + kLatency);
  regs.read(iim_regs::kFrameCount, v);
  EXPECT_EQ(v, 1u);
  regs.write(iim_regs::kIsr, iim_regs::kIrqDone);  // clear on write 1
  EXPECT_FALSE(rig.core->irq());
  regs.read(iim_regs::kCtrl, v);
  EXPECT_EQ(v, iim_regs::kCtrlDone | iim_regs::kCtrlIdle);  // DONE stays until the next START
}

TEST(IimRegs, IrqMaskedByIer) {
  const int m = 32, n = 8;
  Rig rig(config_for(m, n), random_image(m, n, 9));
  rig.run();
  EXPECT_FALSE(rig.core->irq());
  EXPECT_EQ(rig.core->regs().get(iim_regs::kIsr), iim_regs::kIrqDone);
  rig.core->regs().write(iim_regs::kIer, iim_regs::kIrqDone);
  EXPECT_TRUE(rig.core->irq());
}

// A bad WIDTH/HEIGHT written by firmware refuses the frame: STATUS.BAD_SIZE, DONE and the IRQ,
// and no beat is consumed.
TEST(IimRegs, BadRuntimeSizeRefused) {
  const int m = 32, n = 8;
  Rig rig(config_for(m, n), random_image(m, n, 10));
  RegBank& regs = rig.core->regs();
  regs.write(iim_regs::kIer, iim_regs::kIrqDone);
  regs.write(iim_regs::kHeight, 6);
  rig.start();
  EXPECT_FALSE(rig.core->busy());
  EXPECT_TRUE(rig.core->irq());
  EXPECT_EQ(regs.get(iim_regs::kStatus), iim_regs::kStatusBadSize);
  rig.eng.run_until([] { return false; }, 20);
  EXPECT_EQ(rig.core->beats_in, 0u);
  EXPECT_EQ(rig.core->frames_refused, 1u);
  uint32_t v = 0;
  EXPECT_EQ(regs.read(0x3, v), RegStatus::AddressError);    // unaligned
  EXPECT_EQ(regs.read(0x100, v), RegStatus::AddressError);  // unknown
}

// Two frames back to back through the same instance: the second is as exact as the first.
TEST(IimRegs, TwoFramesBackToBack) {
  const int m = 40, n = 12;
  const cv::Mat a = random_image(m, n, 12), b = random_image(m, n, 13);
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 8, 2);
  std::array<AxisFifo*, 4> out{};
  for (int r = 0; r < 4; ++r) out[r] = &eng.make_fifo("m_axis" + std::to_string(r), 8, 2);
  IimCore core(config_for(m, n), in, out);
  std::vector<AxisBeat> beats = image_to_beats(a), second = image_to_beats(b);
  beats.insert(beats.end(), second.begin(), second.end());
  VectorSource src(in, beats);
  std::array<std::unique_ptr<VectorSink>, 4> sinks;
  eng.add(&src);
  eng.add(&core);
  for (int r = 0; r < 4; ++r) {
    sinks[r] = std::make_unique<VectorSink>(*out[r]);
    eng.add(sinks[r].get());
  }
  for (int f = 0; f < 2; ++f) {
    core.regs().write(iim_regs::kCtrl, iim_regs::kCtrlStart);
    eng.run_until([&] { return !core.busy(); }, 100000);
  }
  eng.run_until([] { return false; }, 5);
  EXPECT_EQ(core.frames, 2u);
  const cv::Mat ra = reference_iim(a), rb = reference_iim(b);
  const size_t per = m / 2 * n / 4;
  for (int r = 0; r < 4; ++r) {
    ASSERT_EQ(sinks[r]->beats.size(), 2 * per);
    for (size_t i = 0; i < 2 * per; ++i) {
      const cv::Mat& ref = i < per ? ra : rb;
      const size_t ii = i % per;
      const int k = static_cast<int>(ii) / (m / 2), j = static_cast<int>(ii) % (m / 2);
      const uint64_t d = sinks[r]->beats[i].data[0];
      ASSERT_EQ(d & 0xFFFFFFFFu, static_cast<uint32_t>(ref.at<int32_t>(4 * k + r, 2 * j)));
      ASSERT_EQ(d >> 32, static_cast<uint32_t>(ref.at<int32_t>(4 * k + r, 2 * j + 1)));
      ASSERT_EQ(sinks[r]->beats[i].last, j == m / 2 - 1);
      ASSERT_EQ(sinks[r]->beats[i].user, (ii == 0) ? 1u : 0u);
    }
  }
}

TEST(IimStats, RegisteredWithUnits) {
  const int m = 32, n = 8;
  Rig rig(config_for(m, n), random_image(m, n, 14));
  rig.run();
  StatsRegistry reg;
  rig.core->register_stats(reg, "iim");
  EXPECT_EQ(reg.get("iim.frames"), 1.0);
  EXPECT_EQ(reg.get("iim.beats_in"), 32.0);
  EXPECT_EQ(reg.get("iim.last_frame_cycles"), static_cast<double>(model_steps(m, n) + kLatency));
  EXPECT_EQ(reg.get("iim.utilisation"), 1.0);
  for (const auto& e : reg.entries()) {
    EXPECT_FALSE(e.unit.empty()) << e.name;
    EXPECT_FALSE(e.desc.empty()) << e.name;
  }
}
