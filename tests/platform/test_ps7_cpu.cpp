// The PS stub: MMIO over GP0 at its latency, DECERR on unmapped addresses, interrupts,
// the cost model and its DRAM traffic.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "platform/ps7/zynq_ps.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"
#include "platform/sc/traffic_gen.h"
#include "platform/sim/config.h"

using namespace zvp;
using sc_core::sc_time;

namespace {
struct Rig {
  Config cfg;
  ZynqParams zp;
  std::unique_ptr<ZynqPs> ps;
  std::unique_ptr<ClockDomain> dom;
  RegBank regs;
  std::unique_ptr<RegTarget> tgt;
  explicit Rig(bool with_slave = true) {
    zp.read(cfg);
    ps = std::make_unique<ZynqPs>("ps", zp);
    if (with_slave) {
      dom = std::make_unique<ClockDomain>("pl", 100.0);
      RegDef d;
      d.name = "R0";
      d.reset = 0x1234;
      regs.add(0x0, d);
      tgt = std::make_unique<RegTarget>("tgt", regs, dom.get(), sc_core::SC_ZERO_TIME);
      ps->m_axi_gp0.map(0x43C00000, 0x10000, "slave");
      ps->m_axi_gp0.m_axi.bind(tgt->s_axi_lite);
      ps->attach_domain(*dom);
    }
  }
};
}  // namespace

// GP0 at 100 MHz: a read costs read_latency_cycles, a write write_latency_cycles, when the
// slave answers at once on a clock edge.
TEST(Ps7Cpu, MmioCostsTheGpLatency) {
  Rig r;
  sc_time t_read, t_write;
  uint32_t v = 0;
  r.ps->cpu.set_firmware([&](Hal& hal) {
    hal.usleep(1.0);  // on a 100 MHz edge
    sc_time t0 = sc_core::sc_time_stamp();
    v = hal.in32(0x43C00000);
    t_read = sc_core::sc_time_stamp() - t0;
    t0 = sc_core::sc_time_stamp();
    hal.out32(0x43C00000, 7);
    t_write = sc_core::sc_time_stamp() - t0;
  });
  sc_core::sc_start();
  EXPECT_EQ(v, 0x1234u);
  EXPECT_EQ(r.regs.get(0), 7u);
  EXPECT_EQ(t_read, sc_time(10.0 * r.zp.gp0.read_latency_cycles, sc_core::SC_NS));
  EXPECT_EQ(t_write, sc_time(10.0 * r.zp.gp0.write_latency_cycles, sc_core::SC_NS));
  EXPECT_EQ(r.ps->cpu.st.mmio_reads, 1u);
}

TEST(Ps7Cpu, UnmappedMmioIsDecErrAndCounted) {
  Rig r;
  uint32_t v = 1;
  r.ps->cpu.set_firmware([&](Hal& hal) {
    v = hal.in32(0x47000000);
    hal.out32(0x7FFFFFF0, 5);
  });
  sc_core::sc_start();
  EXPECT_EQ(v, 0u);
  EXPECT_EQ(r.ps->cpu.st.mmio_errors, 2u);
  EXPECT_EQ(r.ps->m_axi_gp0.errors, 2u);
  EXPECT_EQ(r.regs.errors, 0u);
}

TEST(Ps7Cpu, ComputeChargesTheCpiTable) {
  Rig r(false);
  sc_time spent;
  InstrMix m;
  m.alu = 1000;
  m.mul = 100;   // 2 cycles each
  m.vfp_div = 10;  // 15 cycles each
  r.ps->cpu.set_firmware([&](Hal& hal) {
    sc_time t0 = sc_core::sc_time_stamp();
    hal.compute(m);
    spent = sc_core::sc_time_stamp() - t0;
  });
  sc_core::sc_start();
  // Dual issue: the two integer pipelines carry 1000 ALU + 100 x 2 multiply cycles = 600
  // (above the 1100 / 2 issue slots); the divides are not pipelined: + 10 x 15.
  const double cycles = (1000 + 200) / 2.0 + 150;
  EXPECT_NEAR(spent.to_seconds() * 1e9, cycles * 1e3 / r.zp.cpu.clock_mhz, 1e-3);
  EXPECT_EQ(r.ps->cpu.st.compute_cycles, 750u);
}

// DRAM traffic of the cost model goes through DDR port 0: alone it is bounded by the line
// fills in flight; with four HP masters saturating the DRAM it takes longer.
TEST(Ps7Cpu, DramTrafficCompetesWithPlMasters) {
  Config cfg;
  for (int i = 0; i < 4; ++i) {
    cfg.add_override("hp" + std::to_string(i) + ".clock_mhz=250");
  }
  ZynqParams zp;
  zp.read(cfg);
  auto ps = std::make_unique<ZynqPs>("ps", zp);
  std::vector<std::unique_ptr<TrafficGen>> tgs;
  for (int i = 0; i < 4; ++i) {
    TrafficParams tp;
    tp.enable = true;
    tp.clock_mhz = 250;
    tp.total_bytes = 4 << 20;
    tp.base = 0x10000000 + i * 0x01000000;
    tgs.push_back(std::make_unique<TrafficGen>(("tg" + std::to_string(i)).c_str(), tp, i));
    tgs.back()->m_axi.bind(ps->s_axi_hp[i].s_axi);
  }
  sc_time alone, loaded;
  InstrMix m;
  m.dram_read_bytes = 256 * 1024;
  ps->cpu.set_firmware([&](Hal& hal) {
    hal.usleep(100);  // the generators run from t = 0: at 100 us the DRAM is saturated
    sc_time t0 = sc_core::sc_time_stamp();
    hal.compute(m);
    loaded = sc_core::sc_time_stamp() - t0;
    hal.usleep(6000);  // they are done by then (16 MB at about 4 GB/s)
    t0 = sc_core::sc_time_stamp();
    hal.compute(m);
    alone = sc_core::sc_time_stamp() - t0;
  });
  sc_core::sc_start();
  EXPECT_EQ(ps->cpu.st.dram_read_bytes, 2u * 256 * 1024);
  EXPECT_GT(loaded.to_seconds(), 1.5 * alone.to_seconds());
  EXPECT_GT(ps->ddr.port_stats(0).read_bursts, 0u);
}

// The cost-model line stream ahead of the kernel (cpu.stream_ahead) against the same stream line
// by line: a PS with a random, rate-limited mix of reads and writes on HP0 and HP2 while the
// firmware's computes stream reads and writes to the DRAM, some while the PL masters run, some
// after. Every compute's end, every DDR port's bytes, bursts and wait, the data bus's busy time
// and turnarounds, the HP port's latencies and stalls and each master's latency, wait and
// stall time must agree.
struct StreamRun {
  Config cfg;
  ZynqParams zp;
  std::unique_ptr<ZynqPs> ps;
  std::vector<std::unique_ptr<TrafficGen>> tgs;
  std::vector<uint64_t> ends;  // fs: each compute's end

  StreamRun(const std::string& name, bool ahead) {
    cfg.add_override(std::string("cpu.stream_ahead=") + (ahead ? "true" : "false"));
    zp.read(cfg);
    ps = std::make_unique<ZynqPs>(name.c_str(), zp);
    for (unsigned hp : {0u, 2u}) {
      TrafficParams tp;
      tp.enable = true;
      tp.pattern = "random";
      tp.read_fraction = 0.6;
      tp.clock_mhz = 150;
      tp.rate_mbps = hp ? 700 : 300;
      tp.total_bytes = hp ? 192 << 10 : 96 << 10;
      tp.base = 0x10000000 + hp * 0x01000000;
      tp.seed = 7 + hp;
      tgs.push_back(std::make_unique<TrafficGen>((name + "_tg" + std::to_string(hp)).c_str(), tp, int(hp)));
      tgs.back()->m_axi.bind(ps->s_axi_hp[hp].s_axi);
    }
    ps->cpu.set_on_exit([] {});
    ps->cpu.set_firmware([this](Hal& hal) {
      for (unsigned k = 0; k < 12; ++k) {
        InstrMix m;
        m.alu = 3000 * (k % 4);
        m.dram_read_bytes = (k % 3 + 1) * 20000 + 32 * k;
        m.dram_write_bytes = (k % 2) * 9000 + (k == 5 ? 50000 : 0);
        hal.compute(m);
        ends.push_back(sc_core::sc_time_stamp().value());
        hal.usleep(0.5 + 0.37 * k);
      }
    });
  }
  std::vector<double> signature() const {
    std::vector<double> v(ends.begin(), ends.end());
    const DdrController& d = ps->ddr;
    for (unsigned i = 0; i < DdrController::kPorts; ++i) {
      const auto& s = d.port_stats(i);
      for (uint64_t x : {s.read_bytes, s.write_bytes, s.read_bursts, s.write_bursts, s.wait_cycles})
        v.push_back(double(x));
    }
    v.push_back(double(d.busy_cycles()));
    for (unsigned hp : {0u, 2u}) {
      const auto& s = ps->s_axi_hp[hp].stats();
      for (uint64_t x : {s.latency_cycles_sum, s.latency_min, s.latency_max, s.stall_cycles})
        v.push_back(double(x));
    }
    for (const auto& tg : tgs)
      for (uint64_t x : {tg->latency_ps_sum, tg->latency_ps_max, tg->wait_ps, tg->blocked_ps,
                         static_cast<uint64_t>(tg->finish_time().value())})
        v.push_back(double(x));
    return v;
  }
};

TEST(Ps7Cpu, StreamAheadEqualsTheLineByLineStream) {
  // Both in one simulation: the other's processes are always due before the next line, so
  // the stream that may run ahead finds no stretch to run and must keep to the kernel.
  StreamRun ahead("a", true), plain("b", false);
  sc_core::sc_start();
  ASSERT_EQ(ahead.ends.size(), 12u);
  ASSERT_EQ(plain.ends.size(), 12u);
  EXPECT_EQ(ahead.signature(), plain.signature());
  EXPECT_EQ(plain.ps->cpu.lines_ahead, 0u);
}

// Alone in its simulation the stream runs ahead for long stretches; the line-by-line stream,
// alone in another process, gives the figures below (ends in fs, then the counters).
const std::vector<double>& stream_alone_figures() {
  static const std::vector<double> v = {
      14819373269, 52119553926, 97867642494, 120945221833, 152708621452, 244414126238,
      262062089302, 300003797436, 344128858939, 367451305399, 398489418912, 449553640761, 482112,
      104128, 15066, 3254, 56701, 0, 0, 0, 0, 0, 62720, 35584, 490, 278, 1668, 120448, 76160, 941,
      595, 4033, 117532, 35658, 46, 51, 0, 71498, 46, 52, 0, 239024976, 343095, 3450896, 0,
      327560070735, 479243305, 351239, 8095134, 0, 280992451651};
  return v;
}

void stream_alone(bool ahead) {
  StreamRun r("s", ahead);
  sc_core::sc_start();
  ASSERT_EQ(r.ends.size(), 12u);
  const std::vector<double> got = r.signature();
  EXPECT_EQ(got, stream_alone_figures());
  if (ahead) EXPECT_GT(r.ps->cpu.lines_ahead, r.ps->cpu.st.dram_read_bytes / 32 / 2);
}

TEST(Ps7Cpu, StreamAheadAloneGivesTheLineByLineFigures) { stream_alone(true); }
TEST(Ps7Cpu, LineByLineStreamAloneGivesItsFigures) { stream_alone(false); }

TEST(Ps7Cpu, InterruptHandlerRunsAfterEntryLatency) {
  Rig r(false);
  sc_core::sc_signal<bool>& line = r.ps->irq_f2p[3];
  struct Ctx {
    sc_time at;
    int calls = 0;
  } ctx;
  r.ps->cpu.set_firmware([&](Hal& hal) {
    hal.gic_connect(ZynqPs::gic_id(3), [](void* p) {
      auto* c = static_cast<Ctx*>(p);
      c->at = sc_core::sc_time_stamp();
      ++c->calls;
    }, &ctx);
    hal.gic_enable(ZynqPs::gic_id(3), true);
    hal.wfi();
  });
  struct Driver : sc_core::sc_module {
    SC_HAS_PROCESS(Driver);
    sc_core::sc_signal<bool>& s;
    Driver(sc_core::sc_module_name n, sc_core::sc_signal<bool>& sig) : sc_module(n), s(sig) {
      SC_THREAD(run);
    }
    void run() {
      wait(sc_time(2, sc_core::SC_US));
      s.write(true);
    }
  } drv("drv", line);
  sc_core::sc_start();
  EXPECT_EQ(ZynqPs::gic_id(3), 64u);
  EXPECT_EQ(ZynqPs::gic_id(8), 84u);
  EXPECT_EQ(ctx.calls, 1);
  const double expect_ns = 2000 + r.zp.cpu.irq_latency_cycles * 1e3 / r.zp.cpu.clock_mhz;
  EXPECT_NEAR(ctx.at.to_seconds() * 1e9, expect_ns, 0.01);
}

TEST(Ps7Cpu, ZynqMpFamilyHasWideAxi4HpPorts) {
  Config cfg;
  cfg.add_override("platform.family=zynqmp");
  ZynqParams zp;
  zp.read(cfg);
  EXPECT_EQ(zp.hp[0].data_bits, 128u);
  EXPECT_EQ(zp.hp[0].max_beats, 256u);
  EXPECT_EQ(zp.ddr.bus_bits, 64u);
  EXPECT_NEAR(zp.ddr.peak_bytes_per_s(), 19.2e9, 1e6);
}
