// Clock domains in SystemC: the cycle at which beats, bursts and register accesses take
// effect is what the modelled hardware says, whatever the synchronisation settings.
#include <gtest/gtest.h>

#include <memory>

#include "platform/ps7/zynq_ps.h"
#include "platform/sc/axis_cdc.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"
#include "platform/sim/config.h"

using namespace zvp;
using sc_core::sc_time;

namespace {

std::vector<AxisBeat> beats(size_t n) {
  std::vector<AxisBeat> v(n);
  for (size_t i = 0; i < n; ++i) {
    v[i].data[0] = 1000 + i;
    v[i].last = i + 1 == n;
  }
  return v;
}

// Reads one 16-beat burst when started and records the cycle the data came back.
struct Reader final : Tickable {
  BusMasterIf* bus = nullptr;
  uint64_t addr = 0;
  bool started = false, issued = false;
  uint64_t issue_cycle = 0, done_cycle = 0;
  uint8_t buf[128] = {};
  BusRequest r;
  void tick(uint64_t c) override {
    if (started && !issued && bus->can_issue()) {
      r.addr = addr;
      r.len = 128;
      r.beats = 16;
      r.beat_bytes = 8;
      r.data = buf;
      bus->issue(&r, c);
      issued = true;
      issue_cycle = c;
    }
    if (BusRequest* d = bus->poll(c)) done_cycle = c, (void)d;
  }
  bool idle() const override { return !started || (issued && bus->outstanding() == 0); }
};

}  // namespace

TEST(ClockDomain, StreamTimingEqualsThePureEngine) {
  const size_t n = 40;
  ClockDomain dom("pl", 150.0, 7);
  AxisFifo& f = dom.engine().make_fifo("s", 8, 2);
  VectorSource src(f, beats(n));
  VectorSink sink(f, 2, n);
  dom.engine().add(&src);
  dom.engine().add(&sink);
  sc_core::sc_start(sc_time(10, sc_core::SC_US));
  ASSERT_EQ(sink.beats.size(), n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(sink.cycles[i], 1 + 2 * i);  // as in test_axis_fifo
  EXPECT_EQ(f.stall_cycles, n - 3);
  EXPECT_LT(dom.active_cycles, 2 * n + 5);  // it stopped stepping once the sink had everything
}

namespace {
struct CdcResult {
  std::vector<uint64_t> cycles;
  std::vector<AxisBeat> got;
};
CdcResult run_cdc(unsigned quantum, unsigned sink_interval, unsigned depth = 4) {
  const size_t n = 50;
  auto a = std::make_unique<ClockDomain>("a", 100.0, quantum);
  auto b = std::make_unique<ClockDomain>("b", 150.0, quantum);
  AxisCdc cdc("cdc", *a, *b, 8, depth);
  VectorSource src(cdc.s_axis(), beats(n));
  VectorSink sink(cdc.m_axis(), sink_interval, n);
  a->engine().add(&src);
  b->engine().add(&sink);
  sc_core::sc_start(sc_time(20, sc_core::SC_US));
  return {sink.cycles, sink.beats};
}
}  // namespace

// Beat 0 enters the converter in source cycle 1 (registered input FIFO), is written at the
// 10 ns edge that follows and seen after two 150 MHz synchroniser stages: destination edge at
// or after 20 ns + 13.33 ns = cycle 5; the registered output FIFO shows it in cycle 6.
TEST(AxisCdc, FirstBeatLatencyAndOrder) {
  CdcResult r = run_cdc(256, 1, 16);  // deep enough to cover the pointer round trip
  ASSERT_EQ(r.got.size(), 50u);
  for (size_t i = 0; i < r.got.size(); ++i) EXPECT_EQ(r.got[i].data[0], 1000 + i);
  EXPECT_EQ(r.cycles[0], 6u);
  // Steady state: one beat per 10 ns source cycle = 1.5 destination cycles. (With 4 slots
  // the pointer round trip of about 50 ns limits the rate: see the back-pressure tests.)
  EXPECT_NEAR(double(r.cycles[49] - r.cycles[0]) / 49.0, 1.5, 0.03);
}

TEST(AxisCdc, SlowConsumerPacesTheSource) {
  // A slow consumer (one beat every 5 cycles) fills the 4-deep converter: the source waits on
  // slots freed by the destination.
  CdcResult coarse = run_cdc(100000, 5);
  ASSERT_EQ(coarse.got.size(), 50u);
  EXPECT_EQ(coarse.cycles[0], 6u);
  // One beat per 5 destination cycles once the FIFO is full (QuantumOneGivesTheSameCycles
  // checks the same numbers with a domain that synchronises every cycle).
  for (size_t i = 10; i < 50; ++i) EXPECT_EQ(coarse.cycles[i] - coarse.cycles[i - 1], 5u);
}

TEST(AxisCdc, QuantumOneGivesTheSameCycles) {
  CdcResult fine = run_cdc(1, 5);
  ASSERT_EQ(fine.got.size(), 50u);
  EXPECT_EQ(fine.cycles[0], 6u);
  for (size_t i = 10; i < 50; ++i) EXPECT_EQ(fine.cycles[i] - fine.cycles[i - 1], 5u);
}

namespace {
// One read through HP0 from a core in a 150 MHz domain; returns issue and done cycles.
std::pair<uint64_t, uint64_t> run_read(unsigned quantum, uint64_t* expect_done) {
  Config cfg;
  ZynqParams zp;
  zp.read(cfg);
  auto ps = std::make_unique<ZynqPs>("ps", zp);
  auto dom = std::make_unique<ClockDomain>("pl", zp.hp[0].clock_mhz, quantum);
  TlmMasterPort& m = dom->add_master("m", 4);
  m.m_axi.bind(ps->s_axi_hp[0].s_axi);
  m.set_lookahead(ps->lookahead(0));
  Reader rd;
  rd.bus = &m;
  rd.addr = 0x10000000;
  rd.started = true;
  dom->engine().add(&rd);
  sc_core::sc_start(sc_time(5, sc_core::SC_US));
  // The request leaves at the issue edge; the path latency is what test_bus_paths checks.
  const auto& hp = zp.hp[0];
  const auto& d = zp.ddr;
  double t_hp = 1e6 / hp.clock_mhz, t_ddr = 1e6 / d.clock_mhz;
  double dram = 128 * 1e12 / (d.clock_mhz * 1e6 * 2 * d.bus_bits / 8 * d.eff_rand_read);
  double port = 128 * 1e12 / (d.port_clock_mhz * 1e6 * d.port_bits / 8);
  double lat = hp.latency_cycles * t_hp + std::max(dram, port) + d.latency_cycles * t_ddr +
               16 * t_hp + hp.resp_latency_cycles * t_hp;
  double issue_ps = rd.issue_cycle * (1e6 / hp.clock_mhz);
  *expect_done = static_cast<uint64_t>(std::ceil((issue_ps + lat) / (1e6 / hp.clock_mhz) - 1e-6));
  return {rd.issue_cycle, rd.done_cycle};
}
}  // namespace

TEST(ClockDomain, BurstCompletesInTheCycleAfterItsResponse) {
  uint64_t expect = 0;
  auto r = run_read(256, &expect);
  EXPECT_EQ(r.first, 0u);
  EXPECT_EQ(r.second, expect);
}

TEST(ClockDomain, BurstCycleSameWithQuantumOne) {
  uint64_t expect = 0;
  auto r = run_read(1, &expect);
  EXPECT_EQ(r.second, expect);
}

namespace {
// The firmware writes a register at a known time; the core records the cycle it saw it in.
struct Recorder final : Tickable {
  RegBank regs;
  uint64_t seen_cycle = 0;
  bool seen = false;
  Recorder() {
    RegDef d;
    d.name = "CTRL";
    regs.add(0x0, d);
  }
  void tick(uint64_t c) override {
    if (!seen && regs.get(0x0) == 0xA5) {
      seen = true;
      seen_cycle = c;
    }
  }
  bool idle() const override { return true; }
};

uint64_t run_write(unsigned quantum, double busy_pl_cycles, uint64_t* expect) {
  Config cfg;
  ZynqParams zp;
  zp.read(cfg);
  auto ps = std::make_unique<ZynqPs>("ps", zp);
  auto dom = std::make_unique<ClockDomain>("pl", 150.0, quantum);
  Recorder rec;
  dom->engine().add(&rec);
  // Something that keeps the domain busy (and running ahead) while the write arrives.
  AxisFifo& f = dom->engine().make_fifo("busy", 8, 2);
  VectorSource src(f, beats(static_cast<size_t>(busy_pl_cycles)));
  VectorSink sink(f, 1, static_cast<size_t>(busy_pl_cycles));
  dom->engine().add(&src);
  dom->engine().add(&sink);
  RegTarget tgt("tgt", rec.regs, dom.get(), dom->period());
  ps->m_axi_gp0.map(0x43C00000, 0x1000, "rec");
  ps->m_axi_gp0.m_axi.bind(tgt.s_axi_lite);
  ps->attach_domain(*dom);
  const sc_time t_write(1234.5, sc_core::SC_NS);
  ps->cpu.set_firmware([t_write](Hal& hal) {
    hal.usleep(t_write.to_seconds() * 1e6);
    hal.out32(0x43C00000, 0xA5);
  });
  sc_core::sc_start(sc_time(10, sc_core::SC_US));
  // Arrival: issue time + GP request half + the slave's handshake; seen at the next edge.
  const double arrival_ps = t_write.to_seconds() * 1e12 +
                            ps->m_axi_gp0.request_latency(true).to_seconds() * 1e12 +
                            dom->period().to_seconds() * 1e12;
  *expect = static_cast<uint64_t>(std::ceil(arrival_ps / (1e6 / 150.0) - 1e-6));
  return rec.seen_cycle;
}
}  // namespace

TEST(ClockDomain, RegisterWriteSeenAtItsArrivalEdgeWhileBusy) {
  uint64_t expect = 0;
  EXPECT_EQ(run_write(100000, 1000, &expect), expect);
}

TEST(ClockDomain, RegisterWriteSeenAtItsArrivalEdgeWhileIdle) {
  uint64_t expect = 0;
  EXPECT_EQ(run_write(100000, 3, &expect), expect);
}
