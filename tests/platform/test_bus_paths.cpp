// TLM behaviour of the PS slave ports and the DDR controller: path latency to the cycle,
// protocol errors, data integrity.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "platform/ps7/zynq_ps.h"
#include "platform/sim/config.h"

using namespace zvp;
using sc_core::sc_time;
using sc_core::SC_PS;

namespace {

// An initiator that runs one scripted list of bursts through a socket, one at a time.
struct Probe : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Probe> m_axi{"m_axi"};
  struct Op {
    uint64_t addr;
    bool write;
    unsigned beats, beat_bytes, len;
    std::vector<uint8_t> data;
    tlm::tlm_response_status status;
    sc_time latency;
    Op(uint64_t a, bool w, unsigned b, unsigned bb, unsigned l)
        : addr(a), write(w), beats(b), beat_bytes(bb), len(l), status(tlm::TLM_INCOMPLETE_RESPONSE) {}
  };
  std::vector<Op> ops;
  sc_core::sc_event resp_ev;
  sc_time resp_delay;
  SC_HAS_PROCESS(Probe);
  explicit Probe(sc_core::sc_module_name n) : sc_module(n) {
    m_axi.register_nb_transport_bw(this, &Probe::bw);
    SC_THREAD(run);
  }
  tlm::tlm_sync_enum bw(tlm::tlm_generic_payload&, tlm::tlm_phase&, sc_time& d) {
    resp_delay = d;
    resp_ev.notify(sc_core::SC_ZERO_TIME);
    return tlm::TLM_COMPLETED;
  }
  void run() {
    wait(sc_time(1, sc_core::SC_US));
    for (auto& op : ops) {
      tlm::tlm_generic_payload p;
      auto* e = new AxiExt;
      e->beats = static_cast<uint16_t>(op.beats);
      e->beat_bytes = static_cast<uint16_t>(op.beat_bytes);
      p.set_extension(e);
      p.set_address(op.addr);
      p.set_command(op.write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
      op.data.resize(op.len);
      p.set_data_ptr(op.data.data());
      p.set_data_length(op.len);
      p.set_streaming_width(op.len);
      p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      tlm::tlm_phase ph = tlm::BEGIN_REQ;
      sc_time d = sc_core::SC_ZERO_TIME;
      sc_time t0 = sc_core::sc_time_stamp();
      if (m_axi->nb_transport_fw(p, ph, d) == tlm::TLM_COMPLETED) {
        wait(d);
      } else {
        wait(resp_ev);
        wait(resp_delay);
      }
      op.latency = sc_core::sc_time_stamp() - t0;
      op.status = p.get_response_status();
      wait(sc_time(1, sc_core::SC_US));
    }
  }
};

struct Rig {
  ZynqParams zp;
  std::unique_ptr<ZynqPs> ps;
  std::unique_ptr<Probe> probe;
  explicit Rig(unsigned port = 0) {
    Config cfg;
    zp.read(cfg);
    ps = std::make_unique<ZynqPs>("ps", zp);
    probe = std::make_unique<Probe>("probe");
    probe->m_axi.bind(ps->s_axi_hp[port].s_axi);
  }
};

}  // namespace

// A single 16-beat read on an idle HP0 takes: the request path (latency_cycles port clocks),
// the DRAM service of 128 bytes or the controller port's transfer, whichever is longer, the
// fixed DRAM latency, 16 beats out of the read FIFO at the port clock and the response path.
TEST(BusPaths, SingleReadLatencyIsThePathLatency) {
  Rig r;
  r.probe->ops.emplace_back(0x10000000, false, 16, 8, 128);
  sc_core::sc_start();
  const auto& hp = r.zp.hp[0];
  const auto& d = r.zp.ddr;
  double t_hp = 1e6 / hp.clock_mhz;
  double t_ddr = 1e6 / d.clock_mhz;
  double dram = 128 * 1e12 / (d.clock_mhz * 1e6 * 2 * d.bus_bits / 8 * d.eff_rand_read);
  double port = 128 * 1e12 / (d.port_clock_mhz * 1e6 * d.port_bits / 8);
  double expect = hp.latency_cycles * t_hp + std::max(dram, port) + d.latency_cycles * t_ddr +
                  16 * t_hp + hp.resp_latency_cycles * t_hp;
  EXPECT_EQ(r.probe->ops[0].status, tlm::TLM_OK_RESPONSE);
  EXPECT_NEAR(r.probe->ops[0].latency.to_seconds() * 1e12, expect, 0.1);  // fs rounding only
}

TEST(BusPaths, WriteThenReadReturnsTheData) {
  Rig r;
  Probe::Op w{0x10000100, true, 16, 8, 128};
  w.data.resize(128);
  for (int i = 0; i < 128; ++i) w.data[i] = static_cast<uint8_t>(i * 7 + 3);
  r.probe->ops.push_back(w);
  r.probe->ops.emplace_back(0x10000100, false, 16, 8, 128);
  sc_core::sc_start();
  EXPECT_EQ(r.probe->ops[0].status, tlm::TLM_OK_RESPONSE);
  EXPECT_EQ(r.probe->ops[1].status, tlm::TLM_OK_RESPONSE);
  EXPECT_EQ(r.probe->ops[1].data, w.data);
}

TEST(BusPaths, FourKbCrossingIsAnErrorAndWritesNothing) {
  Rig r;
  Probe::Op w{0x10000FC0, true, 16, 8, 128};  // 0x...FC0 + 128 crosses 0x...1000
  w.data.assign(128, 0xAB);
  r.probe->ops.push_back(w);
  sc_core::sc_start();
  EXPECT_EQ(r.probe->ops[0].status, tlm::TLM_GENERIC_ERROR_RESPONSE);
  EXPECT_EQ(r.ps->s_axi_hp[0].stats().errors, 1u);
  std::vector<uint8_t> mem(128, 0x55);
  r.ps->ddr.memory().read(0x10000FC0, mem.data(), mem.size());
  for (uint8_t b : mem) EXPECT_EQ(b, 0);
  EXPECT_EQ(r.ps->ddr.memory().pages_allocated(), 0u);
}

TEST(BusPaths, SeventeenBeatsOnAxi3IsAnError) {
  Rig r;
  Probe::Op w{0x10000000, true, 17, 8, 136};
  w.data.assign(136, 1);
  r.probe->ops.push_back(w);
  sc_core::sc_start();
  EXPECT_EQ(r.probe->ops[0].status, tlm::TLM_GENERIC_ERROR_RESPONSE);
  EXPECT_EQ(r.ps->ddr.memory().pages_allocated(), 0u);
}

TEST(BusPaths, UnmappedAddressIsDecErr) {
  Rig r;
  Probe::Op w{0x00040000, true, 4, 8, 32};  // below the HP window (OCM region)
  w.data.assign(32, 9);
  r.probe->ops.push_back(w);
  r.probe->ops.emplace_back(0x50000000, false, 4, 8, 32);  // beyond the DDR
  sc_core::sc_start();
  EXPECT_EQ(r.probe->ops[0].status, tlm::TLM_ADDRESS_ERROR_RESPONSE);
  EXPECT_EQ(r.probe->ops[1].status, tlm::TLM_ADDRESS_ERROR_RESPONSE);
  EXPECT_EQ(r.ps->ddr.memory().pages_allocated(), 0u);
  EXPECT_EQ(r.ps->s_axi_hp[0].stats().errors, 2u);
}

TEST(BusPaths, BeatWiderThanPortIsAnError) {
  Rig r;
  r.probe->ops.emplace_back(0x10000000, false, 4, 16, 64);  // 128-bit beats on a 64-bit port
  sc_core::sc_start();
  EXPECT_EQ(r.probe->ops[0].status, tlm::TLM_GENERIC_ERROR_RESPONSE);
}
