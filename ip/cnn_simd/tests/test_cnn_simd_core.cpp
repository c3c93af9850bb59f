// The cycle-stepped SIMD CNN core against cnn_ref and the timing equations of the thesis.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <random>

#include "ip/cnn_simd/cnn_layout.h"
#include "ip/cnn_simd/cnn_ref.h"
#include "ip/cnn_simd/cnn_simd_core.h"
#include "platform/sim/stats.h"

using namespace zvp;
namespace cl = zvp::cnn_layout;
namespace cr = zvp::cnn_ref;
namespace rg = zvp::cnn_simd_regs;

namespace {

// Sends the ifmap groups of a layer in step order (for ng, for mg: group mg) without building
// the whole repeated stream; one beat every `interval` cycles from `start`.
class LayerSource final : public Tickable {
 public:
  LayerSource(AxisFifo& out, std::vector<std::vector<AxisBeat>> groups, unsigned ngs,
              unsigned interval = 1, uint64_t start = 0)
      : out_(out), groups_(std::move(groups)), ngs_(ngs), interval_(interval), start_(start) {}
  void tick(uint64_t cycle) override {
    if (done() || cycle < start_ || cycle < next_) return;
    if (out_.try_push(groups_[g_][i_])) {
      if (first_ == kNever) first_ = cycle;
      last_ = cycle;
      next_ = cycle + interval_;
      if (++i_ == groups_[g_].size()) {
        i_ = 0;
        if (++g_ == groups_.size()) {
          g_ = 0;
          ++rep_;
        }
      }
    }
  }
  bool done() const { return rep_ >= ngs_; }
  uint64_t first_ = kNever, last_ = 0;

 private:
  AxisFifo& out_;
  std::vector<std::vector<AxisBeat>> groups_;
  unsigned ngs_, interval_;
  uint64_t start_;
  size_t g_ = 0, i_ = 0;
  unsigned rep_ = 0;
  uint64_t next_ = 0;
};

struct Layer {
  CnnLayerParams p;
  std::vector<uint8_t> ifm;
  std::vector<int8_t> kern;
};

Layer make_layer(unsigned m, unsigned n, unsigned h, unsigned w, unsigned k, cr::Pool pool,
                 unsigned shift, unsigned seed) {
  Layer l;
  l.p.m = m;
  l.p.n = n;
  l.p.h = h;
  l.p.w = w;
  l.p.k = k;
  l.p.pool = pool;
  l.p.shift = shift;
  std::mt19937 rng(seed);
  l.ifm.resize(static_cast<size_t>(m) * h * w);
  for (auto& x : l.ifm) x = static_cast<uint8_t>(rng());
  l.kern.resize(static_cast<size_t>(n) * m * k * k);
  for (auto& x : l.kern) x = static_cast<int8_t>(rng());
  return l;
}

struct Harness {
  CycleEngine eng;
  AxisFifo* in;
  AxisFifo* kin;
  AxisFifo* out;
  std::unique_ptr<CnnSimdCore> core;
  std::unique_ptr<LayerSource> src;
  std::unique_ptr<VectorSource> ksrc;
  std::unique_ptr<VectorSink> sink;

  Harness(const CnnSimdConfig& cfg, const Layer& l, unsigned in_interval = 1,
          unsigned out_interval = 1, uint64_t in_start = 0) {
    in = &eng.make_fifo("s_axis_ifmap", cfg.t_m * 2, 2);
    kin = &eng.make_fifo("s_axis_kernel", 8, 2);
    out = &eng.make_fifo("m_axis_ofmap", cfg.t_n * 2, 2);
    core = std::make_unique<CnnSimdCore>(cfg, *in, *kin, *out);
    const unsigned mgs = l.p.m_padded(cfg) / cfg.t_m, ngs = l.p.n / cfg.t_n;
    std::vector<std::vector<AxisBeat>> groups;
    for (unsigned mg = 0; mg < mgs; ++mg)
      groups.push_back(cl::ifmap_group_beats(l.ifm, l.p.m, l.p.h, l.p.w, cfg.t_m, mg));
    src = std::make_unique<LayerSource>(*in, std::move(groups), ngs, in_interval, in_start);
    ksrc = std::make_unique<VectorSource>(
        *kin, cl::layer_kernel_beats(l.kern, l.p.m, l.p.n, l.p.k, cfg.t_m, cfg.t_n));
    sink = std::make_unique<VectorSink>(*out, out_interval);
    eng.add(src.get());
    eng.add(ksrc.get());
    eng.add(core.get());
    eng.add(sink.get());
    core->start(l.p);
  }
  uint64_t run(uint64_t max_cycles = 100000000) {
    // Runs until the core is done and the sink holds every beat.
    return eng.run_until(
        [&] { return core->done() && out->occupancy() == 0 && out->empty_and_quiet(); },
        max_cycles);
  }
  std::vector<uint8_t> result(const Layer& l) const {
    const bool pooled = l.p.pool != cr::Pool::kNone;
    return cl::decode_output_beats(sink->beats, l.p.n, pooled ? l.p.h / 2 : l.p.h,
                                   pooled ? l.p.w / 2 : l.p.w, core->config().t_n);
  }
};

CnnSimdConfig wide_config(unsigned k_max) {
  CnnSimdConfig c;
  c.k_max = k_max;
  c.dsp_budget = 100000;  // a device large enough for the buffer experiments
  c.bram36_budget = 100000;
  return c;
}

void expect_bit_exact(const CnnSimdConfig& cfg, const Layer& l) {
  Harness hw(cfg, l);
  hw.run();
  ASSERT_TRUE(hw.core->done());
  const auto want = cr::conv_layer(l.ifm, l.kern, l.p.m, l.p.n, l.p.h, l.p.w, l.p.k, l.p.shift,
                                   l.p.pool);
  const auto got = hw.result(l);
  ASSERT_EQ(got.size(), want.size());
  size_t bad = 0, nonzero = 0, sat = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    bad += got[i] != want[i];
    nonzero += want[i] != 0;
    sat += want[i] == 255;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(nonzero, want.size() / 4);  // the data exercise ReLU, the shift and saturation
  EXPECT_LT(sat, want.size() / 4);
  EXPECT_TRUE(hw.sink->beats.back().last);
}

}  // namespace

// 16x16, M = 16, N = 8, K = 3 on T_M = 8, T_N = 2: ns = 2 x 4 = 8 steps.
TEST(CnnSimdCore, ConvLayerBitExactNoPooling) {
  const Layer l = make_layer(16, 8, 16, 16, 3, cr::Pool::kNone, 11, 7);
  expect_bit_exact(CnnSimdConfig::xc7z020(), l);
}

TEST(CnnSimdCore, ConvLayerBitExactMaxPooling) {
  expect_bit_exact(CnnSimdConfig::xc7z020(), make_layer(16, 8, 16, 16, 3, cr::Pool::kMax, 11, 8));
}

TEST(CnnSimdCore, ConvLayerBitExactAveragePooling) {
  expect_bit_exact(CnnSimdConfig::xc7z020(), make_layer(16, 8, 16, 16, 3, cr::Pool::kAvg, 11, 9));
}

TEST(CnnSimdCore, ConvLayerBitExactTn8) {
  expect_bit_exact(CnnSimdConfig::xc7z045(), make_layer(16, 8, 12, 20, 3, cr::Pool::kNone, 11, 10));
}

// nr even (K = 5: pairs already aligned) and nr odd (K = 7: R_aux recoupling).
TEST(CnnSimdCore, Kernel5And7BitExact) {
  expect_bit_exact(wide_config(7), make_layer(8, 2, 12, 16, 5, cr::Pool::kNone, 12, 11));
  expect_bit_exact(wide_config(7), make_layer(8, 2, 10, 14, 7, cr::Pool::kNone, 12, 12));
}

// M = 12 with T_M = 8: padded to 16 and reported, the padded lanes read as zero.
TEST(CnnSimdCore, MNotMultipleOfTmIsPaddedAndReported) {
  const Layer l = make_layer(12, 4, 8, 8, 3, cr::Pool::kNone, 10, 13);
  expect_bit_exact(CnnSimdConfig::xc7z020(), l);
  Harness hw(CnnSimdConfig::xc7z020(), l);
  hw.eng.step();
  EXPECT_EQ(hw.core->regs().get(rg::kMPadded), 16u);
  EXPECT_EQ(hw.core->regs().get(rg::kSteps), 4u);  // 2 ifmap groups x 2 ofmap groups
  EXPECT_TRUE(hw.core->regs().get(rg::kStatus) & rg::kStatusMPadded);
}

// Equations (16) and (17), measured: kernels are loaded before the ifmaps start, so Window Ready
// is purely the buffer's. K = 3 follows (K-2)*FS + (K-1) for every FS.
TEST(CnnSimdCore, BufferLatencyAndFifoDepthK3) {
  for (unsigned fs : {3u, 8u, 14u, 28u, 56u, 112u}) {
    const Layer l = make_layer(8, 2, 4, 2 * fs, 3, cr::Pool::kNone, 8, fs);
    Harness hw(CnnSimdConfig::xc7z020(), l, 1, 1, 100);
    hw.run();
    EXPECT_EQ(hw.core->buffer_latency(), (3 - 2) * fs + (3 - 1)) << "FS " << fs;
    EXPECT_EQ(hw.core->fifo_depth(), fs - (3 - 1)) << "FS " << fs;
    EXPECT_EQ(hw.core->fifo_max_occupancy(), fs - (3 - 1)) << "FS " << fs;
    EXPECT_EQ(hw.core->kernel_wait_cycles, 0u);
  }
}

// K = 5 and 7: the FIFO depth is equation (16). The first window of a same-padded convolution
// is ready after nr*FS + floor((nr+1)/2) + 1 cycles, which equals equation (17) only for K = 3;
// for K = 5 and 7 it is FS+2 and 2FS+3 cycles earlier (see README).
TEST(CnnSimdCore, BufferLatencyAndFifoDepthK5K7) {
  for (unsigned k : {5u, 7u})
    for (unsigned fs : {7u, 12u, 28u}) {
      const Layer l = make_layer(8, 2, 8, 2 * fs, k, cr::Pool::kNone, 8, fs + k);
      Harness hw(wide_config(7), l, 1, 1, 200);
      hw.run();
      const unsigned nr = (k - 1) / 2;
      EXPECT_EQ(hw.core->fifo_depth(), fs - (k - 1)) << "K " << k << " FS " << fs;
      EXPECT_EQ(hw.core->fifo_max_occupancy(), fs - (k - 1)) << "K " << k << " FS " << fs;
      EXPECT_EQ(hw.core->buffer_latency(), nr * fs + (nr + 1) / 2 + 1) << "K " << k << " FS " << fs;
      const uint64_t eq17 = (k - 2) * fs + (k - 1);
      EXPECT_EQ(eq17 - hw.core->buffer_latency(), (nr - 1) * fs + (2 * nr - (nr + 1) / 2 - 1));
    }
}

// Figure 5.10: the first pooled value FS+1 cycles after the first value reaches the pooling.
TEST(CnnSimdCore, PoolingFirstResultAfterFsPlus1) {
  for (unsigned fs : {4u, 8u, 28u}) {
    const Layer l = make_layer(8, 2, 4, 2 * fs, 3, cr::Pool::kMax, 8, fs);
    Harness hw(CnnSimdConfig::xc7z020(), l);
    hw.run();
    EXPECT_EQ(hw.core->pool_latency(), fs + 1) << "FS " << fs;
  }
}

// One step at full rate: one window per cycle; the step takes the frame, the buffer latency and
// the pipeline, with exactly one starved cycle (the first beat is visible one cycle after it is
// sent).
TEST(CnnSimdCore, OneStepIsOneWindowPerCycle) {
  const Layer l = make_layer(8, 2, 16, 16, 3, cr::Pool::kNone, 8, 21);
  Harness hw(CnnSimdConfig::xc7z020(), l, 1, 1, 30);
  hw.run();
  const unsigned fs = 8, frame = 16 * fs;
  EXPECT_EQ(hw.core->windows, frame);
  const auto& c = hw.sink->cycles;
  ASSERT_EQ(c.size(), frame);
  for (size_t i = 1; i < c.size(); ++i) ASSERT_EQ(c[i], c[i - 1] + 1) << i;
  // first beat popped in cycle first_+1; Window Ready after the eq. 17 latency; the window goes
  // through the pipeline and the output register into the FIFO and the sink takes it a cycle on.
  const uint64_t first_pop = hw.src->first_ + 1;
  EXPECT_EQ(c.front(), first_pop + (fs + 2) + hw.core->pipeline_depth() + 2);
  EXPECT_EQ(hw.core->pipeline_depth(), 26u);
}

// Output throttled to one beat every 3 cycles: the sink sees exactly one beat per 3 cycles, the
// core runs longer by exactly its own out_stall_cycles.
TEST(CnnSimdCore, ThrottledOutput) {
  const Layer l = make_layer(8, 2, 16, 16, 3, cr::Pool::kNone, 8, 22);
  Harness ref(CnnSimdConfig::xc7z020(), l);
  ref.run();
  Harness thr(CnnSimdConfig::xc7z020(), l, 1, 3);
  thr.run();
  const size_t n = thr.sink->cycles.size();
  ASSERT_EQ(n, 128u);
  EXPECT_EQ(thr.sink->cycles.front(), ref.sink->cycles.front());
  EXPECT_EQ(thr.sink->cycles.back(), ref.sink->cycles.front() + 3 * (n - 1));
  EXPECT_EQ(ref.core->out_stall_cycles, 0u);
  EXPECT_GT(thr.core->out_stall_cycles, 0u);
  EXPECT_EQ(thr.core->busy_cycles, ref.core->busy_cycles + thr.core->out_stall_cycles);
  EXPECT_EQ(thr.result(l), ref.result(l));
}

// Input starved to one beat every 4 cycles: the last beat is taken exactly 4*(n-1) cycles after
// the first, and the extra run time is the core's own in_starve_cycles.
TEST(CnnSimdCore, StarvedInput) {
  const Layer l = make_layer(8, 2, 16, 16, 3, cr::Pool::kNone, 8, 23);
  Harness ref(CnnSimdConfig::xc7z020(), l);
  ref.run();
  Harness sl(CnnSimdConfig::xc7z020(), l, 4, 1);
  sl.run();
  EXPECT_EQ(sl.src->last_, sl.src->first_ + 4 * (128 - 1));
  EXPECT_EQ(ref.core->in_starve_cycles, 1u);
  // At full rate Window Ready (FS+2 = 10 cycles) comes before the 18 kernel words; the slow
  // input hides that wait, so the kernel-wait counter is part of the balance.
  EXPECT_GT(ref.core->kernel_wait_cycles, 0u);
  EXPECT_EQ(sl.core->kernel_wait_cycles, 0u);
  EXPECT_EQ(sl.core->busy_cycles, ref.core->busy_cycles + sl.core->in_starve_cycles -
                                      ref.core->in_starve_cycles - ref.core->kernel_wait_cycles);
  EXPECT_EQ(sl.core->in_starve_cycles, 1u + 3u * (128 - 1));
  EXPECT_EQ(sl.result(l), ref.result(l));
}

// Store Kernels needs K*K*T_M*T_N/8 = 18 words per step; with FS = 4 the buffer is ready after
// 6 cycles and waits for the kernels.
TEST(CnnSimdCore, KernelLoadingLongerThanBufferLatencyWaits) {
  const Layer l = make_layer(8, 2, 8, 8, 3, cr::Pool::kNone, 8, 24);
  Harness hw(CnnSimdConfig::xc7z020(), l);
  hw.run();
  EXPECT_EQ(hw.core->kernel_words, 18u);
  EXPECT_GT(hw.core->kernel_wait_cycles, 0u);
  const auto want = cr::conv_layer(l.ifm, l.kern, 8, 2, 8, 8, 3, 8, cr::Pool::kNone);
  EXPECT_EQ(hw.result(l), want);
}

static void run_and_check(Harness& h, const Layer& l) {
  h.run();
  ASSERT_TRUE(h.core->done());
  EXPECT_EQ(h.result(l), cr::conv_layer(l.ifm, l.kern, l.p.m, l.p.n, l.p.h, l.p.w, l.p.k,
                                        l.p.shift, l.p.pool));
}

// Store Kernels double buffering. A 4-step layer (M = 16, N = 4 on T_M = 8, T_N = 2) with FS = 4:
// the 18-word fetch of a step is longer than the buffer latency (FS + 2 = 6 cycles) but shorter
// than a step's 32 windows. With one bank every step waits for its own fetch after the previous
// step's last window; with two banks the next step's fetch runs during the current step, so only
// the first step waits, and each later step costs exactly what it costs with the kernels ready.
TEST(CnnSimdCore, TwoKernelBanksHideTheFetchOfLaterSteps) {
  const Layer l = make_layer(16, 4, 8, 8, 3, cr::Pool::kNone, 8, 31);
  const Layer one = make_layer(8, 2, 8, 8, 3, cr::Pool::kNone, 8, 31);  // one step
  CnnSimdConfig c1 = CnnSimdConfig::xc7z020(), c2 = c1;
  c1.kernel_banks = 1;
  c2.kernel_banks = 2;
  Harness h1(c1, l), h2(c2, l), s1(c1, one), s2(c2, one);
  run_and_check(h1, l);
  run_and_check(h2, l);
  run_and_check(s1, one);
  run_and_check(s2, one);
  EXPECT_EQ(h1.core->steps_done, 4u);
  EXPECT_EQ(h1.core->kernel_words, 4u * 18u);
  EXPECT_EQ(h2.core->kernel_words, 4u * 18u);
  // A single step is the same with one or two banks: the first fetch is never hidden.
  const uint64_t first_wait = s1.core->kernel_wait_cycles;
  EXPECT_EQ(s2.core->kernel_wait_cycles, first_wait);
  EXPECT_EQ(s2.core->busy_cycles, s1.core->busy_cycles);
  // The 18-word fetch starts with the buffer, which is ready after FS + 2 = 6 cycles.
  EXPECT_GT(first_wait, 0u);
  EXPECT_LE(first_wait, 18u - 6u + 2u);
  // One bank: every step exposes the same wait; two banks: only the first.
  EXPECT_EQ(h1.core->kernel_wait_cycles, 4 * first_wait);
  EXPECT_EQ(h2.core->kernel_wait_cycles, first_wait);
  // Every cycle saved is a wait cycle removed: nothing else changes.
  EXPECT_EQ(h1.core->busy_cycles - h2.core->busy_cycles, 3 * first_wait);
  EXPECT_EQ(h1.core->in_starve_cycles, h2.core->in_starve_cycles);
}

// When a step is shorter than the fetch (T_N = 8: 72 words, a 4 x 8 ifmap: 16 windows), two
// banks still hide part of it but the later steps wait too: the ping-pong cannot make the
// fetch faster than one word per cycle.
TEST(CnnSimdCore, TwoKernelBanksCannotHideAFetchLongerThanAStep) {
  const Layer l = make_layer(16, 8, 4, 8, 3, cr::Pool::kNone, 8, 32);
  CnnSimdConfig c1 = wide_config(3), c2 = c1;
  c1.t_n = c2.t_n = 8;
  c1.kernel_banks = 1;
  Harness h1(c1, l), h2(c2, l);
  run_and_check(h1, l);
  run_and_check(h2, l);
  ASSERT_EQ(h2.core->steps_done, 2u);
  // Step 1 waits in both; with two banks its fetch started while step 0 computed, so it waits
  // less, by the cycles step 0 ran after its own fetch had completed.
  EXPECT_GT(h2.core->kernel_wait_cycles, 0u);
  EXPECT_LT(h2.core->kernel_wait_cycles, h1.core->kernel_wait_cycles);
  EXPECT_EQ(h1.core->busy_cycles - h2.core->busy_cycles,
            h1.core->kernel_wait_cycles - h2.core->kernel_wait_cycles);
}

// The second bank costs storage: twice the bits, in the resource figures.
TEST(CnnSimdCore, KernelStoreResources) {
  CnnSimdConfig c = CnnSimdConfig::xc7z045();
  c.kernel_banks = 1;
  EXPECT_EQ(c.kernel_store_bits(), 9u * 8 * 8 * 8);  // 576 coefficients
  EXPECT_EQ(c.kernel_store_bram36(), 1u);
  c.kernel_banks = 2;
  EXPECT_EQ(c.kernel_store_bits(), 2u * 9 * 8 * 8 * 8);
  EXPECT_EQ(c.kernel_store_bram36(), 1u);  // 144 words of 64 bits fit one 512 x 72 RAMB36
  c.kernel_banks = 3;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// Block RAM the way synthesis maps a memory: the fewest RAMB18 of one aspect ratio.
TEST(CnnSimdCore, BlockRamOfTheThesisDesigns) {
  EXPECT_EQ(ramb18_for(36, 512), 1u);
  EXPECT_EQ(ramb18_for(72, 512), 2u);  // one RAMB36 in 512 x 72
  EXPECT_EQ(ramb18_for(18, 1024), 1u);
  EXPECT_EQ(ramb18_for(9, 2048), 1u);
  EXPECT_EQ(ramb18_for(1, 16385), 2u);
  EXPECT_EQ(ramb18_for(128, 25088), 195u);  // 13 x 2K x 9 deep, 15 wide
  // XC7Z020, T_M = 8, T_N = 2: line FIFOs 2 x (112 x 128 bit) = 2 x 4, Store Kernels one
  // RAMB36, Accumulate 224 x 112 words of 128 bits 195, pooling line 112 x 32 bit 1.
  const BramNeed a = CnnSimdConfig::xc7z020().bram();
  EXPECT_EQ(a.breakdown(), "line FIFOs 8, Store Kernels 2, Accumulate 195, pooling line 1 RAMB18");
  EXPECT_EQ(a.bram36(), 103u);
  EXPECT_EQ(CnnSimdConfig::xc7z020().dsps(), 220u);
  // XC7Z045, T_N = 8: the Accumulate memory of 512-bit words dominates: 725 RAMB18.
  const BramNeed b = CnnSimdConfig::xc7z045().bram();
  EXPECT_EQ(b.breakdown(), "line FIFOs 8, Store Kernels 2, Accumulate 725, pooling line 4 RAMB18");
  EXPECT_EQ(b.bram36(), 370u);
  EXPECT_EQ(CnnSimdConfig::xc7z045().dsps(), 880u);
  // Over the budget: the message names the resource, the need and the limit.
  CnnSimdConfig c = CnnSimdConfig::xc7z020();
  c.h_max = 448;
  try {
    c.validate();
    ADD_FAILURE() << "H_MAX = 448 fits 140 RAMB36";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("need 193 RAMB36 of block RAM"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("xc7z020 has 140 (bram36_budget)"), std::string::npos) << e.what();
  }
}

TEST(CnnSimdCore, DoneIrqAndRegisters) {
  const Layer l = make_layer(8, 2, 8, 8, 3, cr::Pool::kNone, 8, 25);
  Harness hw(CnnSimdConfig::xc7z020(), l);
  hw.core->regs().write(rg::kCtrl, rg::kCtrlIrqEn);
  EXPECT_FALSE(hw.core->irq());
  hw.eng.step();
  EXPECT_TRUE(hw.core->regs().get(rg::kStatus) & rg::kStatusBusy);
  hw.run();
  EXPECT_TRUE(hw.core->done());
  EXPECT_TRUE(hw.core->irq());
  EXPECT_FALSE(hw.core->regs().get(rg::kStatus) & rg::kStatusBusy);
  EXPECT_EQ(hw.core->regs().get(rg::kCycles), hw.core->busy_cycles);
  hw.core->regs().write(rg::kStatus, rg::kStatusDone);  // write 1 to clear
  EXPECT_FALSE(hw.core->irq());
  uint32_t v = 0;
  EXPECT_EQ(hw.core->regs().read(rg::kHwConfig, v), RegStatus::Ok);
  EXPECT_EQ(v, 8u | 2u << 8 | 3u << 16);
  EXPECT_EQ(hw.core->regs().read(0x100, v), RegStatus::AddressError);
}

// A bad layer written through the registers is refused with ERR and an interrupt.
TEST(CnnSimdCore, BadLayerThroughRegistersSetsErr) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("i", 16, 2);
  AxisFifo& kin = eng.make_fifo("k", 8, 2);
  AxisFifo& out = eng.make_fifo("o", 4, 2);
  CnnSimdCore core(CnnSimdConfig::xc7z020(), in, kin, out);
  eng.add(&core);
  core.regs().write(rg::kW, 15);  // odd W
  core.regs().write(rg::kCtrl, rg::kCtrlIrqEn | rg::kCtrlStart);
  EXPECT_EQ(core.regs().get(rg::kCtrl) & rg::kCtrlStart, 0u);  // self-clearing
  eng.step();
  EXPECT_FALSE(core.busy());
  EXPECT_TRUE(core.regs().get(rg::kStatus) & rg::kStatusErr);
  EXPECT_TRUE(core.irq());
}

TEST(CnnSimdCore, BadConfigsAreRejected) {
  auto msg = [](auto fn) {
    try {
      fn();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const CnnSimdConfig z20 = CnnSimdConfig::xc7z020();
  EXPECT_EQ(z20.dsps(), 220u);
  EXPECT_EQ(CnnSimdConfig::xc7z045().dsps(), 880u);
  CnnSimdConfig c = z20;
  c.t_n = 4;  // 440 DSPs on a 220-DSP device
  EXPECT_NE(msg([&] { c.validate(); }).find("T_N = 4 need 440 DSP48 slices"), std::string::npos);
  c = CnnSimdConfig::xc7z045();
  c.t_n = 10;
  EXPECT_NE(msg([&] { c.validate(); }).find("xc7z045 has 900 (dsp_budget)"), std::string::npos);
  c = z20;
  c.t_m = 7;
  EXPECT_NE(msg([&] { c.validate(); }).find("t_m = 7"), std::string::npos);
  c = wide_config(7);
  c.n_dmac = 1;  // 392 guarded accumulations > 256
  EXPECT_NE(msg([&] { c.validate(); }).find("n_dmac = 1"), std::string::npos);

  CnnLayerParams p;
  p.w = 15;
  EXPECT_NE(msg([&] { p.validate(z20); }).find("W = 15"), std::string::npos);
  p = CnnLayerParams{};
  p.k = 4;
  EXPECT_NE(msg([&] { p.validate(z20); }).find("K = 4"), std::string::npos);
  p.k = 5;  // beyond K_MAX = 3
  EXPECT_NE(msg([&] { p.validate(z20); }).find("K_MAX"), std::string::npos);
  p = CnnLayerParams{};
  p.n = 3;
  EXPECT_NE(msg([&] { p.validate(z20); }).find("N = 3"), std::string::npos);
  p = CnnLayerParams{};
  p.pool = cr::Pool::kStochastic;
  EXPECT_NE(msg([&] { p.validate(z20); }).find("stochastic"), std::string::npos);
  p = CnnLayerParams{};
  p.w = 226;  // FS = 113 > FS_MAX
  EXPECT_NE(msg([&] { p.validate(z20); }).find("FS_MAX"), std::string::npos);
  p = CnnLayerParams{};
  p.pool = cr::Pool::kMax;
  p.w = 18;  // FS = 9: pooled rows cannot be packed in pairs
  EXPECT_NE(msg([&] { p.validate(z20); }).find("W = 18"), std::string::npos);

  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("i", 8, 2);  // T_M = 8 needs 16 bytes
  AxisFifo& kin = eng.make_fifo("k", 8, 2);
  AxisFifo& out = eng.make_fifo("o", 4, 2);
  EXPECT_THROW(CnnSimdCore(z20, in, kin, out), std::invalid_argument);
}

TEST(CnnSimdCore, StatsAreRegistered) {
  const Layer l = make_layer(8, 2, 8, 8, 3, cr::Pool::kNone, 8, 26);
  Harness hw(CnnSimdConfig::xc7z020(), l);
  hw.run();
  StatsRegistry reg;
  hw.core->register_stats(reg, "cnn");
  EXPECT_EQ(reg.get("cnn.windows"), 32.0);
  EXPECT_EQ(reg.get("cnn.dsp_macs"), 32.0 * 144);
  EXPECT_EQ(reg.get("cnn.out_beats"), 32.0);
}

// The dot-product evaluation of the SIMD CE (default) against the packed DSP48 model
// (bit_level_dsp): the same ofmaps and the same cycle count, on random data and on the extreme
// operands (ifmaps 0/255, coefficients -128/127), for the SSE paths (T_M = 8, K = 3 and K = 5;
// with K = 3 both the 256-bit and the 128-bit vectors) and the scalar one (T_M = 4).
TEST(CnnSimdCore, DotProductEvaluationEqualsPackedDsp48Model) {
  struct Case {
    CnnSimdConfig cfg;
    Layer l;
  };
  std::vector<Case> cases;
  cases.push_back({CnnSimdConfig::xc7z045(), make_layer(16, 8, 12, 20, 3, cr::Pool::kNone, 11, 21)});
  Layer ext = make_layer(24, 8, 8, 16, 3, cr::Pool::kMax, 13, 22);
  std::mt19937 rng(5);
  for (auto& x : ext.ifm) x = (rng() & 1) ? 255 : 0;
  for (auto& x : ext.kern) x = (rng() % 3 == 0) ? -128 : 127;
  cases.push_back({CnnSimdConfig::xc7z045(), ext});
  cases.push_back({CnnSimdConfig::xc7z020(), make_layer(16, 6, 10, 12, 3, cr::Pool::kNone, 12, 25)});
  for (unsigned tn : {4u, 6u, 10u}) {  // every T_N the 256-bit path unrolls, and one it does not
    CnnSimdConfig c = CnnSimdConfig::xc7z045();
    c.t_n = tn;
    c.dsp_budget = 2000;
    cases.push_back({c, make_layer(12, 2 * tn, 8, 12, 3, cr::Pool::kNone, 12, 26 + tn)});
  }
  cases.push_back({wide_config(5), make_layer(8, 2, 10, 12, 5, cr::Pool::kNone, 12, 23)});
  CnnSimdConfig tm4 = CnnSimdConfig::xc7z020();
  tm4.t_m = 4;
  cases.push_back({tm4, make_layer(6, 4, 8, 12, 3, cr::Pool::kAvg, 10, 24)});
  for (size_t i = 0; i < cases.size(); ++i) {
    const Layer& l = cases[i].l;
    CnnSimdConfig packed = cases[i].cfg;
    packed.bit_level_dsp = true;
    CnnSimdConfig narrow = cases[i].cfg;
    narrow.wide_vectors = false;
    Harness fast(cases[i].cfg, l), slow(packed, l), mid(narrow, l);
    const uint64_t cf = fast.run(), cs = slow.run(), cm = mid.run();
    ASSERT_TRUE(fast.core->done() && slow.core->done() && mid.core->done()) << i;
    EXPECT_EQ(cf, cs) << i;
    EXPECT_EQ(cm, cs) << i;
    EXPECT_EQ(fast.core->busy_cycles, slow.core->busy_cycles) << i;
    const auto got = fast.result(l);
    EXPECT_EQ(got, slow.result(l)) << i;
    EXPECT_EQ(mid.result(l), got) << i;
    EXPECT_EQ(got, cr::conv_layer(l.ifm, l.kern, l.p.m, l.p.n, l.p.h, l.p.w, l.p.k, l.p.shift, l.p.pool))
        << i;
    size_t nonzero = 0;
    for (uint8_t v : got) nonzero += v != 0;
    EXPECT_GT(nonzero, got.size() / 8) << i;  // not all rectified away
  }
}

// VGG-16-like layer 56x56x128 -> 128 (T_M = 8, T_N = 2): simulated cycles per wall second and the
// wall time of the plain reference on the same layer; the results must agree.
TEST(CnnSimdCore, BenchmarkVggLayer56x56x128) {
  const Layer l = make_layer(128, 128, 56, 56, 3, cr::Pool::kNone, 14, 99);
  const CnnSimdConfig cfg = CnnSimdConfig::xc7z020();
  Harness hw(cfg, l);
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t cycles = hw.run();
  const auto t1 = std::chrono::steady_clock::now();
  const auto want = cr::conv_layer(l.ifm, l.kern, 128, 128, 56, 56, 3, 14, cr::Pool::kNone);
  const auto t2 = std::chrono::steady_clock::now();
  const double sim_s = std::chrono::duration<double>(t1 - t0).count();
  const double ref_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("[ BENCH    ] cnn_simd 56x56x128->128 K=3 T_M=8 T_N=2: %llu cycles (%u steps), "
              "%.3f s wall, %.2f M cycles/s, %.1f M packed DSP ops/s; cnn_ref %.3f s\n",
              static_cast<unsigned long long>(cycles), l.p.steps(cfg), sim_s, cycles / sim_s / 1e6,
              hw.core->dsp_macs / sim_s / 1e6, ref_s);
  EXPECT_EQ(hw.core->steps_done, 16u * 64u);
  EXPECT_EQ(hw.result(l), want);
}
