// The CPU's bound on a PL domain as the domain sees it (ZynqPs::attach_domain): run ahead while
// the firmware waits only for the domain's own low interrupt lines, is held in one of its
// register accesses or waits for a response on its way back. Two copies of one system in one
// simulation, one with the tighter bound and one with the plain one, on seeded random firmware
// delays: every time the firmware sees, every register value, cycle count and datum must agree.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ip/axi_dma/axi_dma.h"
#include "platform/axi/axi_merge.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sim/config.h"
#include "tests/support/dma_compare.h"

using namespace zvp;

namespace {

constexpr uint64_t kDma = 0x40400000;
constexpr uint64_t kSrc = 0x01000000, kDst = 0x02000000;
constexpr unsigned kIrqMm2s = 0, kIrqS2mm = 1;

uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// What the firmware saw.
struct Seen {
  std::vector<sc_core::sc_time> times;  // after each interrupt wait and each poll
  std::vector<uint32_t> values;         // the registers it read
};

// A PS and an AXI DMA in loopback (MM2S -> FIFO -> S2MM) on HP0, in one PL clock; the firmware
// copies `xfers` buffers, waiting for the S2MM interrupt (or polling MM2S's status), with random
// delays in between.
struct Loopback {
  Seen seen;
  ZynqParams zp;
  std::unique_ptr<ZynqPs> ps;
  std::unique_ptr<ClockDomain> pl;
  std::unique_ptr<AxiMerge> merge;
  std::unique_ptr<AxiDma> dma;

  Loopback(const std::string& n, bool own_bounds, uint64_t seed, unsigned xfers, uint32_t bytes) {
    Config cfg;
    zp.read(cfg);
    ps = std::make_unique<ZynqPs>((n + "_ps").c_str(), zp);
    pl = std::make_unique<ClockDomain>((n + "_pl").c_str(), zp.hp[0].clock_mhz, 256);
    AxiDmaConfig dc;
    dc.mm_width_bits = zp.hp[0].data_bits;
    dc.length_width_bits = 23;
    AxisFifo& loop = pl->engine().make_fifo("loop", dc.mm2s_stream_bits / 8, 16);
    dma = std::make_unique<AxiDma>((n + "_dma").c_str(), *pl, dc, &loop, &loop, 0);
    merge = std::make_unique<AxiMerge>((n + "_merge").c_str(), pl->period());
    dma->m_axi_mm2s.m_axi.bind(merge->s_axi);
    dma->m_axi_s2mm.m_axi.bind(merge->s_axi);
    merge->m_axi.bind(ps->s_axi_hp[0].s_axi);
    const sc_core::sc_time la = ps->lookahead(0) + pl->period();
    dma->m_axi_mm2s.set_lookahead(la);
    dma->m_axi_s2mm.set_lookahead(la);
    ps->m_axi_gp0.map(kDma, 0x10000, "dma0");
    ps->m_axi_gp0.m_axi.bind(dma->s_axi_lite.s_axi_lite);
    dma->connect_irq(&ps->irq_f2p[kIrqMm2s], &ps->irq_f2p[kIrqS2mm]);
    ps->attach_domain(*pl, own_bounds);
    ps->cpu.set_on_exit([] {});  // the other copy may still run
    std::vector<uint8_t> src(static_cast<size_t>(xfers) * bytes);
    for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<uint8_t>(mix(seed + i));
    ps->cpu.set_firmware([this, src, seed, xfers, bytes](Hal& hal) {
      using namespace axi_dma;
      hal.load_ddr(kSrc, src.data(), src.size());
      hal.out32(kDma + kMm2sDmacr, kCrRs);
      hal.out32(kDma + kS2mmDmacr, kCrRs | kCrIocIrqEn);
      for (unsigned i = 0; i < xfers; ++i) {
        const uint64_t r = mix(seed ^ (i * 0x100000001B3ull));
        hal.out32(kDma + kS2mmDa, static_cast<uint32_t>(kDst + uint64_t{i} * bytes));
        hal.out32(kDma + kS2mmLength, bytes);
        hal.wait_cycles(static_cast<double>(r % 200));
        hal.out32(kDma + kMm2sSa, static_cast<uint32_t>(kSrc + uint64_t{i} * bytes));
        hal.out32(kDma + kMm2sLength, bytes);
        if (r & 1) {  // poll MM2S's status until idle
          uint32_t sr;
          while (!((sr = hal.in32(kDma + kMm2sDmasr)) & kSrIdle)) hal.wait_cycles(static_cast<double>(r % 37));
          seen.values.push_back(sr);
          seen.times.push_back(sc_core::sc_time_stamp());
        }
        hal.wait_irq(kIrqS2mm);
        seen.times.push_back(sc_core::sc_time_stamp());
        seen.values.push_back(hal.in32(kDma + kS2mmDmasr));
        seen.values.push_back(hal.in32(kDma + kS2mmLength));
        hal.out32(kDma + kS2mmDmasr, kSrIocIrq);
        hal.out32(kDma + kMm2sDmasr, kSrIocIrq);
        if (r & 2) hal.usleep(static_cast<double>(r % 5));
      }
    });
  }
  std::vector<uint8_t> dst(size_t n) {
    std::vector<uint8_t> v(n);
    ps->cpu.hal().read_ddr(kDst, v.data(), n);
    return v;
  }
};

void run(uint64_t seed, unsigned xfers, uint32_t bytes) {
  Loopback a("tight", true, seed, xfers, bytes), b("plain", false, seed, xfers, bytes);
  sc_core::sc_start();
  ASSERT_TRUE(a.ps->cpu.firmware_returned() && b.ps->cpu.firmware_returned());
  // The reference did its work: the copies are the source.
  const size_t n = static_cast<size_t>(xfers) * bytes;
  std::vector<uint8_t> src(n);
  b.ps->cpu.hal().read_ddr(kSrc, src.data(), n);
  EXPECT_EQ(b.dst(n), src);
  EXPECT_EQ(a.dst(n), b.dst(n));
  EXPECT_GE(b.seen.times.size(), xfers);
  EXPECT_EQ(a.seen.times, b.seen.times);
  EXPECT_EQ(a.seen.values, b.seen.values);
  EXPECT_EQ(a.pl->active_cycles, b.pl->active_cycles);
  EXPECT_EQ(a.pl->skipped_cycles, b.pl->skipped_cycles);
  test::expect_same_dma(a.dma->core, b.dma->core);
  // The tighter bound is the one that synchronises less.
  EXPECT_LT(a.pl->syncs, b.pl->syncs);
}

}  // namespace

TEST(CpuHorizon, OwnBoundsEqualThePlainBound) { run(3, 12, 4096); }

TEST(CpuHorizon, OwnBoundsEqualThePlainBoundWithShortTransfers) { run(17, 40, 256); }
