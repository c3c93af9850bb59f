// AXI DMA (PG021 direct register mode): register semantics, byte-exact data, burst shaping and
// cycle-exact timing against FixedLatencyMemory, stream throttling and starvation.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "ip/axi_dma/axi_dma_core.h"
#include "platform/sim/stats.h"

using namespace zvp;
using namespace zvp::axi_dma;

namespace {

constexpr uint64_t kBase = 0x10000000;

// Records every request on its way to the memory (to check burst shapes).
class RecordingBus final : public BusMasterIf {
 public:
  explicit RecordingBus(BusMasterIf& inner) : inner_(inner) {}
  bool can_issue() const override { return inner_.can_issue(); }
  void issue(BusRequest* r, uint64_t cycle) override {
    log.push_back(*r);
    inner_.issue(r, cycle);
  }
  BusRequest* poll(uint64_t cycle) override { return inner_.poll(cycle); }
  unsigned outstanding() const override { return inner_.outstanding(); }
  std::vector<BusRequest> log;

 private:
  BusMasterIf& inner_;
};

struct Rig {
  explicit Rig(AxiDmaConfig cfg = {}, unsigned latency = 10, unsigned sink_interval = 1,
               size_t mem = 1 << 20)
      : memory(kBase, mem, latency),
        bus(memory),
        mm2s_out("mm2s", cfg.mm2s_stream_bits / 8, 2),
        s2mm_in("s2mm", cfg.s2mm_stream_bits / 8, 2),
        dma(cfg, &bus, &bus, &mm2s_out, &s2mm_in),
        sink(mm2s_out, sink_interval) {
    eng.add(&dma);
    eng.add(&sink);
    eng.add(&mm2s_out);
    eng.add(&s2mm_in);
    for (size_t i = 0; i < mem; ++i) memory.bytes()[i] = static_cast<uint8_t>(i * 7 + (i >> 8));
  }
  uint32_t rd(uint32_t off) {
    uint32_t v = 0;
    EXPECT_EQ(dma.regs().read(off, v), RegStatus::Ok);
    return v;
  }
  void wr(uint32_t off, uint32_t v) { EXPECT_EQ(dma.regs().write(off, v), RegStatus::Ok); }
  void mm2s_start(uint64_t addr, uint32_t len, uint32_t cr_extra = 0) {
    wr(kMm2sDmacr, kCrRs | cr_extra);
    wr(kMm2sSa, static_cast<uint32_t>(addr));
    wr(kMm2sLength, len);
  }
  void s2mm_start(uint64_t addr, uint32_t len, uint32_t cr_extra = 0) {
    wr(kS2mmDmacr, kCrRs | cr_extra);
    wr(kS2mmDa, static_cast<uint32_t>(addr));
    wr(kS2mmLength, len);
  }
  // Bytes as the stream carried them (TKEEP honoured).
  std::vector<uint8_t> sink_bytes() const {
    std::vector<uint8_t> v;
    for (const auto& b : sink.beats) {
      const uint8_t* p = reinterpret_cast<const uint8_t*>(b.data.data());
      for (unsigned i = 0; i < mm2s_out.width_bytes(); ++i)
        if ((b.keep >> i) & 1) v.push_back(p[i]);
    }
    return v;
  }
  uint8_t* mem(uint64_t addr) { return memory.bytes().data() + (addr - kBase); }

  CycleEngine eng;
  FixedLatencyMemory memory;
  RecordingBus bus;
  AxisFifo mm2s_out, s2mm_in;
  AxiDmaCore dma;
  VectorSink sink;
};

std::vector<AxisBeat> packet(const std::vector<uint8_t>& bytes, unsigned w) {
  std::vector<AxisBeat> v;
  for (size_t i = 0; i < bytes.size(); i += w) {
    AxisBeat b;
    const size_t n = std::min<size_t>(w, bytes.size() - i);
    std::memcpy(b.data.data(), bytes.data() + i, n);
    b.keep = (n >= 64) ? ~0ull : ((1ull << n) - 1);
    b.last = i + w >= bytes.size();
    v.push_back(b);
  }
  return v;
}

std::vector<uint8_t> pattern(size_t n, unsigned seed) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(i * 13 + seed + (i >> 5));
  return v;
}

}  // namespace

TEST(AxiDma, ResetValues) {
  Rig r;
  EXPECT_EQ(r.rd(kMm2sDmacr), 0x00010002u);
  EXPECT_EQ(r.rd(kMm2sDmasr), 0x00000001u);
  EXPECT_EQ(r.rd(kS2mmDmacr), 0x00010002u);
  EXPECT_EQ(r.rd(kS2mmDmasr), 0x00000001u);
  EXPECT_EQ(r.rd(kMm2sSa), 0u);
  EXPECT_EQ(r.rd(kMm2sLength), 0u);
  EXPECT_EQ(r.rd(kS2mmLength), 0u);
  uint32_t v;
  EXPECT_EQ(r.dma.regs().read(kMm2sSaMsb, v), RegStatus::AddressError);  // 32-bit addressing
  EXPECT_EQ(r.dma.regs().read(0x08, v), RegStatus::AddressError);
  EXPECT_FALSE(r.dma.irq());
}

TEST(AxiDma, MsbRegistersWith64BitAddressing) {
  AxiDmaConfig c;
  c.addr_width_bits = 40;
  Rig r(c);
  r.wr(kMm2sSaMsb, 0xFFFFFFFF);
  EXPECT_EQ(r.rd(kMm2sSaMsb), 0xFFu);
  r.wr(kS2mmDaMsb, 0x12);
  EXPECT_EQ(r.rd(kS2mmDaMsb), 0x12u);
}

TEST(AxiDma, ReadOnlyBitsAndLengthWidth) {
  AxiDmaConfig c;
  c.length_width_bits = 10;
  Rig r(c);
  r.wr(kMm2sDmasr, 0xFFFFFFFF);  // all RO or W1C: nothing changes
  EXPECT_EQ(r.rd(kMm2sDmasr), 0x00000001u);
  r.wr(kMm2sDmacr, 0);  // reserved bit 1 stays 1
  EXPECT_EQ(r.rd(kMm2sDmacr), 0x00000002u);
  r.wr(kS2mmLength, 0xFFFFFFFF);  // halted: stored, no effect; masked to 10 bits
  EXPECT_EQ(r.rd(kS2mmLength), 0x3FFu);
}

TEST(AxiDma, RunStopClearsAndSetsHalted) {
  Rig r;
  r.wr(kMm2sDmacr, kCrRs);
  EXPECT_EQ(r.rd(kMm2sDmasr) & kSrHalted, 0u);
  r.wr(kMm2sDmacr, 0);
  r.eng.step();
  EXPECT_EQ(r.rd(kMm2sDmasr) & kSrHalted, kSrHalted);
}

TEST(AxiDma, LengthWriteWhileHaltedIsIgnored) {
  Rig r;
  r.wr(kMm2sSa, kBase);
  r.wr(kMm2sLength, 256);  // RS = 0
  for (int i = 0; i < 200; ++i) r.eng.step();
  EXPECT_TRUE(r.sink.beats.empty());
  EXPECT_TRUE(r.bus.log.empty());
  r.wr(kMm2sDmacr, kCrRs);  // running now, but no new LENGTH write: still nothing
  for (int i = 0; i < 200; ++i) r.eng.step();
  EXPECT_TRUE(r.sink.beats.empty());
  r.wr(kMm2sLength, 256);
  r.eng.run_until([&] { return r.sink.beats.size() == 32; }, 1000);
  EXPECT_EQ(r.sink.beats.size(), 32u);
}

TEST(AxiDma, ZeroLengthDoesNotStart) {
  Rig r;
  r.mm2s_start(kBase, 0);
  for (int i = 0; i < 100; ++i) r.eng.step();
  EXPECT_TRUE(r.bus.log.empty());
  EXPECT_EQ(r.rd(kMm2sDmasr), 0u);  // running, not idle, no error
}

TEST(AxiDma, Mm2sByteExactOddLength) {
  Rig r;
  const uint32_t len = 1003;
  r.mm2s_start(kBase + 64, len);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 10000);
  r.eng.step();  // the sink takes the last beat one cycle after it was pushed
  ASSERT_EQ(r.sink.beats.size(), (len + 7) / 8);
  std::vector<uint8_t> ref(r.mem(kBase + 64), r.mem(kBase + 64) + len);
  EXPECT_EQ(r.sink_bytes(), ref);
  for (size_t i = 0; i + 1 < r.sink.beats.size(); ++i) EXPECT_FALSE(r.sink.beats[i].last);
  EXPECT_TRUE(r.sink.beats.back().last);
  EXPECT_EQ(r.sink.beats.back().keep & 0xFF, 0x07u);  // 1003 = 125 * 8 + 3
  EXPECT_EQ(r.rd(kMm2sDmasr), kSrIocIrq | kSrIdle);
}

TEST(AxiDma, IocInterruptEnableAndW1C) {
  Rig r;
  r.mm2s_start(kBase, 64);  // IOC_IrqEn off
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 1000);
  EXPECT_TRUE(r.rd(kMm2sDmasr) & kSrIocIrq);
  EXPECT_FALSE(r.dma.mm2s_introut());
  r.wr(kMm2sDmacr, kCrRs | kCrIocIrqEn);
  EXPECT_TRUE(r.dma.mm2s_introut());
  EXPECT_FALSE(r.dma.s2mm_introut());
  r.wr(kMm2sDmasr, kSrIdle);  // writing 1 to a RO bit: no effect
  EXPECT_TRUE(r.dma.mm2s_introut());
  r.wr(kMm2sDmasr, kSrIocIrq);
  EXPECT_FALSE(r.dma.mm2s_introut());
  EXPECT_EQ(r.rd(kMm2sDmasr), kSrIdle);
}

// B bytes at W = 8 bytes against latency L, 16-beat bursts, 4 outstanding: the read channel of
// the memory is never idle (a slot frees at 16(k-3)+L <= 16k when L <= 48), so burst k returns
// at 16(k+1)+L and beat j leaves at 16+L+j. Completion = L + 16 + N - 1 for N = B/8 beats.
TEST(AxiDma, Mm2sTimingExact) {
  for (unsigned lat : {1u, 10u, 40u}) {
    Rig r({}, lat);
    const uint32_t len = 4096;
    const uint64_t n = len / 8;
    r.mm2s_start(kBase, len);
    r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 100000);
    EXPECT_EQ(r.dma.mm2s_last_done_cycle, lat + 16 + n - 1) << "latency " << lat;
    r.eng.step();
    EXPECT_EQ(r.sink.cycles.front(), lat + 16 + 1u);
    EXPECT_EQ(r.sink.cycles.back(), lat + 16 + n);
    EXPECT_EQ(r.dma.mm2s_mover().bursts, len / 128);
    EXPECT_EQ(r.dma.mm2s_mover().data_wait_cycles, lat + 16u);
  }
}

// Outstanding limit 1: every burst waits for the previous one: burst k issued at k(16+L)
// (it is issued in the cycle its predecessor's data is committed) and returns 16+L later.
TEST(AxiDma, Mm2sTimingOneOutstanding) {
  AxiDmaConfig c;
  c.max_outstanding = 1;
  const unsigned lat = 20;
  Rig r(c, lat);
  r.mm2s_start(kBase, 1024);  // 8 bursts
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 100000);
  // Last burst returns at 8 * (16 + L); its 16 beats leave at one per cycle, but the previous
  // burst's 16 beats are still draining until 7*(16+L)+15 < 8*(16+L), so the tail is 15 cycles.
  EXPECT_EQ(r.dma.mm2s_last_done_cycle, 8u * (16 + lat) + 15);
  EXPECT_EQ(r.dma.mm2s_mover().issue_stall_cycles, 7u * (16 + lat - 1));
}

TEST(AxiDma, BurstsRespect4KAndMaxBurst) {
  AxiDmaConfig c;
  c.max_burst_beats = 8;
  c.dre = true;
  Rig r(c);
  const uint64_t sa = kBase + 4096 - 61;  // unaligned, 61 bytes before a 4 KB boundary
  r.mm2s_start(sa, 300);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 10000);
  uint64_t a = sa, total = 0;
  for (const auto& q : r.bus.log) {
    EXPECT_EQ(q.addr, a);
    EXPECT_LE(q.beats, 8u);
    EXPECT_EQ(q.beats, ((q.addr % 8) + q.len + 7) / 8);
    EXPECT_EQ(q.addr / 4096, (q.addr + q.len - 1) / 4096) << "crosses 4 KB at " << q.addr;
    a += q.len;
    total += q.len;
  }
  EXPECT_EQ(total, 300u);
  // 61 up to the boundary, then 64-byte bursts and a remainder: 61 + 64*3 + 47.
  ASSERT_EQ(r.bus.log.size(), 5u);
  EXPECT_EQ(r.bus.log[0].len, 61u);
  EXPECT_EQ(r.bus.log[4].len, 47u);
  r.eng.step();
  std::vector<uint8_t> ref(r.mem(sa), r.mem(sa) + 300);
  EXPECT_EQ(r.sink_bytes(), ref);
}

TEST(AxiDma, UnalignedWithoutDreIsDmaIntErr) {
  Rig r;
  r.mm2s_start(kBase + 3, 100, kCrErrIrqEn);
  r.eng.step();
  r.eng.step();
  EXPECT_EQ(r.rd(kMm2sDmasr), kSrHalted | kSrDmaIntErr | kSrErrIrq);
  EXPECT_EQ(r.rd(kMm2sDmacr) & kCrRs, 0u);
  EXPECT_TRUE(r.dma.mm2s_introut());
  EXPECT_TRUE(r.bus.log.empty());
  // The error is latched: RS=1 does not restart, W1C clears only the IRQ bit.
  r.wr(kMm2sDmasr, kSrErrIrq | kSrDmaIntErr);
  r.wr(kMm2sDmacr, kCrRs);
  EXPECT_EQ(r.rd(kMm2sDmasr), kSrHalted | kSrDmaIntErr);
  EXPECT_EQ(r.rd(kMm2sDmacr) & kCrRs, 0u);
}

TEST(AxiDma, DecodeErrorHaltsMm2s) {
  Rig r({}, 10, 1, 8192);
  r.mm2s_start(kBase + 4096, 8192, kCrErrIrqEn);  // runs off the end of the 8 KB memory
  r.eng.run_until([&] { return (r.rd(kMm2sDmasr) & kSrHalted) != 0; }, 10000);
  EXPECT_EQ(r.rd(kMm2sDmasr) & ~kSrIdle, kSrHalted | kSrDmaDecErr | kSrErrIrq);
  EXPECT_TRUE(r.dma.mm2s_introut());
  EXPECT_EQ(r.dma.mm2s_transfers, 0u);
  EXPECT_EQ(r.dma.errors, 1u);
  EXPECT_EQ(r.memory.outstanding(), 0u);
}

TEST(AxiDma, SoftResetRestoresDefaults) {
  Rig r;
  r.mm2s_start(kBase + 3, 100, kCrErrIrqEn);  // latch an error
  r.eng.step();
  r.s2mm_start(kBase, 64);
  r.wr(kS2mmDmacr, kCrReset);
  EXPECT_TRUE(r.rd(kS2mmDmacr) & kCrReset);  // reads 1 while the reset is in progress
  r.eng.step();
  EXPECT_EQ(r.rd(kMm2sDmacr), kCrResetValue);
  EXPECT_EQ(r.rd(kMm2sDmasr), kSrResetValue);
  EXPECT_EQ(r.rd(kS2mmDmacr), kCrResetValue);
  EXPECT_EQ(r.rd(kS2mmDmasr), kSrResetValue);
  EXPECT_EQ(r.rd(kMm2sSa), 0u);
  // Works again after the reset.
  r.mm2s_start(kBase, 64);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 1000);
  EXPECT_EQ(r.dma.mm2s_transfers, 1u);
}

TEST(AxiDma, S2mmByteExactReportsReceivedLength) {
  AxiDmaConfig c;
  c.dre = true;
  Rig r(c);
  const auto data = pattern(1001, 5);
  VectorSource src(r.s2mm_in, packet(data, 8));
  r.eng.add(&src);
  const uint64_t da = kBase + 0x2000 + 5;
  std::memset(r.mem(da - 5), 0xEE, 2048);
  r.s2mm_start(da, 4096, kCrIocIrqEn);
  r.eng.run_until([&] { return r.dma.s2mm_transfers == 1; }, 10000);
  EXPECT_EQ(r.rd(kS2mmLength), 1001u);
  EXPECT_EQ(std::vector<uint8_t>(r.mem(da), r.mem(da) + 1001), data);
  EXPECT_EQ(*r.mem(da - 1), 0xEE);  // nothing written outside the packet
  EXPECT_EQ(*r.mem(da + 1001), 0xEE);
  EXPECT_TRUE(r.dma.s2mm_introut());
  EXPECT_EQ(r.rd(kS2mmDmasr), kSrIocIrq | kSrIdle);
  for (const auto& q : r.bus.log) EXPECT_EQ(q.addr / 4096, (q.addr + q.len - 1) / 4096);
}

TEST(AxiDma, S2mmPacketLargerThanBufferIsDmaIntErr) {
  Rig r;
  VectorSource src(r.s2mm_in, packet(pattern(512, 1), 8));
  r.eng.add(&src);
  r.s2mm_start(kBase, 256, kCrErrIrqEn);
  r.eng.run_until([&] { return (r.rd(kS2mmDmasr) & kSrHalted) != 0; }, 10000);
  EXPECT_EQ(r.rd(kS2mmDmasr), kSrHalted | kSrDmaIntErr | kSrErrIrq);
  EXPECT_TRUE(r.dma.s2mm_introut());
  EXPECT_EQ(r.dma.s2mm_transfers, 0u);
}

TEST(AxiDma, S2mmDecodeError) {
  Rig r({}, 10, 1, 4096);
  VectorSource src(r.s2mm_in, packet(pattern(256, 1), 8));
  r.eng.add(&src);
  r.s2mm_start(kBase + 8192, 1024);
  r.eng.run_until([&] { return (r.rd(kS2mmDmasr) & kSrHalted) != 0; }, 10000);
  EXPECT_EQ(r.rd(kS2mmDmasr), kSrHalted | kSrDmaDecErr | kSrErrIrq);
}

// One beat per cycle from cycle 0: beat j is popped in cycle j+1, burst k (16 beats) is issued
// when its last beat arrives, in cycle 16(k+1), the write channel is free then, and the
// response returns 16+L later. Completion = N + 16 + L.
TEST(AxiDma, S2mmTimingExact) {
  for (unsigned lat : {1u, 10u, 40u}) {
    Rig r({}, lat);
    const size_t n = 512;
    VectorSource src(r.s2mm_in, packet(pattern(n * 8, 3), 8));
    r.eng.add(&src);
    r.s2mm_start(kBase, (1 << 14) - 1);
    r.eng.run_until([&] { return r.dma.s2mm_transfers == 1; }, 100000);
    EXPECT_EQ(r.dma.s2mm_last_done_cycle, n + 16 + lat) << "latency " << lat;
    EXPECT_EQ(r.dma.s2mm_mover().bursts, n / 16);
    EXPECT_EQ(r.dma.s2mm_mover().stream_wait_cycles, 1u);  // cycle 0 only
  }
}

// Throttled output: the sink accepts one beat every 3 cycles. Beat 0 leaves at 16+L, is taken
// at p0 = 17+L; the depth-2 stream then fills and beat j >= 3 leaves the cycle after the sink
// took beat j-2: 18+L+3(j-2). The stall counter holds the difference.
TEST(AxiDma, Mm2sThrottledOutput) {
  const unsigned lat = 10, k = 3;
  const uint64_t n = 64;
  Rig r({}, lat, k);
  r.mm2s_start(kBase, n * 8);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 100000);
  const uint64_t done = 18 + lat + k * (n - 3);
  EXPECT_EQ(r.dma.mm2s_last_done_cycle, done);
  r.eng.run_until([&] { return r.sink.beats.size() == n; }, 100);
  EXPECT_EQ(r.sink.cycles.back(), 17 + lat + k * (n - 1));
  const auto& m = r.dma.mm2s_mover();
  // Every cycle of the stream side from 0 to done: a beat sent, a stall or waiting for data.
  EXPECT_EQ(m.beats + m.stream_stall_cycles + m.data_wait_cycles, done + 1);
  EXPECT_EQ(m.data_wait_cycles, 16u + lat);
  EXPECT_EQ(m.stream_stall_cycles, done + 1 - n - (16 + lat));
  EXPECT_EQ(r.mm2s_out.stall_cycles, m.stream_stall_cycles);
}

// Starved input: one beat every 3 cycles. Beat j is popped at 3j+1; the last burst leaves with
// the last beat in cycle 3(N-1)+1 and returns 16+L later. The channel waited 2N-1 cycles.
TEST(AxiDma, S2mmStarvedInput) {
  const unsigned lat = 10, k = 3;
  const size_t n = 256;
  Rig r({}, lat);
  VectorSource src(r.s2mm_in, packet(pattern(n * 8, 9), 8), k);
  r.eng.add(&src);
  r.s2mm_start(kBase, (1 << 14) - 1);
  r.eng.run_until([&] { return r.dma.s2mm_transfers == 1; }, 100000);
  EXPECT_EQ(r.dma.s2mm_last_done_cycle, k * (n - 1) + 1 + 16 + lat);
  EXPECT_EQ(r.dma.s2mm_mover().stream_wait_cycles, 2 * n - 1);
  EXPECT_EQ(r.s2mm_in.starve_cycles, 2 * n - 1);
}

// Stream narrower than the memory map: 4-byte beats at one per cycle limit the rate.
TEST(AxiDma, Mm2sNarrowStream) {
  AxiDmaConfig c;
  c.mm2s_stream_bits = 32;
  const unsigned lat = 10;
  Rig r(c, lat);
  r.mm2s_start(kBase, 1024);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 100000);
  EXPECT_EQ(r.dma.mm2s_last_done_cycle, 16 + lat + 256 - 1u);
  r.eng.step();
  std::vector<uint8_t> ref(r.mem(kBase), r.mem(kBase) + 1024);
  EXPECT_EQ(r.sink_bytes(), ref);
}

TEST(AxiDma, WideBus128Bits) {
  AxiDmaConfig c;
  c.mm_width_bits = 128;
  c.mm2s_stream_bits = 128;
  c.fifo_bytes = 4096;
  const unsigned lat = 10;
  Rig r(c, lat);
  r.mm2s_start(kBase, 2048 + 5);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 100000);
  // 129 beats of 16 bytes: the first burst of 16 returns at 16+L.
  EXPECT_EQ(r.dma.mm2s_last_done_cycle, 16 + lat + 129 - 1u);
  r.eng.step();
  std::vector<uint8_t> ref(r.mem(kBase), r.mem(kBase) + 2053);
  EXPECT_EQ(r.sink_bytes(), ref);
}

TEST(AxiDma, ConfigValidation) {
  AxiDmaConfig c;
  c.length_width_bits = 27;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("length_width_bits = 27"), std::string::npos);
  }
  c = {};
  c.max_burst_beats = 12;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.mm2s_stream_bits = 128;  // wider than the 64-bit memory map
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.mm_width_bits = 48;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(AxiDma, StatsRegistered) {
  Rig r;
  StatsRegistry reg;
  r.dma.register_stats(reg, "dma0");
  r.mm2s_start(kBase, 512);
  r.eng.run_until([&] { return r.dma.mm2s_transfers == 1; }, 1000);
  EXPECT_EQ(reg.get("dma0.mm2s.bytes"), 512.0);
  EXPECT_EQ(reg.get("dma0.mm2s.bursts"), 4.0);
  EXPECT_EQ(reg.get("dma0.mm2s.transfers"), 1.0);
}

// Loopback of a 640x480 8-bit frame: MM2S -> S2MM through a depth-4 stream; prints the speed.
TEST(AxiDma, LoopbackFrameSpeed) {
  AxiDmaConfig c;
  c.length_width_bits = 23;
  FixedLatencyMemory mem(kBase, 1 << 21, 20);
  CycleEngine eng;
  AxisFifo s("loop", 8, 4);
  AxiDmaCore dma(c, &mem, &mem, &s, &s);
  eng.add(&dma);
  eng.add(&s);
  const uint32_t len = 640 * 480;
  for (uint32_t i = 0; i < len; ++i) mem.bytes()[i] = static_cast<uint8_t>(i ^ (i >> 9));
  dma.regs().write(kS2mmDmacr, kCrRs);
  dma.regs().write(kS2mmDa, kBase + (1 << 20));
  dma.regs().write(kS2mmLength, len);
  dma.regs().write(kMm2sDmacr, kCrRs);
  dma.regs().write(kMm2sSa, kBase);
  dma.regs().write(kMm2sLength, len);
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t cycles = eng.run_until([&] { return dma.s2mm_transfers == 1; }, 10000000);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("640x480 loopback: %llu cycles in %.3f s = %.1f M cycles/s\n",
              static_cast<unsigned long long>(cycles), sec, cycles / sec / 1e6);
  EXPECT_EQ(std::memcmp(mem.bytes().data(), mem.bytes().data() + (1 << 20), len), 0);
  // Both directions share one memory with separate read and write channels: one beat per cycle.
  EXPECT_LT(cycles, len / 8 + 200);
}
