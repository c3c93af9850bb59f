// AXI traffic generator for a PS slave port: sequential or random addresses, a read/write
// mix, a burst length, a number of outstanding transactions and an optional rate limit. It
// issues at most one address per cycle of its clock and keeps up to `outstanding` bursts in
// flight, so its demand is min(rate, what the port and the DDR give it).
//
// The masters alone on PS slave ports of one DDR controller (set_ps_port) run ahead of the
// kernel together (`ahead`, on by default): while no other process acts, one of their threads
// takes every master's activations and the controller's arbiter decisions in time order, at the
// times the processes would take them, with no SystemC event per burst.
#pragma once
#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "platform/axi/axi_ext.h"
#include "platform/sc/fast_time.h"

namespace zvp {

class AxiSlavePort;
class Config;
class StatsRegistry;

struct TrafficParams {
  bool enable = false;
  std::string pattern = "sequential";  // or "random"
  double read_fraction = 1.0;
  unsigned burst_beats = 16;
  unsigned beat_bytes = 8;
  unsigned outstanding = 8;
  double clock_mhz = 150.0;
  double rate_mbps = 0;           // 0 = as fast as the port accepts (MB/s = 1e6 B/s)
  uint64_t base = 0x10000000;
  uint64_t region_bytes = 16 << 20;
  uint64_t total_bytes = 64 << 20;
  uint32_t seed = 1;
  bool ahead = true;  // runs ahead of the kernel with the other masters of its DDR controller

  void read(Config& cfg, const std::string& section, bool default_enable);
};

class TrafficGen final : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<TrafficGen> m_axi;

  SC_HAS_PROCESS(TrafficGen);
  TrafficGen(sc_core::sc_module_name name, const TrafficParams& p, int master_id);

  bool done() const { return done_; }
  sc_core::sc_time finish_time() const { return finish_; }
  sc_core::sc_event& done_event() { return done_ev_; }
  const TrafficParams& params() const { return p_; }

  uint64_t bytes() const { return bytes_; }
  uint64_t bursts = 0, read_bursts = 0, write_bursts = 0, errors = 0;
  uint64_t latency_ps_sum = 0, latency_ps_min = ~0ull, latency_ps_max = 0;
  uint64_t wait_ps = 0;  // time bursts waited for shared resources on the path
  uint64_t blocked_ps = 0;  // time the master could not issue (all slots in flight)

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

  // The PS slave port m_axi is bound to when this master is its only one: the masters of one
  // DDR controller given their ports run ahead of the kernel together.
  void set_ps_port(AxiSlavePort& port);
  uint64_t activations_ahead = 0;  // activations taken ahead of the kernel (not a report metric)

 private:
  struct Group;
  struct Slot {
    tlm::tlm_generic_payload p;
    AxiExt* ext;
    std::vector<uint8_t> buf;
    sc_core::sc_time issued;
    bool busy = false;
  };
  void run();
  // One activation of the run thread at `now` (the body of its loop between two waits): retires
  // the bursts done by now, issues one if it may, and sets when it next runs (have_wake_,
  // wake_at_). True when the master is done.
  bool activate(const sc_core::sc_time& now);
  void issue(const sc_core::sc_time& now);
  // Whether the activation at `at` ends the run (every burst issued and done by then).
  bool finishes_at(const sc_core::sc_time& at) const;
  Slot* slot_of(const tlm::tlm_generic_payload* p);
  tlm::tlm_sync_enum nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_core::sc_time& d);
  // Slot s completes at `at`, announced at `now`.
  void complete_at(Slot* s, const sc_core::sc_time& at, const sc_core::sc_time& now);
  uint64_t ps_between(sc_core::sc_time from, sc_core::sc_time to) const;
  void retire(Slot* s, const sc_core::sc_time& now);

  TrafficParams p_;
  int master_;
  std::vector<Slot> slots_;
  std::vector<std::pair<sc_core::sc_time, Slot*>> done_heap_;
  sc_core::sc_event wake_ev_, done_ev_;  // wake_ev_: the run thread's only wake-up
  bool waiting_ = false, wait_blocked_ = false;  // the thread sleeps (with all slots in flight)
  sc_core::sc_time wait_from_;                   // since
  bool started_ = false, have_wake_ = false;     // have_wake_: it runs next at wake_at_
  sc_core::sc_time wake_at_, next_issue_, step_;  // step_: from one issue to the next at least
  uint64_t burst_ = 0, region_bursts_ = 0;
  bool random_ = false, mixed_ = false;
  AxiSlavePort* port_ = nullptr;
  unsigned ddr_port_ = 0;  // the DDR controller port behind it
  std::shared_ptr<Group> group_;
  uint64_t bytes_ = 0, issued_bytes_ = 0;
  uint64_t seq_addr_ = 0;
  unsigned in_flight_ = 0;
  bool done_ = false;
  sc_core::sc_time finish_;
  std::mt19937_64 rng_;
  FastTime ft_;
};

}  // namespace zvp
