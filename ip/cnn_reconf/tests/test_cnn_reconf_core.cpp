// The cycle-stepped reconfigurable CNN core against the plain references (cnn_ref for stride 1
// with same padding, cnn_reconf_golden for stride and padding) and the timing of its
// micro-architecture (thesis section 5.4.1).
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "ip/cnn_reconf/cnn_reconf_core.h"
#include "ip/cnn_reconf/cnn_reconf_dots.h"
#include "ip/cnn_reconf/cnn_reconf_golden.h"
#include "ip/cnn_reconf/cnn_reconf_layout.h"
#include "ip/cnn_simd/cnn_ref.h"
#include "platform/sim/stats.h"

using namespace zvp;
namespace crl = zvp::cnn_reconf;
namespace gold = zvp::cnn_reconf_golden;
namespace rg = zvp::cnn_reconf_regs;

namespace {

struct Data {
  CnnReconfLayer l;
  std::vector<uint8_t> ifm;
  std::vector<int8_t> kern;
};

Data make(unsigned m, unsigned n, unsigned h, unsigned w, unsigned k, unsigned stride, unsigned pad,
          bool pool, unsigned shift, unsigned seed) {
  Data d;
  d.l.m = m;
  d.l.n = n;
  d.l.h = h;
  d.l.w = w;
  d.l.k = k;
  d.l.stride = stride;
  d.l.pad = pad;
  d.l.pool = pool;
  d.l.shift = shift;
  std::mt19937 rng(seed);
  d.ifm.resize(static_cast<size_t>(m) * h * w);
  for (auto& x : d.ifm) x = static_cast<uint8_t>(rng());
  d.kern.resize(static_cast<size_t>(n) * m * k * k);
  for (auto& x : d.kern) x = static_cast<int8_t>(rng());
  return d;
}

// Shift that keeps about half of the outputs in 1..254 for random data.
unsigned shift_for(unsigned m, unsigned k) {
  unsigned s = 0;
  while ((1u << s) < m * k * k * 40u) ++s;
  return s;
}

struct Harness {
  CycleEngine eng;
  AxisFifo* in;
  AxisFifo* kin;
  AxisFifo* out;
  std::unique_ptr<CnnReconfCore> core;
  std::unique_ptr<crl::LayerStreamer> src;
  std::unique_ptr<VectorSink> sink;
  const Data& d;

  Harness(const CnnReconfConfig& cfg, const Data& dd, unsigned in_interval = 1,
          uint64_t in_start = 0, unsigned out_interval = 1, unsigned k_interval = 1,
          uint64_t k_start = 0)
      : d(dd) {
    in = &eng.make_fifo("s_axis_ifmap", 8, 4);
    kin = &eng.make_fifo("s_axis_kernel", 8, 4);
    out = &eng.make_fifo("m_axis_ofmap", 8, 4);
    core = std::make_unique<CnnReconfCore>(cfg, *in, *kin, *out);
    src = std::make_unique<crl::LayerStreamer>(*in, *kin, d.l, cfg, d.ifm, d.kern, in_interval,
                                               in_start, k_interval, k_start);
    sink = std::make_unique<VectorSink>(*out, out_interval);
    eng.add(src.get());
    eng.add(core.get());
    eng.add(sink.get());
    core->start(d.l);
  }
  uint64_t run(uint64_t max_cycles = 50000000) {
    return eng.run_until([&] { return core->done() && out->empty_and_quiet(); }, max_cycles);
  }
  std::vector<uint8_t> result() const {
    return crl::decode_ofmaps(sink->beats, d.l, core->config());
  }
  // Every busy cycle is exactly one of these.
  uint64_t accounted() const {
    const CnnReconfCore& c = *core;
    return c.shift_cycles + c.hold_cycles + c.in_starve_cycles + c.kernel_wait_cycles +
           c.out_stall_cycles + c.drain_cycles;
  }
};

std::vector<uint8_t> golden(const Data& d) {
  const CnnReconfLayer& l = d.l;
  return gold::layer(d.ifm, d.kern, l.m, l.n, l.h, l.w, l.k, l.stride, l.pad, l.shift, l.pool);
}

void expect_bit_exact(const CnnReconfConfig& cfg, const Data& d) {
  Harness hw(cfg, d);
  hw.run();
  ASSERT_TRUE(hw.core->done());
  const auto want = golden(d);
  const auto got = hw.result();
  ASSERT_EQ(got.size(), want.size());
  size_t bad = 0, nonzero = 0, sat = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    bad += got[i] != want[i];
    nonzero += want[i] != 0;
    sat += want[i] == 255;
  }
  EXPECT_EQ(bad, 0u) << "K " << d.l.k;
  EXPECT_GT(nonzero, want.size() / 5) << "K " << d.l.k;  // ReLU, shift and clamp all exercised
  EXPECT_LT(sat, want.size() / 3) << "K " << d.l.k;
  EXPECT_TRUE(hw.sink->beats.back().last);
  EXPECT_EQ(hw.accounted(), hw.core->busy_cycles);
}

}  // namespace

// ---- bit exactness ----

// Every kernel size 1..7 on a 12x12 layer, M = 8, N = 8, stride 1, padding floor((K-1)/2):
// one T_M group for K <= 3, two for K = 4, 5, four for K = 6, 7.
class KernelSize : public ::testing::TestWithParam<unsigned> {};

TEST_P(KernelSize, BitExactAgainstGolden) {
  const unsigned k = GetParam();
  expect_bit_exact(CnnReconfConfig{},
                   make(8, 8, 12, 12, k, 1, (k - 1) / 2, false, shift_for(8, k), 100 + k));
}

// For odd K the padding is "same", which is what the plain int8 reference of the SIMD
// accelerator computes: the core matches cnn_ref::conv_layer too.
TEST(CnnReconfCore, OddKernelsMatchCnnRef) {
  for (unsigned k : {1u, 3u, 5u, 7u}) {
    const Data d = make(8, 8, 12, 12, k, 1, (k - 1) / 2, false, shift_for(8, k), 200 + k);
    Harness hw(CnnReconfConfig{}, d);
    hw.run();
    EXPECT_EQ(hw.result(), cnn_ref::conv_layer(d.ifm, d.kern, 8, 8, 12, 12, static_cast<int>(k),
                                               d.l.shift, cnn_ref::Pool::kNone))
        << "K " << k;
  }
}

// The same layers with every ConvMAC evaluated through its DSP netlist (Figure 5.15(b)).
TEST_P(KernelSize, DspNetlistsGiveTheSameResult) {
  const unsigned k = GetParam();
  CnnReconfConfig cfg;
  cfg.netlist_eval = true;
  expect_bit_exact(cfg, make(8, 8, 12, 12, k, 1, (k - 1) / 2, false, shift_for(8, k), 100 + k));
}

INSTANTIATE_TEST_SUITE_P(K1to7, KernelSize, ::testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u));

// Stride 2: a VGG-S conv1-like layer (7x7, stride 2, no padding, M = 3 on T_M = 2) and a 3x3
// stride-2 layer with padding.
TEST(CnnReconfCore, Stride2BitExact) {
  expect_bit_exact(CnnReconfConfig{}, make(3, 8, 17, 16, 7, 2, 0, false, shift_for(3, 7), 31));
  expect_bit_exact(CnnReconfConfig{}, make(8, 8, 12, 13, 3, 2, 1, false, shift_for(8, 3), 32));
  expect_bit_exact(CnnReconfConfig{}, make(4, 8, 11, 12, 5, 2, 2, false, shift_for(4, 5), 33));
}

// Padding smaller than "same" (VGG-S conv2: 5x5, pad 1) and the paddings in between.
TEST(CnnReconfCore, PaddingBelowSameBitExact) {
  expect_bit_exact(CnnReconfConfig{}, make(4, 8, 12, 12, 5, 1, 1, false, shift_for(4, 5), 41));
  expect_bit_exact(CnnReconfConfig{}, make(2, 8, 12, 12, 7, 1, 1, false, shift_for(2, 7), 42));
  expect_bit_exact(CnnReconfConfig{}, make(8, 8, 12, 12, 3, 1, 0, false, shift_for(8, 3), 43));
}

// 2x2 max pooling after ReLU, even and odd conv output sizes (odd: a partial last window).
TEST(CnnReconfCore, MaxPoolingBitExact) {
  expect_bit_exact(CnnReconfConfig{}, make(8, 8, 12, 12, 3, 1, 1, true, shift_for(8, 3), 51));
  expect_bit_exact(CnnReconfConfig{}, make(4, 8, 13, 13, 5, 1, 1, true, shift_for(4, 5), 52));
  expect_bit_exact(CnnReconfConfig{}, make(2, 8, 15, 14, 7, 2, 0, true, shift_for(2, 7), 53));
}

// Several ifmap and ofmap groups, M not a multiple of T_M: accumulation in the Ofmaps store
// across the groups and the masked lanes of the last group.
TEST(CnnReconfCore, ManyGroupsAndPartialLastGroup) {
  expect_bit_exact(CnnReconfConfig{}, make(20, 24, 10, 11, 3, 1, 1, false, shift_for(20, 3), 61));
  expect_bit_exact(CnnReconfConfig{}, make(7, 16, 10, 10, 5, 1, 2, false, shift_for(7, 5), 62));
  expect_bit_exact(CnnReconfConfig{}, make(5, 16, 9, 9, 7, 1, 3, false, shift_for(5, 7), 63));
}

// Fewer CEs (T_N = 2): narrower output beats.
TEST(CnnReconfCore, TwoCesBitExact) {
  CnnReconfConfig cfg;
  cfg.t_n = 2;
  expect_bit_exact(cfg, make(8, 6, 12, 12, 3, 1, 1, false, shift_for(8, 3), 71));
}

// The host's byte CE kernel (when it has one) and the portable int16 kernel on the plain bank
// layout: the same ofmaps and the same cycles, stalls and beats, for every kernel size, strides,
// pooling, several ifmap groups and T_N = 8, 3 and 2.
TEST(CnnReconfCore, ByteKernelAndPlainKernelRunTheSameLayer) {
  for (unsigned tn : {8u, 3u, 2u})
    for (unsigned k = 1; k <= 7; ++k) {
      const unsigned n = tn * 2, stride = k % 2 ? 1 : 2;
      const Data d = make(11, n, 13, 12, k, stride, (k - 1) / 2, k == 3, shift_for(11, k), 90 + k);
      CnnReconfConfig fast, plain;
      fast.t_n = plain.t_n = tn;
      plain.plain_dots = true;
      Harness a(fast, d), b(plain, d);
      a.run();
      b.run();
      ASSERT_TRUE(a.core->done() && b.core->done());
      SCOPED_TRACE(testing::Message() << "T_N " << tn << " K " << k);
      EXPECT_FALSE(b.core->byte_dots());
      const size_t len = (k * k * fast.tm_for(k) + 15) / 16 * 16;  // the RegArray padded to 16 values
      EXPECT_EQ(a.core->byte_dots(), crl::ce_dots_bytes_for(len, tn) != nullptr);
      EXPECT_EQ(a.result(), golden(d));
      EXPECT_EQ(a.result(), b.result());
      EXPECT_EQ(a.eng.cycle(), b.eng.cycle());
      EXPECT_EQ(a.core->busy_cycles, b.core->busy_cycles);
      EXPECT_EQ(a.core->shift_cycles, b.core->shift_cycles);
      EXPECT_EQ(a.core->hold_cycles, b.core->hold_cycles);
      EXPECT_EQ(a.core->in_starve_cycles, b.core->in_starve_cycles);
      EXPECT_EQ(a.core->kernel_wait_cycles, b.core->kernel_wait_cycles);
      EXPECT_EQ(a.core->out_stall_cycles, b.core->out_stall_cycles);
      EXPECT_EQ(a.core->in_beats, b.core->in_beats);
      EXPECT_EQ(a.core->out_beats, b.core->out_beats);
    }
}

// An odd T_N (3) has no vector finish: the plain path, bit-exact too, with several ifmap groups
// and border windows of every kind.
TEST(CnnReconfCore, OddCeCountBitExact) {
  CnnReconfConfig cfg;
  cfg.t_n = 3;
  expect_bit_exact(cfg, make(20, 6, 10, 11, 3, 1, 1, false, shift_for(20, 3), 73));
  expect_bit_exact(cfg, make(7, 9, 9, 9, 5, 2, 2, true, shift_for(7, 5), 74));
}

// T_M per kernel size from the config: the CE holds the ConvMACs of the largest need and every
// pattern packs its own T_M positions per beat; results stay bit-exact for every kernel size,
// stride, padding and pooling, with the DSP netlists and with the dot products.
TEST(CnnReconfCore, TileSizesPerKernelBitExact) {
  struct Tile {
    unsigned tn, k3, k5, k7;
  };
  for (const Tile t : {Tile{8, 4, 2, 1}, Tile{4, 8, 8, 4}, Tile{2, 1, 1, 8}, Tile{8, 2, 4, 2}}) {
    CnnReconfConfig cfg;
    cfg.t_n = t.tn, cfg.t_m_k3 = t.k3, cfg.t_m_k5 = t.k5, cfg.t_m_k7 = t.k7;
    SCOPED_TRACE(testing::Message() << "T_N " << t.tn << " T_M " << t.k3 << "/" << t.k5 << "/" << t.k7);
    expect_bit_exact(cfg, make(11, 8, 10, 9, 3, 1, 1, false, shift_for(11, 3), 81));
    expect_bit_exact(cfg, make(6, 8, 9, 10, 5, 2, 2, true, shift_for(6, 5), 82));
    expect_bit_exact(cfg, make(3, 8, 11, 11, 7, 2, 3, false, shift_for(3, 7), 83));
    expect_bit_exact(cfg, make(5, 8, 8, 8, 1, 1, 0, false, shift_for(5, 1), 84));
    cfg.netlist_eval = true;
    expect_bit_exact(cfg, make(9, 8, 7, 7, 7, 1, 3, false, shift_for(9, 7), 85));
    expect_bit_exact(cfg, make(9, 8, 7, 7, 4, 1, 1, false, shift_for(9, 4), 86));
  }
}

// The hardware follows the tile sizes: ConvMACs per CE, DSPs, RegArray, Line Shift Buffer word.
TEST(CnnReconfCore, TileSizesSizeTheHardware) {
  CnnReconfConfig c;  // the thesis's 8 CEs of four ConvMACs, 8/4/2
  EXPECT_EQ(c.convmacs(), 4u);
  EXPECT_EQ(c.dsps(), 1048u);
  EXPECT_EQ(c.regarray_bytes(), 2 * kRegArrayRegisters);
  EXPECT_EQ(c.lsb_word_bytes(), 16u);
  c.t_m_k3 = 4, c.t_m_k5 = 2, c.t_m_k7 = 1;  // half the PE: two ConvMACs, one final adder
  EXPECT_EQ(c.convmacs(), 2u);
  EXPECT_EQ(c.dsps(), 8u * (2 * 32 + 1 + 1));
  EXPECT_EQ(c.regarray_bytes(), 50u);  // 5 x 5 x 2
  c.t_m_k7 = 8;                        // K7 with 8 ifmaps: 16 ConvMACs, 7 x 7 x 8 RegArray bytes
  EXPECT_EQ(c.convmacs(), 16u);
  EXPECT_EQ(c.regarray_bytes(), 392u);
  EXPECT_EQ(c.lsb_word_bytes(), 48u);
  c.k_max = 5;  // no K7 pattern: it does not size the CE
  EXPECT_EQ(c.convmacs(), 2u);
  for (unsigned bad : {0u, 3u, 6u, 16u}) {
    CnnReconfConfig b;
    b.t_m_k5 = bad;
    EXPECT_THROW(b.validate(), std::invalid_argument) << bad;
  }
  // Block RAM of the thesis's design: the Line Shift Buffer's 222 words of 128 bits (Table
  // 5.3: 72 kbit), the Ofmaps store's 224 x 224 words of 8 x 32 bits, the pooling line.
  const BramNeed br = CnnReconfConfig().bram();
  EXPECT_EQ(br.breakdown(), "Line Shift Buffer 4, Ofmaps store 725, pooling line 2 RAMB18");
  EXPECT_EQ(br.bram36(), 366u);
  // T_M = 8 for K7 needs 16 ConvMACs per CE: more DSPs than the XCZU9EG has.
  CnnReconfConfig big;
  big.t_m_k7 = 8;
  try {
    big.validate();
    ADD_FAILURE() << "16 ConvMACs per CE fit 2520 DSPs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("need 4168 DSP48 slices (8 CEs of 16 ConvMACs, 521 per CE), xczu9eg has 2520"),
              std::string::npos) << e.what();
  }
  // The TM register reports the pattern's T_M, STEPS follows it.
  CnnReconfConfig h;
  h.t_m_k3 = 2;
  const Data d = make(8, 8, 12, 12, 3, 1, 1, false, 10, 5);
  Harness hw(h, d);
  hw.run();
  EXPECT_EQ(hw.core->regs().get(rg::kTm), 2u);
  EXPECT_EQ(hw.core->regs().get(rg::kSteps), 4u);  // ceil(8/2) x 8/8
  EXPECT_EQ(hw.core->regs().get(rg::kHwTm), 2u | 4u << 8 | 2u << 16 | 8u << 24);
  EXPECT_EQ(hw.result(), golden(d));
}

// ---- timing of the micro-architecture ----

namespace {
// Independent schedule of the buffer: the newest position each window needs (its bottom-right
// value, or the row's last column at the right padding) and the windows that need the same
// position as the one before (they leave without a shift).
struct Schedule {
  uint64_t need_first = 0, need_last = 0, holds = 0;
};
Schedule schedule(const CnnReconfLayer& l, unsigned steps) {
  Schedule s;
  const uint64_t hw = uint64_t{l.h} * l.w;
  uint64_t prev = ~0ull;
  for (unsigned st = 0; st < steps; ++st)
    for (unsigned r = 0; r < l.conv_h(); ++r)
      for (unsigned c = 0; c < l.conv_w(); ++c) {
        const uint64_t i = r * l.stride + l.k - 1 - l.pad;
        const uint64_t j = std::min<uint64_t>(c * l.stride + l.k - 1 - l.pad, l.w - 1);
        const uint64_t need = st * hw + i * l.w + j;
        if (prev == ~0ull) s.need_first = need;
        if (need == prev) ++s.holds;
        prev = need;
        s.need_last = need;
      }
  return s;
}
}  // namespace

// ConvMAC initial latencies of the text, measured on the first window of a layer.
TEST(CnnReconfCore, ConvMacLatencyMeasured) {
  const unsigned want[8] = {0, 16, 16, 16, 12, 12, 12, 12};
  for (unsigned k = 1; k <= 7; ++k) {
    const Data d = make(8, 8, 10, 10, k, 1, (k - 1) / 2, false, 10, k);  // outlives the harness
    Harness hw(CnnReconfConfig{}, d);
    hw.run();
    EXPECT_EQ(hw.core->measured_convmac_latency(), want[k]) << "K " << k;
    EXPECT_EQ(hw.core->convmac_latency(), want[k]) << "K " << k;
  }
}

// One step at full rate with the weights already in: the first window leaves the cycle after
// its newest value entered the RegArray, then one window per cycle; each row of windows costs
// the row's shifts plus one cycle per window at the right border that needs no new value.
// The first ofmap beat leaves ConvMAC + final chain + Ofmaps store + ReLU + output register
// later, and reaches the sink one cycle after.
TEST(CnnReconfCore, OneStepExactCycles) {
  struct Case {
    unsigned m, h, w, k, stride, pad;
  };
  for (const Case& c :
       {Case{8, 12, 12, 3, 1, 1}, Case{8, 12, 12, 1, 1, 0}, Case{4, 12, 12, 5, 1, 2},
        Case{2, 12, 12, 7, 1, 3}, Case{2, 16, 16, 7, 2, 0}, Case{4, 12, 12, 5, 1, 1}}) {
    const Data d = make(c.m, 8, c.h, c.w, c.k, c.stride, c.pad, false, 10, c.k);
    Harness hw(CnnReconfConfig{}, d, 1, 200);  // ifmaps start after the weights are loaded
    hw.run();
    const Schedule s = schedule(d.l, 1);
    const uint64_t first_pop = hw.src->first_ifmap_cycle + 1;  // a beat is visible a cycle on
    const unsigned depth = hw.core->pipeline_depth();
    EXPECT_EQ(depth, hw.core->convmac_latency() + 4 + 2 + 1);
    EXPECT_EQ(hw.core->first_window_cycle(), first_pop + s.need_first + 1) << "K " << c.k;
    // The last window also leaves without a shift: nothing more is needed.
    const uint64_t last_window = first_pop + s.need_last + s.holds + 1;
    EXPECT_EQ(hw.core->hold_cycles, s.holds + 1) << "K " << c.k;
    EXPECT_EQ(hw.core->shift_cycles, s.need_last + 1) << "K " << c.k;
    ASSERT_FALSE(hw.sink->cycles.empty());
    EXPECT_EQ(hw.sink->cycles.front(), hw.core->first_window_cycle() + depth + 2) << "K " << c.k;
    EXPECT_EQ(hw.sink->cycles.back(), last_window + depth + 2) << "K " << c.k;
    EXPECT_EQ(hw.core->busy_cycles, last_window + depth + 2) << "K " << c.k;  // started at 0
    EXPECT_EQ(hw.core->kernel_wait_cycles, 0u);
    EXPECT_EQ(hw.accounted(), hw.core->busy_cycles);
  }
}

// Steps stream back to back: the next frame enters the buffer below the current one (masked),
// the weights of the next step load into the other Kernels store bank meanwhile, so a 4-step
// layer runs exactly as one long frame: no bubble between steps, no kernel wait.
TEST(CnnReconfCore, StepsOverlapWithoutBubbles) {
  for (unsigned k : {3u, 5u, 7u}) {
    const unsigned tm = crl::tm_for(k);
    const Data d = make(2 * tm, 16, 12, 12, k, 1, (k - 1) / 2, false, 10, 300 + k);
    Harness hw(CnnReconfConfig{}, d, 1, 200);
    hw.run();
    ASSERT_EQ(d.l.steps(CnnReconfConfig{}), 4u);
    const Schedule s = schedule(d.l, 4);
    const uint64_t first_pop = hw.src->first_ifmap_cycle + 1;
    EXPECT_EQ(hw.core->busy_cycles,
              first_pop + s.need_last + s.holds + 1 + hw.core->pipeline_depth() + 2)
        << "K " << k;
    EXPECT_EQ(hw.core->kernel_wait_cycles, 0u) << "K " << k;
    EXPECT_EQ(hw.core->steps_done, 4u);
    EXPECT_EQ(hw.result(), golden(d)) << "K " << k;
  }
}

// Weights and ifmaps start together: the first window waits for the 72 weight beats of the
// first step (8 CEs x 8 ifmaps x 9 taps), exactly 72 - (need + 2) cycles.
TEST(CnnReconfCore, FirstStepWaitsForItsWeights) {
  const Data d = make(8, 8, 12, 12, 3, 1, 1, false, 10, 5);
  Harness hw(CnnReconfConfig{}, d);
  hw.run();
  EXPECT_EQ(crl::kernel_step_beats(d.l, CnnReconfConfig{}), 72u);
  EXPECT_EQ(hw.core->kernel_beats, 72u);
  const Schedule s = schedule(d.l, 1);
  EXPECT_EQ(hw.core->kernel_wait_cycles, 72u - (s.need_first + 2));
  EXPECT_EQ(hw.accounted(), hw.core->busy_cycles);
  EXPECT_EQ(hw.result(), golden(d));
}

// Slow weights (one beat every 4 cycles) on a layer of small frames: every step waits, and the
// waits are what the core counts.
TEST(CnnReconfCore, SlowWeightsAreKernelWaits) {
  const Data d = make(24, 16, 8, 8, 3, 1, 1, false, 10, 6);
  Harness ref(CnnReconfConfig{}, d, 1, 400);
  ref.run();
  Harness slow(CnnReconfConfig{}, d, 1, 400, 1, 4);
  slow.run();
  EXPECT_EQ(ref.core->kernel_wait_cycles, 0u);
  EXPECT_GT(slow.core->kernel_wait_cycles, 5u * 100u);
  // Shifts and holds are the layer's schedule, the same in both runs: the extra time is the
  // core's own kernel-wait and starve counts.
  EXPECT_EQ(slow.core->shift_cycles, ref.core->shift_cycles);
  EXPECT_EQ(slow.core->hold_cycles, ref.core->hold_cycles);
  const int64_t extra =
      static_cast<int64_t>(slow.core->busy_cycles) - static_cast<int64_t>(ref.core->busy_cycles);
  EXPECT_EQ(extra,
            static_cast<int64_t>(slow.core->kernel_wait_cycles + slow.core->in_starve_cycles) -
                static_cast<int64_t>(ref.core->kernel_wait_cycles + ref.core->in_starve_cycles));
  EXPECT_EQ(slow.accounted(), slow.core->busy_cycles);
  EXPECT_EQ(slow.result(), ref.result());
}

// Output throttled to one beat every 3 cycles: the sink sees exactly one beat per 3 cycles and
// the core runs longer by exactly its own out_stall_cycles.
TEST(CnnReconfCore, ThrottledOutput) {
  const Data d = make(8, 16, 12, 12, 3, 1, 1, false, 10, 22);
  Harness ref(CnnReconfConfig{}, d, 1, 200);
  ref.run();
  Harness thr(CnnReconfConfig{}, d, 1, 200, 3);
  thr.run();
  const auto& c = thr.sink->cycles;
  ASSERT_EQ(c.size(), 2u * 144u);
  EXPECT_EQ(c.front(), ref.sink->cycles.front());
  for (size_t i = 1; i < c.size(); ++i) ASSERT_EQ(c[i], c[i - 1] + 3) << i;
  EXPECT_EQ(ref.core->out_stall_cycles, 0u);
  EXPECT_GT(thr.core->out_stall_cycles, 0u);
  EXPECT_EQ(thr.core->busy_cycles, ref.core->busy_cycles + thr.core->out_stall_cycles);
  EXPECT_EQ(thr.accounted(), thr.core->busy_cycles);
  EXPECT_EQ(thr.result(), ref.result());
}

// Input starved to one beat every 4 cycles (K = 3: one position per beat): the last beat is
// taken exactly 4*(n-1) cycles after the first, and the extra run time is exactly the core's
// own in_starve_cycles (the right-border windows hide in the waits: holds are the same).
TEST(CnnReconfCore, StarvedInput) {
  const Data d = make(8, 8, 12, 12, 3, 1, 1, false, 10, 23);
  Harness ref(CnnReconfConfig{}, d, 1, 200);
  ref.run();
  Harness sl(CnnReconfConfig{}, d, 4, 200);
  sl.run();
  const uint64_t n = crl::ifmap_frame_beats(d.l, CnnReconfConfig{});
  ASSERT_EQ(n, 144u);
  EXPECT_EQ(sl.src->last_ifmap_cycle, sl.src->first_ifmap_cycle + 4 * (n - 1));
  EXPECT_EQ(sl.core->hold_cycles, ref.core->hold_cycles);
  EXPECT_EQ(sl.core->busy_cycles,
            ref.core->busy_cycles + sl.core->in_starve_cycles - ref.core->in_starve_cycles);
  EXPECT_GT(sl.core->in_starve_cycles, ref.core->in_starve_cycles + 2 * (n - 1));
  EXPECT_EQ(sl.accounted(), sl.core->busy_cycles);
  EXPECT_EQ(sl.result(), ref.result());
}

// K = 7 packs four positions of its two ifmaps per 64-bit beat: an ifmap stream at a quarter of
// the beat rate still keeps the buffer fed, the layer takes the same time.
TEST(CnnReconfCore, PackedInputK7NeedsAQuarterOfTheBeats) {
  const Data d = make(2, 8, 12, 12, 7, 1, 3, false, 10, 24);
  Harness ref(CnnReconfConfig{}, d, 1, 200);
  ref.run();
  Harness q(CnnReconfConfig{}, d, 4, 200);
  q.run();
  EXPECT_EQ(crl::ifmap_frame_beats(d.l, CnnReconfConfig{}), 36u);
  EXPECT_EQ(ref.core->in_beats, 36u);
  EXPECT_EQ(q.core->busy_cycles, ref.core->busy_cycles);
  EXPECT_EQ(q.result(), ref.result());
}

// ---- Line Shift Buffer ----

// One BRAM emulates K-1 line buffers of depth W-K: the pointer counter wraps every W-K shifts,
// the word is the concatenation of the K-1 line words (T_M bytes each), and the lines come out
// right for every K and W, including W = K (no memory word at all) and the widest W.
TEST(CnnReconfCore, LineShiftBufferDepthPerKAndW) {
  for (unsigned k = 2; k <= 7; ++k)
    for (unsigned w : {k, k + 1, 13u, 224u}) {
      const unsigned tm = crl::tm_for(k);
      const Data d = make(tm, 8, k + 1, w, k, 1, (k - 1) / 2, false, shift_for(tm, k), k * w);
      Harness hw(CnnReconfConfig{}, d);
      hw.run();
      EXPECT_EQ(hw.core->lsb_depth(), w - k) << "K " << k << " W " << w;
      EXPECT_EQ(hw.core->lsb_word_bytes(), (k - 1) * tm) << "K " << k;
      EXPECT_LE(hw.core->lsb_word_bytes(), 16u);  // one 128-bit word
      const uint64_t shifts = hw.core->shift_cycles;
      EXPECT_EQ(hw.core->lsb_pointer_wraps(), w > k ? shifts / (w - k) : 0u) << "K " << k;
      EXPECT_EQ(hw.result(), golden(d)) << "K " << k << " W " << w;
    }
}

// ---- registers, errors, stats ----

TEST(CnnReconfCore, DoneIrqAndRegisters) {
  const Data d = make(3, 16, 16, 16, 7, 2, 0, true, 10, 81);
  Harness hw(CnnReconfConfig{}, d);
  hw.core->regs().write(rg::kCtrl, rg::kCtrlIrqEn);
  EXPECT_FALSE(hw.core->irq());
  hw.eng.step();
  EXPECT_TRUE(hw.core->regs().get(rg::kStatus) & rg::kStatusBusy);
  EXPECT_EQ(hw.core->regs().get(rg::kTm), 2u);
  EXPECT_EQ(hw.core->regs().get(rg::kSteps), 2u * 2u);  // ceil(3/2) x 16/8
  // conv output (16-7)/2+1 = 5 per side, 2x2 max pooled (ceil) to 3
  EXPECT_EQ(hw.core->regs().get(rg::kOutH), 3u);
  EXPECT_EQ(hw.core->regs().get(rg::kOutW), 3u);
  hw.run();
  EXPECT_TRUE(hw.core->done());
  EXPECT_TRUE(hw.core->irq());
  EXPECT_FALSE(hw.core->regs().get(rg::kStatus) & rg::kStatusBusy);
  EXPECT_EQ(hw.core->regs().get(rg::kCycles), hw.core->busy_cycles);
  hw.core->regs().write(rg::kStatus, rg::kStatusDone);  // write 1 to clear
  EXPECT_FALSE(hw.core->irq());
  uint32_t v = 0;
  EXPECT_EQ(hw.core->regs().read(rg::kHwConfig, v), RegStatus::Ok);
  EXPECT_EQ(v, 8u | 7u << 8 | 224u << 16);
  EXPECT_EQ(hw.core->regs().read(0x100, v), RegStatus::AddressError);
  EXPECT_EQ(hw.result(), golden(d));
}

// A bad layer written through the registers is refused with ERR and an interrupt.
TEST(CnnReconfCore, BadLayerThroughRegistersSetsErr) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("i", 8, 2);
  AxisFifo& kin = eng.make_fifo("k", 8, 2);
  AxisFifo& out = eng.make_fifo("o", 8, 2);
  CnnReconfCore core(CnnReconfConfig{}, in, kin, out);
  eng.add(&core);
  core.regs().write(rg::kK, 5);
  core.regs().write(rg::kPad, 3);  // > floor((5-1)/2)
  core.regs().write(rg::kCtrl, rg::kCtrlIrqEn | rg::kCtrlStart);
  EXPECT_EQ(core.regs().get(rg::kCtrl) & rg::kCtrlStart, 0u);  // self-clearing
  eng.step();
  EXPECT_FALSE(core.busy());
  EXPECT_TRUE(core.regs().get(rg::kStatus) & rg::kStatusErr);
  EXPECT_TRUE(core.irq());
}

TEST(CnnReconfCore, BadConfigsAreRejected) {
  auto msg = [](auto fn) {
    try {
      fn();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const CnnReconfConfig def;
  EXPECT_EQ(def.dsps(), 1048u);  // 8 x (4 x 32 + 2 + 1)
  CnnReconfConfig c;
  c.t_n = 9;
  EXPECT_NE(msg([&] { c.validate(); }).find("t_n = 9"), std::string::npos);
  c = def;
  c.k_max = 9;
  EXPECT_NE(msg([&] { c.validate(); }).find("k_max = 9"), std::string::npos);
  c = def;
  c.w_max = 5;  // < k_max
  EXPECT_NE(msg([&] { c.validate(); }).find("w_max = 5"), std::string::npos);

  auto layer = [] {
    CnnReconfLayer l;
    l.m = 8, l.n = 8, l.h = 12, l.w = 12, l.k = 3, l.pad = 1;
    return l;
  };
  CnnReconfLayer l = layer();
  l.k = 8;
  EXPECT_NE(msg([&] { l.validate(def); }).find("K = 8"), std::string::npos);
  l = layer();
  l.n = 12;
  EXPECT_NE(msg([&] { l.validate(def); }).find("N = 12"), std::string::npos);
  l = layer();
  l.stride = 3;
  EXPECT_NE(msg([&] { l.validate(def); }).find("stride = 3"), std::string::npos);
  l = layer();
  l.pad = 2;
  EXPECT_NE(msg([&] { l.validate(def); }).find("pad = 2"), std::string::npos);
  l = layer();
  l.w = 225;
  EXPECT_NE(msg([&] { l.validate(def); }).find("W_MAX"), std::string::npos);
  l = layer();
  l.k = 7, l.pad = 3, l.w = 6;  // W < K: no Line Shift Buffer depth
  EXPECT_NE(msg([&] { l.validate(def); }).find("W = 6"), std::string::npos);
  l = layer();
  l.shift = 32;
  EXPECT_NE(msg([&] { l.validate(def); }).find("shift = 32"), std::string::npos);
  l = layer();
  l.m = 0;
  EXPECT_NE(msg([&] { l.validate(def); }).find("M = 0"), std::string::npos);
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("i", 16, 2);  // the ifmap stream is 64 bit
  AxisFifo& kin = eng.make_fifo("k", 8, 2);
  AxisFifo& out = eng.make_fifo("o", 8, 2);
  EXPECT_NE(msg([&] { CnnReconfCore core(def, in, kin, out); }).find("s_axis_ifmap"),
            std::string::npos);
}

TEST(CnnReconfCore, StatsAreRegistered) {
  const Data d = make(8, 8, 12, 12, 3, 1, 1, false, 10, 91);
  Harness hw(CnnReconfConfig{}, d);
  hw.run();
  StatsRegistry reg;
  hw.core->register_stats(reg, "cnnr");
  EXPECT_EQ(reg.get("cnnr.windows"), 144.0);
  EXPECT_EQ(reg.get("cnnr.macs"), 144.0 * 72 * 8);
  EXPECT_EQ(reg.get("cnnr.out_beats"), 144.0);
  EXPECT_EQ(reg.get("cnnr.in_beats"), 144.0);
  EXPECT_EQ(reg.get("cnnr.kernel_beats"), 72.0);
  EXPECT_EQ(reg.get("cnnr.busy_cycles"), static_cast<double>(hw.core->busy_cycles));
}
