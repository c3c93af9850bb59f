// StereoCore against the golden stereo_algo, and its timing against (n*m + latency) * h.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include "ip/stereo/stereo_algo.h"
#include "ip/stereo/stereo_core.h"
#include "ip/stereo/stereo_regs.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/stats.h"

namespace {

using zvp::AxisBeat;
using zvp::StereoCore;
using zvp::StereoCoreConfig;
namespace regs = zvp::stereo_regs;

struct Pair {
  unsigned width = 0, height = 0;
  std::vector<uint8_t> left, right;
};

// Textured left image; the right image is the left one shifted by a disparity that changes
// by region, plus noise, so that the matching has something to find.
Pair random_pair(unsigned width, unsigned height, unsigned max_disp, uint32_t seed) {
  std::mt19937 rng(seed);
  Pair p;
  p.width = width;
  p.height = height;
  p.left.resize(width * height);
  p.right.resize(width * height);
  for (auto& v : p.left) v = static_cast<uint8_t>(rng() & 0xFF);
  // Smooth a little so that the weights are not all zero.
  std::vector<uint8_t> l = p.left;
  for (unsigned r = 0; r < height; ++r)
    for (unsigned c = 1; c + 1 < width; ++c)
      p.left[r * width + c] = static_cast<uint8_t>(
          (l[r * width + c - 1] + 2 * l[r * width + c] + l[r * width + c + 1]) / 4);
  for (unsigned r = 0; r < height; ++r)
    for (unsigned c = 0; c < width; ++c) {
      const unsigned d = (c * 3 / width + r * 2 / height) % (max_disp + 1);
      const unsigned src = c + d < width ? c + d : width - 1;
      const int noise = static_cast<int>(rng() % 7) - 3;
      p.right[r * width + c] =
          static_cast<uint8_t>(std::clamp(int(p.left[r * width + src]) + noise, 0, 255));
    }
  return p;
}

std::vector<AxisBeat> to_beats(const std::vector<uint8_t>& px) {
  std::vector<AxisBeat> beats(px.size());
  for (size_t i = 0; i < px.size(); ++i) {
    beats[i].data[0] = px[i];
    beats[i].keep = 1;
    beats[i].user = i == 0;
    beats[i].last = i + 1 == px.size();
  }
  return beats;
}

struct RunResult {
  std::vector<uint8_t> disp;
  std::vector<AxisBeat> beats;
  std::vector<uint64_t> sink_cycles;
  uint64_t start_cycle = 0;
  uint64_t busy = 0, starve = 0, stall = 0, frame_start = 0, frame_end = 0, frame_cycles = 0;
  uint64_t cycles_run = 0, overflows = 0;
  double wall_s = 0;
};

struct RunOpts {
  unsigned src_interval = 1;
  unsigned sink_interval = 1;
  unsigned prefill = 4;  // cycles the sources run before START (inputs already waiting)
  unsigned fifo_depth = 4;
};

RunResult run_core(const StereoCoreConfig& cfg, const Pair& p, const RunOpts& o = RunOpts()) {
  zvp::CycleEngine eng;
  auto& fl = eng.make_fifo("left", 1, o.fifo_depth);
  auto& fr = eng.make_fifo("right", 1, o.fifo_depth);
  auto& fo = eng.make_fifo("disp", cfg.score_out ? 4 : 1, o.fifo_depth);
  zvp::VectorSource src_l(fl, to_beats(p.left), o.src_interval);
  zvp::VectorSource src_r(fr, to_beats(p.right), o.src_interval);
  StereoCore core(cfg, fl, fr, fo);
  zvp::VectorSink sink(fo, o.sink_interval, p.left.size());
  eng.add(&src_l);
  eng.add(&src_r);
  eng.add(&core);
  eng.add(&sink);
  for (unsigned i = 0; i < o.prefill; ++i) eng.step();
  RunResult r;
  r.start_cycle = eng.cycle();
  core.start();
  auto t0 = std::chrono::steady_clock::now();
  r.cycles_run = eng.run_until(
      [&] { return core.frames == 1 && sink.beats.size() == p.left.size(); }, 200'000'000ull);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.beats = sink.beats;
  r.sink_cycles = sink.cycles;
  for (const auto& b : sink.beats) r.disp.push_back(static_cast<uint8_t>(b.data[0]));
  r.busy = core.busy_cycles;
  r.starve = core.starve_cycles;
  r.stall = core.stall_cycles;
  r.overflows = core.num_overflows;
  r.frame_start = core.last_frame_start;
  r.frame_end = core.last_frame_end;
  uint32_t fc = 0;
  core.regs().read(regs::kFrameCycles, fc);
  r.frame_cycles = fc;
  return r;
}

StereoCoreConfig make_cfg(unsigned width, unsigned height, unsigned wt, unsigned w, unsigned dmin,
                          unsigned dmax, unsigned pl) {
  StereoCoreConfig c;
  c.width = width;
  c.height = height;
  c.wt = wt;
  c.w = w;
  c.dmin = dmin;
  c.dmax = dmax;
  c.pl = pl;
  return c;
}

void expect_framing(const RunResult& r) {
  ASSERT_FALSE(r.beats.empty());
  for (size_t i = 0; i < r.beats.size(); ++i) {
    ASSERT_EQ(r.beats[i].user, i == 0 ? 1u : 0u) << "beat " << i;
    ASSERT_EQ(r.beats[i].last, i + 1 == r.beats.size()) << "beat " << i;
  }
}

std::vector<uint8_t> load_gray(const std::string& name, unsigned& w, unsigned& h) {
  const std::string path = std::string(ZVP_TEST_DATA) + "/stereo/" + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  w = static_cast<unsigned>(m.cols);
  h = static_cast<unsigned>(m.rows);
  return std::vector<uint8_t>(m.data, m.data + m.total());
}

Pair crop_pair(const std::string& set, unsigned x0, unsigned y0, unsigned cw, unsigned ch) {
  unsigned w, h;
  auto l = load_gray(set + "_left.png", w, h);
  auto r = load_gray(set + "_right.png", w, h);
  Pair p;
  p.width = cw;
  p.height = ch;
  for (unsigned y = y0; y < y0 + ch; ++y)
    for (unsigned x = x0; x < x0 + cw; ++x) {
      p.left.push_back(l[y * w + x]);
      p.right.push_back(r[y * w + x]);
    }
  return p;
}

}  // namespace

// ---- bit-exactness ----------------------------------------------------------------------------

struct ExactCase {
  unsigned wt, w, dmin, dmax, pl;
};

class StereoCoreExact : public ::testing::TestWithParam<ExactCase> {};

TEST_P(StereoCoreExact, RandomPairMatchesGolden) {
  const ExactCase c = GetParam();
  const unsigned width = c.w + c.dmax + 17, height = 13;
  Pair p = random_pair(width, height, c.dmax, 1234 + c.wt * 7 + c.w);
  StereoCoreConfig cfg = make_cfg(width, height, c.wt, c.w, c.dmin, c.dmax, c.pl);
  RunResult r = run_core(cfg, p);
  auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), width, height, cfg.algo());
  ASSERT_EQ(r.disp.size(), gold.size());
  for (size_t i = 0; i < gold.size(); ++i) ASSERT_EQ(r.disp[i], gold[i]) << "pixel " << i;
  expect_framing(r);
}

INSTANTIATE_TEST_SUITE_P(Configs, StereoCoreExact,
                         ::testing::Values(ExactCase{3, 3, 0, 7, 1}, ExactCase{5, 5, 0, 15, 2},
                                           ExactCase{5, 3, 2, 9, 4}, ExactCase{7, 5, 0, 11, 3},
                                           ExactCase{3, 7, 1, 8, 8}, ExactCase{9, 9, 0, 5, 6},
                                           ExactCase{5, 5, 0, 31, 8}));

// The scored stream (keep_best uniqueness check): disparity | minD << 8 equals the golden
// disparity and score, on a Tsukuba crop and with the wrapping 21-bit numerator of Figure 3.12.
TEST(StereoCore, ScoredStreamMatchesGoldenScores) {
  Pair p = crop_pair("tsukuba", 100, 100, 96, 40);
  for (unsigned int_bits : {0u, 21u}) {
    StereoCoreConfig cfg = make_cfg(p.width, p.height, 5, 5, 0, 15, 4);
    cfg.score_out = true;
    cfg.diss_int_bits = int_bits;
    RunResult r = run_core(cfg, p);
    std::vector<uint32_t> score;
    auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), p.width, p.height, cfg.algo(),
                                      &score);
    ASSERT_EQ(r.beats.size(), gold.size());
    size_t nonzero = 0;
    for (size_t i = 0; i < gold.size(); ++i) {
      ASSERT_EQ(r.beats[i].data[0], zvp::stereo_stream::pack(gold[i], score[i])) << "pixel " << i;
      ASSERT_EQ(r.beats[i].keep, 0xFu);
      nonzero += score[i] != 0;
    }
    EXPECT_GT(nonzero, gold.size() / 2);
    expect_framing(r);
  }
  // The scored stream needs a 4-byte m_axis.
  zvp::CycleEngine eng;
  auto& a = eng.make_fifo("l", 1, 2);
  auto& b = eng.make_fifo("r", 1, 2);
  auto& c = eng.make_fifo("d", 1, 2);
  StereoCoreConfig cfg = make_cfg(p.width, p.height, 5, 5, 0, 15, 4);
  cfg.score_out = true;
  EXPECT_THROW(StereoCore(cfg, a, b, c), std::invalid_argument);
}

TEST(StereoCore, TsukubaCropMatchesGolden) {
  Pair p = crop_pair("tsukuba", 100, 100, 96, 40);
  for (auto [wt, w, pl] :
       {std::tuple{5u, 5u, 2u}, std::tuple{9u, 5u, 4u}, std::tuple{5u, 9u, 16u}}) {
    StereoCoreConfig cfg = make_cfg(p.width, p.height, wt, w, 0, 15, pl);
    RunResult r = run_core(cfg, p);
    auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), p.width, p.height, cfg.algo());
    EXPECT_EQ(r.disp, gold) << "WT=" << wt << " W=" << w << " Pl=" << pl;
  }
}

TEST(StereoCore, ConesCropMatchesGolden) {
  Pair p = crop_pair("cones", 150, 150, 120, 24);
  StereoCoreConfig cfg = make_cfg(p.width, p.height, 5, 5, 0, 59, 6);
  RunResult r = run_core(cfg, p);
  auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), p.width, p.height, cfg.algo());
  EXPECT_EQ(r.disp, gold);
}

TEST(StereoCore, PrintedHlsWidthsWrapLikeGolden) {
  // ap_ufixed<27,21> with the ap_uint<21> numerator of Figure 3.12: both models wrap the same.
  Pair p = crop_pair("tsukuba", 60, 150, 80, 20);
  StereoCoreConfig cfg = make_cfg(p.width, p.height, 5, 5, 0, 15, 4);
  cfg.diss_int_bits = 21;
  RunResult r = run_core(cfg, p);
  auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), p.width, p.height, cfg.algo());
  EXPECT_EQ(r.disp, gold);
}

// The vectorised evaluation (all levels of a pixel at once) against the shift codes of Figure
// 3.12 evaluated per partition: same disparities, scores, overflow count and cycles, also with
// throttled input and output and a wrapping numerator.
TEST(StereoCore, VectorisedLevelsEqualReferenceEvaluation) {
  Pair p = crop_pair("tsukuba", 60, 150, 80, 20);
  for (auto [wt, w, dmin, dmax, pl, int_bits] :
       {std::tuple{5u, 5u, 0u, 15u, 4u, 21u}, std::tuple{3u, 7u, 2u, 13u, 3u, 0u},
        std::tuple{5u, 15u, 0u, 7u, 2u, 0u}}) {
    for (unsigned throttle : {1u, 3u}) {
      StereoCoreConfig cfg = make_cfg(p.width, p.height, wt, w, dmin, dmax, pl);
      cfg.score_out = true;
      cfg.diss_int_bits = int_bits;
      RunOpts o;
      o.src_interval = throttle;
      o.sink_interval = throttle == 1 ? 1 : 5;
      RunResult fast = run_core(cfg, p, o);
      cfg.reference_eval = true;
      RunResult ref = run_core(cfg, p, o);
      ASSERT_EQ(fast.beats.size(), ref.beats.size());
      for (size_t i = 0; i < ref.beats.size(); ++i)
        ASSERT_EQ(fast.beats[i].data[0], ref.beats[i].data[0]) << "pixel " << i << " W=" << w;
      EXPECT_EQ(fast.sink_cycles, ref.sink_cycles);
      EXPECT_EQ(fast.busy, ref.busy);
      EXPECT_EQ(fast.starve, ref.starve);
      EXPECT_EQ(fast.stall, ref.stall);
      EXPECT_EQ(fast.overflows, ref.overflows);
      if (int_bits == 21) {
        EXPECT_GT(ref.overflows, 0u);
      }
    }
  }
}

// ---- timing ---------------------------------------------------------------------------------

TEST(StereoCore, FrameTakesExactlyPixelsPlusLatencyTimesH) {
  for (auto [wt, w, dmax, pl] :
       {std::tuple{5u, 5u, 31u, 2u}, std::tuple{3u, 3u, 15u, 16u}, std::tuple{7u, 5u, 11u, 3u}}) {
    const unsigned width = 48, height = 10;
    Pair p = random_pair(width, height, 4, 99);
    StereoCoreConfig cfg = make_cfg(width, height, wt, w, 0, dmax, pl);
    const uint64_t h = (dmax + 1) / pl;
    const uint64_t latency =
        width * ((wt - 1) / 2) + (wt - 1) / 2 + width * ((w - 1) / 2) + (w - 1) / 2;
    EXPECT_EQ(cfg.latency(), latency);
    RunResult r = run_core(cfg, p);
    const uint64_t expect = (uint64_t(width) * height + latency) * h;
    EXPECT_EQ(r.busy, expect) << "WT=" << wt << " W=" << w << " Pl=" << pl;
    EXPECT_EQ(r.frame_cycles, expect);
    EXPECT_EQ(r.frame_end - r.frame_start + 1, expect);
    EXPECT_EQ(r.frame_start, r.start_cycle);
    EXPECT_EQ(r.starve, 0u);
    EXPECT_EQ(r.stall, 0u);
    // First disparity at the end of iteration `latency`, then one every h cycles.
    ASSERT_EQ(r.sink_cycles.size(), size_t(width) * height);
    EXPECT_EQ(r.sink_cycles[0], r.start_cycle + latency * h + h);
    for (size_t i = 1; i < r.sink_cycles.size(); ++i)
      ASSERT_EQ(r.sink_cycles[i] - r.sink_cycles[i - 1], h) << "beat " << i;
  }
}

TEST(StereoCore, FrameNotDoneOneCycleEarly) {
  const unsigned width = 40, height = 9;
  Pair p = random_pair(width, height, 3, 5);
  StereoCoreConfig cfg = make_cfg(width, height, 5, 5, 0, 7, 2);
  zvp::CycleEngine eng;
  auto& fl = eng.make_fifo("left", 1, 4);
  auto& fr = eng.make_fifo("right", 1, 4);
  auto& fo = eng.make_fifo("disp", 1, 4);
  zvp::VectorSource sl(fl, to_beats(p.left)), sr(fr, to_beats(p.right));
  StereoCore core(cfg, fl, fr, fo);
  zvp::VectorSink sink(fo);
  eng.add(&sl);
  eng.add(&sr);
  eng.add(&core);
  eng.add(&sink);
  eng.step();
  eng.step();
  core.start();
  for (uint64_t i = 0; i + 1 < cfg.frame_cycles(); ++i) eng.step();
  EXPECT_EQ(core.frames, 0u);
  EXPECT_TRUE(core.busy());
  eng.step();
  EXPECT_EQ(core.frames, 1u);
  EXPECT_FALSE(core.busy());
}

TEST(StereoCore, ThrottledOutputStallsExactly) {
  const unsigned width = 40, height = 9, k = 7;
  Pair p = random_pair(width, height, 3, 21);
  StereoCoreConfig cfg = make_cfg(width, height, 5, 3, 0, 7, 4);  // h = 2
  const uint64_t h = cfg.h();
  RunOpts o;
  o.sink_interval = k;
  RunResult r = run_core(cfg, p, o);
  const uint64_t n_pix = uint64_t(width) * height;
  ASSERT_EQ(r.sink_cycles.size(), n_pix);
  // The sink sets the pace: one beat every k cycles from the first one on.
  EXPECT_EQ(r.sink_cycles[0], r.start_cycle + cfg.latency() * h + h);
  for (size_t i = 1; i < n_pix; ++i) ASSERT_EQ(r.sink_cycles[i] - r.sink_cycles[i - 1], k);
  // The core pushes its last beat as soon as the FIFO (depth 4) has room for it: right after
  // the sink took beat n - 1 - depth.
  const uint64_t depth = 4;
  EXPECT_EQ(r.frame_end, r.sink_cycles[n_pix - 1 - depth] + 1);
  EXPECT_EQ(r.busy, cfg.frame_cycles() + r.stall);
  EXPECT_EQ(r.busy, r.frame_end - r.start_cycle + 1);
  EXPECT_EQ(r.starve, 0u);
  EXPECT_GT(r.stall, 0u);
  auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), width, height, cfg.algo());
  EXPECT_EQ(r.disp, gold);
}

TEST(StereoCore, StarvedInputWaitsExactly) {
  const unsigned width = 40, height = 9, k = 5;
  Pair p = random_pair(width, height, 3, 22);
  StereoCoreConfig cfg = make_cfg(width, height, 5, 3, 0, 5, 2);  // h = 3 < k
  const uint64_t h = cfg.h();
  RunOpts o;
  o.src_interval = k;
  o.prefill = 0;  // START before the first beat: the sources push at cycles 0, k, 2k, ...
  RunResult r = run_core(cfg, p, o);
  const uint64_t n_pix = uint64_t(width) * height;
  // Pixel j is visible from cycle j*k + 1; the last one starts the last latency + 1
  // iterations, which then run unhindered.
  const uint64_t expect_busy = (n_pix - 1) * k + (cfg.latency() + 1) * h + 1;
  EXPECT_EQ(r.busy, expect_busy);
  EXPECT_EQ(r.starve, expect_busy - cfg.frame_cycles());
  EXPECT_EQ(r.stall, 0u);
  auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), width, height, cfg.algo());
  EXPECT_EQ(r.disp, gold);
}

// ---- configuration --------------------------------------------------------------------------

namespace {
void expect_invalid(StereoCoreConfig c, const std::string& needle) {
  try {
    c.validate();
    ADD_FAILURE() << "accepted, expected an error mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(StereoCoreConfig, RejectsBadParameters) {
  const StereoCoreConfig ok;
  EXPECT_NO_THROW(ok.validate());
  StereoCoreConfig c = ok;
  c.pl = 3;
  expect_invalid(c, "pl = 3");
  c = ok;
  c.pl = 0;
  expect_invalid(c, "pl = 0");
  c = ok;
  c.wt = 4;
  expect_invalid(c, "wt = 4");
  c = ok;
  c.w = 17;
  expect_invalid(c, "w = 17");
  c = ok;
  c.w = 1;
  expect_invalid(c, "w = 1");
  c = ok;
  c.width = 0;
  expect_invalid(c, "width = 0");
  c = ok;
  c.height = 0;
  expect_invalid(c, "height = 0");
  c = ok;
  c.width = 36;  // W + dmax = 36: the right buffers would not fit in a row
  expect_invalid(c, "width = 36");
  c = ok;
  c.height = 4;
  c.w = 7;
  expect_invalid(c, "height = 4");
  c = ok;
  c.dmin = 40;
  expect_invalid(c, "dmin = 40");
  c = ok;
  c.dmax = 300;
  c.width = 1000;
  expect_invalid(c, "dmax = 300");
  c = ok;
  c.max_width = 320;
  expect_invalid(c, "max_width = 320");
  zvp::AxisFifo a("a", 1, 2), b("b", 1, 2), o("o", 1, 2);
  c = ok;
  c.pl = 5;
  EXPECT_THROW(StereoCore(c, a, b, o), std::invalid_argument);
}

// ---- registers, interrupt -------------------------------------------------------------------

TEST(StereoCore, RegistersIrqAndRuntimeGeometry) {
  const unsigned width = 44, height = 9;
  Pair p = random_pair(width, height, 3, 8);
  StereoCoreConfig cfg = make_cfg(64, 20, 5, 5, 0, 7, 2);  // reset geometry differs
  zvp::CycleEngine eng;
  auto& fl = eng.make_fifo("left", 1, 4);
  auto& fr = eng.make_fifo("right", 1, 4);
  auto& fo = eng.make_fifo("disp", 1, 4);
  zvp::VectorSource sl(fl, to_beats(p.left)), sr(fr, to_beats(p.right));
  StereoCore core(cfg, fl, fr, fo);
  zvp::VectorSink sink(fo);
  eng.add(&sl);
  eng.add(&sr);
  eng.add(&core);
  eng.add(&sink);
  auto& rb = core.regs();
  uint32_t v = 0;
  ASSERT_EQ(rb.read(regs::kCtrl, v), zvp::RegStatus::Ok);
  EXPECT_EQ(v, regs::kCtrlIdle);
  EXPECT_EQ(rb.read(0x40, v), zvp::RegStatus::AddressError);
  rb.read(regs::kConfig, v);
  EXPECT_EQ(v, 5u | (5u << 4) | (2u << 8) | (8u << 16));
  // A range that does not match the synthesised dr is refused.
  rb.write(regs::kDmax, 9);
  rb.write(regs::kCtrl, regs::kCtrlStart);
  eng.step();
  rb.read(regs::kStatus, v);
  EXPECT_EQ(v, regs::kStatusCfgError);
  EXPECT_FALSE(core.busy());
  rb.write(regs::kStatus, regs::kStatusCfgError);
  rb.write(regs::kDmax, 7);
  rb.write(regs::kWidth, width);
  rb.write(regs::kHeight, height);
  rb.write(regs::kIer, regs::kIerFrameDone);
  rb.write(regs::kCtrl, regs::kCtrlStart);
  eng.run_until([&] { return core.frames == 1; }, 1'000'000);
  EXPECT_TRUE(core.irq());
  rb.read(regs::kCtrl, v);
  EXPECT_EQ(v, regs::kCtrlDone | regs::kCtrlIdle);
  rb.read(regs::kFrameCycles, v);
  EXPECT_EQ(v, (uint64_t(width) * height + cfg.latency_for(width)) * 4);
  rb.write(regs::kStatus, regs::kStatusFrameDone);
  EXPECT_FALSE(core.irq());
  eng.run_until([&] { return sink.beats.size() == p.left.size(); }, 100);
  std::vector<uint8_t> disp;
  for (auto& b : sink.beats) disp.push_back(static_cast<uint8_t>(b.data[0]));
  StereoCoreConfig run = cfg;
  run.width = width;
  run.height = height;
  EXPECT_EQ(disp, zvp::stereo_disparity(p.left.data(), p.right.data(), width, height, run.algo()));
}

TEST(StereoCore, AutoRestartRunsBackToBackFrames) {
  const unsigned width = 40, height = 9;
  Pair a = random_pair(width, height, 3, 31), b = random_pair(width, height, 3, 32);
  StereoCoreConfig cfg = make_cfg(width, height, 3, 5, 0, 7, 4);
  std::vector<uint8_t> l = a.left, r = a.right;
  l.insert(l.end(), b.left.begin(), b.left.end());
  r.insert(r.end(), b.right.begin(), b.right.end());
  zvp::CycleEngine eng;
  auto& fl = eng.make_fifo("left", 1, 4);
  auto& fr = eng.make_fifo("right", 1, 4);
  auto& fo = eng.make_fifo("disp", 1, 4);
  zvp::VectorSource sl(fl, to_beats(l)), sr(fr, to_beats(r));
  StereoCore core(cfg, fl, fr, fo);
  zvp::VectorSink sink(fo);
  eng.add(&sl);
  eng.add(&sr);
  eng.add(&core);
  eng.add(&sink);
  eng.step();
  eng.step();
  core.regs().write(regs::kCtrl, regs::kCtrlStart | regs::kCtrlAutoRestart);
  eng.run_until([&] { return core.frames == 1; }, 1'000'000);
  const uint64_t first_end = core.last_frame_end;
  core.regs().write(regs::kCtrl, 0);  // the frame already restarted; stop after it
  eng.run_until([&] { return core.frames == 2; }, 1'000'000);
  eng.run_until([&] { return sink.beats.size() == 2 * a.left.size(); }, 100);
  ASSERT_EQ(sink.beats.size(), 2 * a.left.size());
  std::vector<uint8_t> d1, d2;
  for (size_t i = 0; i < sink.beats.size(); ++i)
    (i < a.left.size() ? d1 : d2).push_back(static_cast<uint8_t>(sink.beats[i].data[0]));
  EXPECT_EQ(d1, zvp::stereo_disparity(a.left.data(), a.right.data(), width, height, cfg.algo()));
  EXPECT_EQ(d2, zvp::stereo_disparity(b.left.data(), b.right.data(), width, height, cfg.algo()));
  // The second frame starts in the cycle after the first one ended, and no third one follows.
  EXPECT_EQ(core.last_frame_start, first_end + 1);
  EXPECT_EQ(core.last_frame_end, first_end + cfg.frame_cycles());
  EXPECT_EQ(core.busy_cycles, 2 * cfg.frame_cycles());
  EXPECT_FALSE(core.busy());
}

TEST(StereoCore, RegistersItsStatistics) {
  zvp::AxisFifo a("a", 1, 2), b("b", 1, 2), o("o", 1, 2);
  StereoCore core(StereoCoreConfig(), a, b, o);
  zvp::StatsRegistry reg;
  core.register_stats(reg, "stereo");
  for (const char* n : {"stereo.busy_cycles", "stereo.starve_cycles", "stereo.stall_cycles",
                        "stereo.pixels_out", "stereo.utilisation", "stereo.num_overflows"})
    EXPECT_NE(reg.find(n), nullptr) << n;
  EXPECT_EQ(reg.get("stereo.utilisation"), 0.0);
}

// ---- speed ----------------------------------------------------------------------------------

TEST(StereoCore, BenchmarkVgaFramePl2) {
  unsigned w, h;
  auto l = load_gray("cones_left.png", w, h);
  auto r = load_gray("cones_right.png", w, h);
  cv::Mat ml(h, w, CV_8U, l.data()), mr(h, w, CV_8U, r.data()), vl, vr;
  cv::resize(ml, vl, cv::Size(640, 480), 0, 0, cv::INTER_LINEAR);
  cv::resize(mr, vr, cv::Size(640, 480), 0, 0, cv::INTER_LINEAR);
  Pair p;
  p.width = 640;
  p.height = 480;
  p.left.assign(vl.data, vl.data + vl.total());
  p.right.assign(vr.data, vr.data + vr.total());
  StereoCoreConfig cfg = make_cfg(640, 480, 5, 5, 0, 31, 2);
  RunResult res = run_core(cfg, p);
  auto t0 = std::chrono::steady_clock::now();
  auto gold = zvp::stereo_disparity(p.left.data(), p.right.data(), 640, 480, cfg.algo());
  const double algo_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "640x480 Pl=2 dr=32 WT=W=5: %llu cycles (formula %llu) in %.2f s = %.2f M cycles/s;"
      " stereo_algo %.2f s; core/algo %.2f\n",
      static_cast<unsigned long long>(res.busy),
      static_cast<unsigned long long>(cfg.frame_cycles()), res.wall_s,
      res.cycles_run / res.wall_s / 1e6, algo_s, res.wall_s / algo_s);
  EXPECT_EQ(res.busy, cfg.frame_cycles());
  EXPECT_EQ(res.disp, gold);
}
