// Structure of the reconfigurable buffer and CE (thesis section 5.4.1): RegArray packing and
// Table 5.3 BRAM figures (Figure 5.14), ConvMAC netlists and latencies (Figure 5.15).
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <random>
#include <set>

#include "ip/cnn_reconf/cnn_reconf_convmac.h"
#include "ip/cnn_reconf/cnn_reconf_core.h"
#include "ip/cnn_reconf/cnn_reconf_dots.h"
#include "ip/cnn_reconf/cnn_reconf_layout.h"

using namespace zvp;
namespace crl = zvp::cnn_reconf;

// 50 16-bit registers: all used for K = 5 (5x5 words of 4 bytes), one bypassed for K = 7
// (7x7 words of 2 bytes), 14 for K = 3 (3x3 words of 8 bytes).
TEST(CnnReconfStructure, RegArrayPacking) {
  EXPECT_EQ(kRegArrayRegisters, 50u);
  EXPECT_EQ(regarray_registers_used(3), 36u);
  EXPECT_EQ(regarray_registers_used(5), 50u);
  EXPECT_EQ(regarray_registers_used(7), 49u);
  EXPECT_EQ(kRegArrayRegisters - regarray_registers_used(3), 14u);
  EXPECT_EQ(kRegArrayRegisters - regarray_registers_used(7), 1u);
  for (unsigned k = 1; k <= 7; ++k) EXPECT_LE(regarray_registers_used(k), 50u) << "K " << k;
  EXPECT_EQ(crl::tm_for(1), 8u);
  EXPECT_EQ(crl::tm_for(3), 8u);
  EXPECT_EQ(crl::tm_for(5), 4u);
  EXPECT_EQ(crl::tm_for(7), 2u);
}

// Table 5.3 for W = 224: theoretical kbits, implemented BRAMs (x 18 Kb units) and the
// underutilization of the traditional K-1 FIFO design and of the single Line Shift Buffer.
TEST(CnnReconfStructure, Table53BramForW224) {
  struct Row {
    unsigned k;
    double theo, trad_kbits, trad_under, ours_under;
  };
  for (const Row& r : {Row{3, 27.62, 144, 80.8, 61.6}, Row{5, 27.37, 144, 81.0, 62.0},
                       Row{7, 20.34, 108, 81.16, 71.7}}) {
    const LineBufferBram t = traditional_line_buffer_bram(r.k, 224);
    const LineBufferBram o = reconf_line_buffer_bram(r.k, 224);
    EXPECT_NEAR(t.kbits(), r.theo, 0.01) << "K " << r.k;
    EXPECT_EQ(o.bits, t.bits) << "K " << r.k;  // same bits stored, different BRAMs
    EXPECT_EQ(t.actual_kbits(), r.trad_kbits) << "K " << r.k;
    EXPECT_EQ(o.actual_kbits(), 72.0) << "K " << r.k;
    EXPECT_NEAR(100 * t.underutilization(), r.trad_under, 0.05) << "K " << r.k;
    EXPECT_NEAR(100 * o.underutilization(), r.ours_under, 0.05) << "K " << r.k;
  }
  // "saves up to 72 kbits"; "underutilization reduced by up to 19%".
  double saved = 0, reduced = 0;
  for (unsigned k : {3u, 5u, 7u}) {
    const LineBufferBram t = traditional_line_buffer_bram(k, 224);
    const LineBufferBram o = reconf_line_buffer_bram(k, 224);
    saved = std::max(saved, t.actual_kbits() - o.actual_kbits());
    reduced = std::max(reduced, 100 * (t.underutilization() - o.underutilization()));
  }
  EXPECT_EQ(saved, 72.0);
  EXPECT_NEAR(reduced, 19.2, 0.05);
}

// A wider buffer needs more depth: past 512 + 2 columns the single memory doubles.
TEST(CnnReconfStructure, LineShiftBufferBramGrowsWithDepth) {
  EXPECT_EQ(reconf_line_buffer_bram(3, 514).units18, 4u);
  EXPECT_EQ(reconf_line_buffer_bram(3, 515).units18, 8u);
  EXPECT_EQ(traditional_line_buffer_bram(3, 1027).units18, 8u);
  EXPECT_EQ(traditional_line_buffer_bram(3, 1028).units18, 16u);
  EXPECT_EQ(reconf_line_buffer_bram(1, 224).bits, 0u);  // K = 1 has no lines
}

// ConvMAC netlists: 32 DSPs, the products per pattern, the text's latencies.
TEST(CnnReconfStructure, ConvMacNetlists) {
  const crl::ConvMacNetlist k3(crl::Pattern::kK3, false), k5(crl::Pattern::kK5, false),
      k7a(crl::Pattern::kK7, false), k7b(crl::Pattern::kK7, true);
  for (const auto* n : {&k3, &k5, &k7a, &k7b}) {
    EXPECT_EQ(n->nodes().size(), crl::kDspsPerConvMac);
    std::set<std::string> names;
    for (const auto& d : n->nodes()) names.insert(d.name);
    EXPECT_EQ(names.size(), 32u);
    EXPECT_TRUE(names.count("DSP17") && names.count("DSP_A") && names.count("DSP_P"));
    EXPECT_FALSE(names.count("DSP_J") || names.count("DSP_K"));
  }
  EXPECT_EQ(k3.latency(), 16u);
  EXPECT_EQ(k5.latency(), 12u);
  EXPECT_EQ(k7a.latency(), 12u);
  EXPECT_EQ(k7b.latency(), 12u);
  EXPECT_EQ(k3.nodes()[k3.output()].name, "DSP_P");
  EXPECT_EQ(k5.nodes()[k5.output()].name, "DSP_G");
  EXPECT_EQ(k3.slots(), 18u);
  EXPECT_EQ(k5.slots(), 25u);
  EXPECT_EQ(k7a.slots() + k7a.slots() + k7b.slots() + k7b.slots(), 98u);  // 24+24+25+25
  EXPECT_EQ(k3.active_dsps(), 32u);
  EXPECT_EQ(k5.active_dsps(), 32u);
  EXPECT_EQ(k7a.active_dsps(), 31u);  // DSP17 idle in the first two ConvMACs
  EXPECT_EQ(k7b.active_dsps(), 32u);
  const auto b7 = crl::convmac_bounds(crl::Pattern::kK7);
  EXPECT_EQ(b7[1] - b7[0], k7a.slots());
  EXPECT_EQ(b7[3] - b7[2], k7b.slots());
  EXPECT_EQ(crl::kFinalChainLatency, 4u);
}

// Each netlist sums exactly its products: every slot feeds the output once.
TEST(CnnReconfStructure, NetlistsSumEveryProductOnce) {
  std::mt19937 rng(5);
  for (auto p : {crl::Pattern::kK3, crl::Pattern::kK5, crl::Pattern::kK7})
    for (bool second : {false, true}) {
      const crl::ConvMacNetlist nl(p, second);
      for (int trial = 0; trial < 50; ++trial) {
        int16_t win[crl::kSlotStride] = {}, coef[crl::kSlotStride] = {};
        int64_t want = 0;
        for (unsigned i = 0; i < nl.slots(); ++i) {
          win[i] = static_cast<int16_t>(rng() & 0xFF);
          coef[i] = static_cast<int16_t>(static_cast<int8_t>(rng()));
          want += int64_t{win[i]} * coef[i];
        }
        ASSERT_EQ(nl.evaluate(win, coef), want);
      }
      // A single product shows up alone: no slot is counted twice.
      for (unsigned i = 0; i < nl.slots(); ++i) {
        int16_t win[crl::kSlotStride] = {}, coef[crl::kSlotStride] = {};
        win[i] = 3;
        coef[i] = 5;
        ASSERT_EQ(nl.evaluate(win, coef), 15) << "slot " << i;
      }
    }
}

// Every CE dot-product kernel the host runs (portable, AVX2, AVX-512) gives the plain sums, for
// each T_N and the padded lengths of the patterns, on random int8 windows and coefficients
// (including the extremes, where a wrong lane order or a lost CE would show).
TEST(CnnReconfStructure, CeDotKernelsAgree) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> v(-128, 127);
  const auto kernels = crl::ce_dots_padded_kernels();
  ASSERT_FALSE(kernels.empty());
  for (size_t len : {16u, 32u, 48u, 80u, 112u}) {
    const size_t stride = len + 16;
    std::vector<int16_t> win(len), coef(8 * stride);
    for (auto& x : win) x = static_cast<int16_t>(v(rng));
    for (auto& x : coef) x = static_cast<int16_t>(v(rng));
    win[0] = -128;
    coef[0] = -128;
    for (unsigned tn = 1; tn <= 8; ++tn) {
      int32_t want[8];
      for (unsigned n = 0; n < tn; ++n) {
        int64_t s = 0;
        for (size_t i = 0; i < len; ++i) s += int64_t{win[i]} * coef[n * stride + i];
        want[n] = static_cast<int32_t>(s);
      }
      for (const auto& k : kernels) {
        int32_t got[9];
        std::fill(std::begin(got), std::end(got), 12345);
        k.fn(win.data(), coef.data(), stride, len, tn, got);
        for (unsigned n = 0; n < tn; ++n) EXPECT_EQ(got[n], want[n]) << k.name << " len " << len << " tn " << tn << " CE " << n;
        EXPECT_EQ(got[tn], 12345) << k.name << ": wrote past T_N = " << tn;
      }
    }
  }
}

// The byte kernels (window bytes against int8 coefficients of four CEs side by side) give the
// portable kernel's totals on the plain layout, for every shape, extreme values included, and
// write T_N totals only.
TEST(CnnReconfStructure, ByteCeDotKernelsAgreeWithThePlainKernel) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), coefv(-128, 127);
  const auto plain = crl::ce_dots_padded_kernels().front();
  unsigned shapes = 0;
  for (size_t len = 16; len <= crl::kBytesMaxLen; len += 16)
    for (unsigned tn = 1; tn <= 8; ++tn) {
      const crl::CeBytesFn fn = crl::ce_dots_bytes_for(len, tn);
      if (!fn) continue;
      ++shapes;
      for (unsigned rep = 0; rep < 4; ++rep) {
        std::vector<int16_t> win(len), coef(tn * len);
        std::vector<int8_t> quad(crl::quad_size(len, tn), 0);
        // rep 0 and 1: the largest sums of either sign (255 x -128 and 255 x 127 everywhere).
        for (auto& x : win) x = static_cast<int16_t>(rep < 2 ? 255 : byte(rng));
        for (auto& x : coef) x = static_cast<int16_t>(rep == 0 ? -128 : rep == 1 ? 127 : coefv(rng));
        for (unsigned n = 0; n < tn; ++n)
          for (size_t i = 0; i < len; ++i) quad[crl::quad_index(n, i, tn)] = static_cast<int8_t>(coef[n * len + i]);
        int32_t want[8], got[9];
        plain.fn(win.data(), coef.data(), len, len, tn, want);
        std::fill(std::begin(got), std::end(got), 12345);
        fn(win.data(), quad.data(), got);
        for (unsigned n = 0; n < tn; ++n) EXPECT_EQ(got[n], want[n]) << "len " << len << " tn " << tn << " CE " << n;
        EXPECT_EQ(got[tn], 12345) << "wrote past T_N = " << tn;
      }
    }
  if (shapes == 0) GTEST_SKIP() << "no byte kernel on this host (no AVX-512 VNNI)";
  EXPECT_EQ(shapes, crl::kBytesMaxLen / 16 * 8);  // every T_N and length
}

// The weight beats carry each step's block in (n, s, t, m) order, m fastest, ifmaps beyond M as
// zeros, the last beat zero filled (cnn_reconf_layout.h): every kernel size (T_M 8, 4, 2), a
// partial last ifmap group and T_N = 2 and 8, against the block built byte by byte.
TEST(CnnReconfStructure, KernelBeatsFollowTheBlockOrder) {
  std::mt19937 rng(5);
  for (unsigned k = 1; k <= 7; ++k)
    for (unsigned tn : {2u, 8u})
      for (unsigned m : {3u, 8u, 13u}) {
        CnnReconfConfig c;
        c.t_n = tn;
        CnnReconfLayer l;
        l.m = m, l.n = 2 * tn, l.k = k, l.pad = 0;
        const unsigned tm = l.tm(c), kk = k * k, len = tn * tm * kk, beats = crl::kernel_step_beats(l, c);
        ASSERT_EQ(beats, (len + 7) / 8);
        std::vector<int8_t> kern(size_t{l.n} * m * kk);
        for (auto& x : kern) x = static_cast<int8_t>(rng());
        for (unsigned ng = 0; ng < l.n / tn; ++ng)
          for (unsigned mg = 0; mg < l.m_groups(c); ++mg)
            for (unsigned q = 0; q < beats; ++q) {
              const AxisBeat b = crl::kernel_beat(kern, l, c, mg, ng, q);
              uint64_t want = 0, keep = 0;
              for (unsigned i = 0; i < 8 && q * 8 + i < len; ++i) {
                const unsigned x = q * 8 + i, n = x / (tm * kk), st = x % (tm * kk) / tm, mm = x % tm;
                const unsigned o = ng * tn + n, j = mg * tm + mm;
                const int8_t v = j < m ? kern[(size_t{o} * m + j) * kk + st] : int8_t{0};
                want |= uint64_t{static_cast<uint8_t>(v)} << (8 * i);
                keep |= 1ull << i;
              }
              EXPECT_EQ(b.data[0], want) << "K " << k << " T_N " << tn << " M " << m << " beat " << q;
              EXPECT_EQ(b.keep, keep) << "K " << k << " beat " << q;
              EXPECT_EQ(b.last, q + 1 == beats) << "K " << k << " beat " << q;
            }
      }
}
