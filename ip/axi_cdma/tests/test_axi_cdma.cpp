// AXI CDMA (PG034 simple mode): registers, BTT start rule, BTT=0 error, byte-exact copies
// (odd lengths, unaligned with DRE), DECERR, exact timing of the store-and-forward copy.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "ip/axi_cdma/axi_cdma_core.h"
#include "platform/sim/stats.h"

using namespace zvp;
using namespace zvp::axi_cdma;

namespace {
constexpr uint64_t kBase = 0x20000000;
struct Rig {
  explicit Rig(AxiCdmaConfig c = {}, unsigned lat = 10, size_t mem = 1 << 18)
      : memory(kBase, mem, lat, 16), cdma(c, &memory) {
    eng.add(&cdma);
    for (size_t i = 0; i < mem; ++i) memory.bytes()[i] = static_cast<uint8_t>(i * 11 + (i >> 9));
  }
  uint32_t rd(uint32_t off) {
    uint32_t v = 0;
    EXPECT_EQ(cdma.regs().read(off, v), RegStatus::Ok);
    return v;
  }
  void wr(uint32_t off, uint32_t v) { EXPECT_EQ(cdma.regs().write(off, v), RegStatus::Ok); }
  void copy(uint64_t sa, uint64_t da, uint32_t n, uint32_t cr = 0) {
    wr(kCdmacr, cr);
    wr(kSa, static_cast<uint32_t>(sa));
    wr(kDa, static_cast<uint32_t>(da));
    wr(kBtt, n);
  }
  uint8_t* mem(uint64_t a) { return memory.bytes().data() + (a - kBase); }
  CycleEngine eng;
  FixedLatencyMemory memory;
  AxiCdmaCore cdma;
};
}  // namespace

TEST(AxiCdma, ResetValues) {
  Rig r;
  EXPECT_EQ(r.rd(kCdmacr), 0x00010000u);
  EXPECT_EQ(r.rd(kCdmasr), 0x00010002u);
  EXPECT_EQ(r.rd(kBtt), 0u);
  uint32_t v;
  EXPECT_EQ(r.cdma.regs().read(kSaMsb, v), RegStatus::AddressError);
  r.wr(kCdmasr, 0xFFFFFFFF);
  EXPECT_EQ(r.rd(kCdmasr), 0x00010002u);
}

TEST(AxiCdma, CopyByteExactOddLength) {
  Rig r;
  const uint64_t sa = kBase + 0x100, da = kBase + 0x10000;
  const uint32_t n = 5003;
  std::memset(r.mem(da), 0xAB, n + 64);
  r.copy(sa, da, n, kCrIocIrqEn);
  EXPECT_EQ(r.rd(kCdmasr) & kSrIdle, 0u);  // busy from the BTT write
  r.eng.run_until([&] { return r.cdma.transfers == 1; }, 100000);
  EXPECT_EQ(std::memcmp(r.mem(sa), r.mem(da), n), 0);
  EXPECT_EQ(*r.mem(da + n), 0xAB);
  EXPECT_TRUE(r.cdma.irq());
  EXPECT_EQ(r.rd(kCdmasr) & 0xFFFF, kSrIdle | kSrIocIrq);
  r.wr(kCdmasr, kSrIocIrq);
  EXPECT_FALSE(r.cdma.irq());
}

TEST(AxiCdma, UnalignedWithDre) {
  AxiCdmaConfig c;
  c.dre = true;
  Rig r(c);
  const uint64_t sa = kBase + 0x1003, da = kBase + 0x20FF5;  // different offsets, 4 KB crossings
  r.copy(sa, da, 9000);
  r.eng.run_until([&] { return r.cdma.transfers == 1; }, 100000);
  EXPECT_EQ(std::memcmp(r.mem(sa), r.mem(da), 9000), 0);
}

TEST(AxiCdma, UnalignedWithoutDreIsDmaIntErr) {
  Rig r;
  r.copy(kBase + 4, kBase + 0x1000, 64, kCrErrIrqEn);
  r.eng.step();
  EXPECT_EQ(r.rd(kCdmasr) & 0xFFFF, kSrIdle | kSrDmaIntErr | kSrErrIrq);
  EXPECT_TRUE(r.cdma.irq());
}

TEST(AxiCdma, BttZeroIsDmaIntErrAndBlocksUntilReset) {
  Rig r;
  r.copy(kBase, kBase + 0x1000, 0, kCrErrIrqEn);
  EXPECT_EQ(r.rd(kCdmasr) & 0xFFFF, kSrIdle | kSrDmaIntErr | kSrErrIrq);
  EXPECT_TRUE(r.cdma.irq());
  r.wr(kBtt, 64);  // ignored while the error is latched
  for (int i = 0; i < 200; ++i) r.eng.step();
  EXPECT_EQ(r.cdma.transfers, 0u);
  r.wr(kCdmacr, kCrReset);
  r.eng.step();
  EXPECT_EQ(r.rd(kCdmasr), kSrResetValue);
  EXPECT_EQ(r.rd(kCdmacr), kCrResetValue);
  r.copy(kBase, kBase + 0x1000, 64);
  r.eng.run_until([&] { return r.cdma.transfers == 1; }, 1000);
  EXPECT_EQ(r.cdma.transfers, 1u);
}

TEST(AxiCdma, BttWhileBusyIgnored) {
  Rig r;
  r.copy(kBase, kBase + 0x10000, 4096);
  r.eng.step();
  r.wr(kBtt, 64);
  r.eng.run_until([&] { return r.cdma.transfers == 1; }, 100000);
  for (int i = 0; i < 200; ++i) r.eng.step();
  EXPECT_EQ(r.cdma.transfers, 1u);
  EXPECT_EQ(std::memcmp(r.mem(kBase), r.mem(kBase + 0x10000), 4096), 0);
}

TEST(AxiCdma, DecodeError) {
  Rig r({}, 10, 1 << 14);
  r.copy(kBase, kBase + (1 << 14) - 256, 1024, kCrErrIrqEn);  // the write runs off the end
  r.eng.run_until([&] { return (r.rd(kCdmasr) & kSrErrAll) != 0; }, 100000);
  for (int i = 0; i < 100; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kCdmasr) & 0xFFFF, kSrIdle | kSrDmaDecErr | kSrErrIrq);
  EXPECT_EQ(r.memory.outstanding(), 0u);
  EXPECT_EQ(r.cdma.transfers, 0u);
}

// B bytes, W = 8, bursts of 16: read burst k returns at 16(k+1)+L; beat j crosses the internal
// stream at 16+L+j and reaches the write side one cycle later; write burst k is issued with its
// 16th beat at 32+L+16k and answered 16+L later. Completion = 32 + 16K + 2L for K bursts.
TEST(AxiCdma, TimingExact) {
  for (unsigned lat : {1u, 10u, 30u}) {
    Rig r({}, lat);
    const unsigned k = 16;
    r.copy(kBase, kBase + 0x10000, k * 128);
    r.eng.run_until([&] { return r.cdma.transfers == 1; }, 100000);
    EXPECT_EQ(r.cdma.last_done_cycle, 32 + 16 * k + 2 * lat) << "latency " << lat;
    EXPECT_EQ(r.cdma.read_mover().bursts, k);
    EXPECT_EQ(r.cdma.write_mover().bursts, k);
  }
}

TEST(AxiCdma, ConfigValidation) {
  AxiCdmaConfig c;
  c.btt_width_bits = 7;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("btt_width_bits = 7"), std::string::npos);
  }
}

TEST(AxiCdma, Stats) {
  Rig r;
  StatsRegistry reg;
  r.cdma.register_stats(reg, "cdma");
  r.copy(kBase, kBase + 0x10000, 1024);
  r.eng.run_until([&] { return r.cdma.transfers == 1; }, 100000);
  EXPECT_EQ(reg.get("cdma.read.bursts"), 8.0);
  EXPECT_EQ(reg.get("cdma.write.bytes"), 1024.0);
}
