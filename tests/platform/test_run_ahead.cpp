// A clock domain's run-ahead (steps after a quiet cycle without re-deciding) against the same
// system decided cycle by cycle: two copies of one system in one simulation, one with the
// run-ahead on and one with it off, on seeded random back-pressure, starvation, memory latency
// and register accesses. Every cycle, beat, stall counter, datum and interrupt edge must agree.
// The same comparison for the dormancy of the DMA channels (a channel blocked on its stream is
// not stepped and counts its cycles in bulk): dormancy on against off, both running ahead.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tlm_utils/peq_with_cb_and_phase.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "ip/axi_dma/axi_dma.h"
#include "ip/cnn_simd/cnn_stream_glue.h"
#include "platform/sc/clock_domain.h"
#include "tests/support/dma_compare.h"

using namespace zvp;
using sc_core::sc_time;
using sc_core::SC_NS;

namespace {

uint64_t mix(uint64_t x) {  // splitmix64: a pattern that depends on (seed, cycle) only
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct Pattern {
  uint64_t seed;
  unsigned pct;  // percent of cycles in which the side is ready
  bool on(uint64_t cycle) const { return mix(seed ^ (cycle * 0x100000001B3ull)) % 100 < pct; }
};

// Takes beats when its pattern says so, until it has `expect`.
struct RandomSink final : Tickable {
  RandomSink(AxisFifo& in, Pattern p, size_t expect) : in_(in), p_(p), expect_(expect) {}
  void tick(uint64_t cycle) override {
    if (got.size() >= expect_ || !p_.on(cycle)) return;
    AxisBeat b;
    if (in_.try_pop(b)) got.push_back(b), cycles.push_back(cycle);
  }
  bool idle() const override { return got.size() >= expect_; }
  std::vector<AxisBeat> got;
  std::vector<uint64_t> cycles;

 private:
  AxisFifo& in_;
  Pattern p_;
  size_t expect_;
};

// Offers beat i when its pattern says so; TLAST on the last.
struct RandomSource final : Tickable {
  RandomSource(AxisFifo& out, Pattern p, size_t n) : out_(out), p_(p), n_(n) {}
  void tick(uint64_t cycle) override {
    if (sent >= n_ || !p_.on(cycle)) return;
    AxisBeat b;
    b.data[0] = mix(p_.seed + sent);
    b.keep = (1ull << out_.width_bytes()) - 1;
    b.last = sent + 1 == n_;
    if (out_.try_push(b)) cycles.push_back(cycle), ++sent;
  }
  bool idle() const override { return sent >= n_; }
  size_t sent = 0;
  std::vector<uint64_t> cycles;

 private:
  AxisFifo& out_;
  Pattern p_;
  size_t n_;
};

// A memory behind two AXI target sockets that decides each burst after a random delay and
// completes it a random time (at least `lookahead`) after deciding.
class RandomLatencyMemory final : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<RandomLatencyMemory> rd, wr;
  std::vector<uint8_t> mem;
  static constexpr uint64_t kBase = 0x10000000;

  RandomLatencyMemory(sc_core::sc_module_name n, uint64_t seed, sc_time lookahead)
      : sc_module(n), rd("rd"), wr("wr"), mem(1 << 16), seed_(seed), look_(lookahead),
        peq_(this, &RandomLatencyMemory::decide) {
    rd.register_nb_transport_fw(this, &RandomLatencyMemory::fw_rd);
    wr.register_nb_transport_fw(this, &RandomLatencyMemory::fw_wr);
    for (size_t i = 0; i < mem.size(); ++i) mem[i] = static_cast<uint8_t>(mix(seed + i));
  }

 private:
  tlm::tlm_sync_enum fw_rd(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_time& d) {
    return fw(p, ph, d, &rd);
  }
  tlm::tlm_sync_enum fw_wr(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_time& d) {
    return fw(p, ph, d, &wr);
  }
  tlm::tlm_sync_enum fw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_time& d,
                        tlm_utils::simple_target_socket<RandomLatencyMemory>* s) {
    if (ph != tlm::BEGIN_REQ) return tlm::TLM_COMPLETED;
    uint8_t* m = mem.data() + (p.get_address() - kBase);
    if (p.is_read()) std::memcpy(p.get_data_ptr(), m, p.get_data_length());
    else std::memcpy(m, p.get_data_ptr(), p.get_data_length());
    p.set_response_status(tlm::TLM_OK_RESPONSE);
    const uint64_t r = mix(seed_ + n_++);
    if (r % 3 == 0) {  // decided at once, completed after the lookahead and some more
      d += look_ + sc_time(static_cast<double>(r % 97), SC_NS);
      return tlm::TLM_COMPLETED;
    }
    sock_[&p] = s;
    tlm::tlm_phase dp = tlm::BEGIN_RESP;
    peq_.notify(p, dp, d + sc_time(static_cast<double>(r % 211), SC_NS));
    return tlm::TLM_ACCEPTED;
  }
  void decide(tlm::tlm_generic_payload& p, const tlm::tlm_phase& ph) {
    tlm::tlm_phase out = ph;
    sc_time d = look_ + sc_time(static_cast<double>(mix(seed_ ^ n_++) % 53), SC_NS);
    (*sock_[&p])->nb_transport_bw(p, out, d);
  }
  uint64_t seed_, n_ = 0;
  sc_time look_;
  tlm_utils::peq_with_cb_and_phase<RandomLatencyMemory> peq_;
  std::map<tlm::tlm_generic_payload*, tlm_utils::simple_target_socket<RandomLatencyMemory>*> sock_;
};

// Records the times an interrupt line changes.
class IrqLog final : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(IrqLog);
  IrqLog(sc_core::sc_module_name n, sc_core::sc_signal<bool>& s) : sc_module(n), s_(s) {
    SC_METHOD(on_change);
    sensitive << s_;
    dont_initialize();
  }
  std::vector<sc_time> edges;

 private:
  void on_change() { edges.push_back(sc_core::sc_time_stamp()); }
  sc_core::sc_signal<bool>& s_;
};

// How long a register access travels before it arrives (a long path).
sc_time lead() { return sc_time(1, sc_core::SC_US); }

// The firmware side: waits for the MM2S interrupt, clears it and starts the next transfer,
// through the register slave (barriers) at random moments.
class Driver final : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(Driver);
  tlm_utils::simple_initiator_socket<Driver> m;
  Driver(sc_core::sc_module_name n, sc_core::sc_signal<bool>& irq, uint64_t seed, unsigned xfers,
         uint32_t bytes)
      : sc_module(n), m("m"), irq_(irq), seed_(seed), xfers_(xfers), bytes_(bytes) {
    SC_THREAD(run);
  }

 private:
  void write(uint32_t off, uint32_t v) {
    tlm::tlm_generic_payload p;
    p.set_command(tlm::TLM_WRITE_COMMAND);
    p.set_address(off);
    p.set_data_ptr(reinterpret_cast<unsigned char*>(&v));
    p.set_data_length(4);
    p.set_streaming_width(4);
    p.set_byte_enable_ptr(nullptr);
    sc_time d = lead();  // the access arrives lead() after it leaves (a long path)
    m->b_transport(p, d);
    wait(d);
  }
  void run() {
    using namespace axi_dma;
    for (unsigned i = 1; i < xfers_; ++i) {
      while (!irq_.read()) wait(irq_.value_changed_event());
      wait(sc_time(static_cast<double>(mix(seed_ + i) % 300), SC_NS));
      write(kMm2sDmasr, kSrIocIrq);
      write(kMm2sSa, static_cast<uint32_t>(RandomLatencyMemory::kBase + i * bytes_));
      write(kMm2sLength, bytes_);
    }
  }
  sc_core::sc_signal<bool>& irq_;
  uint64_t seed_;
  unsigned xfers_;
  uint32_t bytes_;
};

struct Params {
  uint64_t seed = 1;
  unsigned depth = 4;      // every stream FIFO
  unsigned quantum = 64;   // the domains' quantum
  unsigned sink_pct = 70, src_pct = 60;
  unsigned xfers = 3;      // MM2S transfers (the first started before the run)
  uint32_t bytes = 2048;   // per MM2S transfer
  size_t in_beats = 300;   // 8-byte beats into S2MM
  bool unstable_horizon = false;
};

// One copy: DMA MM2S (8 B) -> splitter -> 2 x 4 B -> combiner -> 8 B -> random sink, random
// source -> 8 B -> DMA S2MM, in a 150 MHz domain; a driver restarts MM2S on its interrupt.
struct System {
  std::unique_ptr<ClockDomain> dom;
  std::unique_ptr<RandomLatencyMemory> mem;
  std::unique_ptr<AxiDma> dma;
  std::unique_ptr<CnnAxisSplitter> split;
  std::unique_ptr<CnnAxisCombiner> comb;
  std::unique_ptr<RandomSink> sink;
  std::unique_ptr<RandomSource> src;
  std::unique_ptr<Driver> drv;
  std::unique_ptr<IrqLog> log_mm2s, log_s2mm;
  sc_core::sc_signal<bool> irq_mm2s, irq_s2mm;
  std::vector<AxisFifo*> fifos;

  System(const std::string& n, const Params& p, bool run_ahead, bool dormancy = false)
      : irq_mm2s((n + "_irq_mm2s").c_str()), irq_s2mm((n + "_irq_s2mm").c_str()) {
    const sc_time look(20, SC_NS);
    dom = std::make_unique<ClockDomain>((n + "_pl").c_str(), 150.0, p.quantum);
    dom->set_run_ahead(run_ahead);
    dom->set_dormancy(dormancy);
    CycleEngine& e = dom->engine();
    AxisFifo& mm2s = e.make_fifo("mm2s", 8, p.depth);
    AxisFifo& h0 = e.make_fifo("h0", 4, p.depth);
    AxisFifo& h1 = e.make_fifo("h1", 4, p.depth);
    AxisFifo& out = e.make_fifo("out", 8, p.depth);
    AxisFifo& s2mm = e.make_fifo("s2mm", 8, p.depth);
    fifos = {&mm2s, &h0, &h1, &out, &s2mm};
    AxiDmaConfig dc;
    dc.mm_width_bits = 64;
    dc.mm2s_stream_bits = dc.s2mm_stream_bits = 64;
    dc.fifo_bytes = 256;
    dc.max_outstanding = 2 + p.seed % 3;
    mem = std::make_unique<RandomLatencyMemory>((n + "_mem").c_str(), p.seed, look);
    dma = std::make_unique<AxiDma>((n + "_dma").c_str(), *dom, dc, &mm2s, &s2mm);
    dma->m_axi_mm2s.m_axi.bind(mem->rd);
    dma->m_axi_s2mm.m_axi.bind(mem->wr);
    dma->m_axi_mm2s.set_lookahead(look);
    dma->m_axi_s2mm.set_lookahead(look);
    dma->connect_irq(&irq_mm2s, &irq_s2mm);
    split = std::make_unique<CnnAxisSplitter>(mm2s, std::vector<AxisFifo*>{&h0, &h1});
    comb = std::make_unique<CnnAxisCombiner>(std::vector<AxisFifo*>{&h0, &h1}, out);
    sink = std::make_unique<RandomSink>(out, Pattern{p.seed * 7 + 1, p.sink_pct},
                                        size_t(p.xfers) * p.bytes / 8);
    src = std::make_unique<RandomSource>(s2mm, Pattern{p.seed * 13 + 5, p.src_pct}, p.in_beats);
    for (Tickable* t : std::initializer_list<Tickable*>{split.get(), comb.get(), sink.get(), src.get()})
      e.add(t);
    drv = std::make_unique<Driver>((n + "_drv").c_str(), irq_mm2s, p.seed, p.xfers, p.bytes);
    drv->m.bind(dma->s_axi_lite.s_axi_lite);
    // The earliest a register access can take effect: the path and the slave after now.
    ClockDomain* d = dom.get();
    dom->set_input_horizon([d] { return sc_core::sc_time_stamp() + lead() + d->period() * 2.0; },
                           true);
    if (p.unstable_horizon)  // a bound re-read every cycle (as a clock converter's)
      dom->add_horizon([d] { return sc_core::sc_time_stamp() + d->period() * 5.0; });
    log_mm2s = std::make_unique<IrqLog>((n + "_log_mm2s").c_str(), irq_mm2s);
    log_s2mm = std::make_unique<IrqLog>((n + "_log_s2mm").c_str(), irq_s2mm);
    using namespace axi_dma;
    RegBank& r = dma->core.regs();
    r.write(kMm2sDmacr, kCrRs | kCrIocIrqEn);
    r.write(kMm2sSa, static_cast<uint32_t>(RandomLatencyMemory::kBase));
    r.write(kMm2sLength, p.bytes);
    r.write(kS2mmDmacr, kCrRs | kCrIocIrqEn);
    r.write(kS2mmDa, static_cast<uint32_t>(RandomLatencyMemory::kBase + 0x8000));
    r.write(kS2mmLength, static_cast<uint32_t>(p.in_beats * 8 + 64));
  }
};

// `a` uses the fast path under test, `b` is the reference.
void expect_same(const System& a, const System& b, const Params& p, bool dormancy = false) {
  // The reference did its work (the comparison is not between two runs that did nothing).
  ASSERT_EQ(b.sink->got.size(), size_t(p.xfers) * p.bytes / 8);
  ASSERT_EQ(b.src->sent, p.in_beats);
  if (dormancy) {
    EXPECT_GT(a.dma->core.napped_cycles, 0u);
    EXPECT_GT(a.dma->core.sleeps, 0u);
    EXPECT_EQ(b.dma->core.napped_cycles, 0u);
    EXPECT_EQ(a.dom->run_ahead_cycles, b.dom->run_ahead_cycles);
    EXPECT_EQ(a.dom->syncs, b.dom->syncs);
  } else {
    EXPECT_GT(a.dom->run_ahead_cycles, 0u);
    EXPECT_EQ(b.dom->run_ahead_cycles, 0u);
  }
  EXPECT_EQ(a.dom->active_cycles, b.dom->active_cycles);
  EXPECT_EQ(a.dom->skipped_cycles, b.dom->skipped_cycles);
  EXPECT_EQ(a.sink->cycles, b.sink->cycles);
  EXPECT_EQ(a.src->cycles, b.src->cycles);
  ASSERT_EQ(a.sink->got.size(), b.sink->got.size());
  for (size_t i = 0; i < a.sink->got.size(); ++i) {
    ASSERT_EQ(a.sink->got[i].data, b.sink->got[i].data) << "beat " << i;
    ASSERT_EQ(a.sink->got[i].last, b.sink->got[i].last) << "beat " << i;
  }
  // The data is the memory's (MM2S) and the source's (S2MM), not only equal between the two.
  for (size_t i = 0; i < b.sink->got.size(); ++i) {
    uint64_t w;
    std::memcpy(&w, b.mem->mem.data() + 8 * i, 8);
    ASSERT_EQ(b.sink->got[i].data[0], w) << "beat " << i;
  }
  for (size_t i = 0; i < p.in_beats; ++i) {
    uint64_t w;
    std::memcpy(&w, b.mem->mem.data() + 0x8000 + 8 * i, 8);
    ASSERT_EQ(w, mix(p.seed * 13 + 5 + i)) << "S2MM word " << i;
  }
  EXPECT_EQ(a.mem->mem, b.mem->mem);
  for (size_t i = 0; i < a.fifos.size(); ++i) {
    const AxisFifo &x = *a.fifos[i], &y = *b.fifos[i];
    EXPECT_EQ(x.beats, y.beats) << x.name();
    EXPECT_EQ(x.stall_cycles, y.stall_cycles) << x.name();
    EXPECT_EQ(x.starve_cycles, y.starve_cycles) << x.name();
    EXPECT_EQ(x.max_occupancy, y.max_occupancy) << x.name();
  }
  test::expect_same_dma(a.dma->core, b.dma->core);
  EXPECT_EQ(a.comb->wait_cycles, b.comb->wait_cycles);
  EXPECT_EQ(a.comb->stall_cycles, b.comb->stall_cycles);
  EXPECT_EQ(a.split->stall_cycles, b.split->stall_cycles);
  EXPECT_EQ(a.log_mm2s->edges, b.log_mm2s->edges);
  EXPECT_EQ(a.log_s2mm->edges, b.log_s2mm->edges);
  EXPECT_EQ(b.log_mm2s->edges.size(), 2u * p.xfers - 1);  // raised, cleared, ..., raised
}

void run(const Params& p) {
  System a("ahead", p, true), b("stepped", p, false);
  sc_core::sc_start(sc_time(200, sc_core::SC_US));
  expect_same(a, b, p);
}


}  // namespace

TEST(RunAhead, EqualsSteppingUnderRandomBackPressure) {
  Params p;
  p.seed = 11;
  run(p);
}

TEST(RunAhead, EqualsSteppingWithShallowFifosAndASlowSink) {
  Params p;
  p.seed = 23;
  p.depth = 2;
  p.sink_pct = 25;
  p.src_pct = 90;
  run(p);
}

TEST(RunAhead, EqualsSteppingWithDeepFifosAndAStarvedDma) {
  Params p;
  p.seed = 37;
  p.depth = 16;
  p.sink_pct = 100;
  p.src_pct = 15;
  p.quantum = 4096;
  run(p);
}

TEST(RunAhead, EqualsSteppingWithQuantumSevenAndAnUnstableHorizon) {
  Params p;
  p.seed = 41;
  p.quantum = 7;
  p.unstable_horizon = true;
  run(p);
}

// Dormancy: a slow sink keeps the MM2S channel blocked on its full stream, a sparse source
// leaves the S2MM channel waiting; the driver's register writes wake a sleeping core. Three
// systems of different FIFO depths, quanta and horizons, each with dormancy on and off, in one
// simulation.
TEST(Dormancy, EqualsTickingEveryCycleUnderRandomBackPressure) {
  // seed, depth, quantum, sink_pct, src_pct, xfers, bytes, in_beats, unstable_horizon
  const std::vector<Params> ps = {{53, 4, 64, 20, 10, 3, 2048, 300, false},
                                  {59, 1, 7, 35, 5, 3, 2048, 300, false},
                                  {61, 16, 64, 90, 4, 5, 2048, 300, true}};
  std::vector<std::unique_ptr<System>> on, off;
  for (const Params& p : ps) {
    const std::string n = std::to_string(p.seed);
    on.push_back(std::make_unique<System>("dormant" + n, p, true, true));
    off.push_back(std::make_unique<System>("awake" + n, p, true, false));
  }
  sc_core::sc_start(sc_time(200, sc_core::SC_US));
  for (size_t i = 0; i < ps.size(); ++i) {
    SCOPED_TRACE("seed " + std::to_string(ps[i].seed));
    expect_same(*on[i], *off[i], ps[i], true);
  }
}
