// A PL clock domain: runs a CycleEngine (the cycle-stepped cores of one clock) inside one
// SC_THREAD and synchronises with the SystemC kernel only where it must.
//
// The domain's local time (its current cycle x period) may run ahead of the kernel. It waits
// for the kernel to catch up (a "sync") before:
//  - a cycle in which a bus response could arrive that the domain does not know yet: an
//    issued burst whose completion time has not been announced has a lower bound of
//    (last sync + the path's minimum post-decision latency); the domain never passes it;
//  - sending the bursts its masters issued in a cycle (they leave at that cycle's time);
//  - changing an interrupt output;
//  - every `quantum` cycles, so that others never see it further ahead than that;
//  - every cycle when tracing, so the VCD shows each cycle at its time.
// Completions announced ahead of time are delivered in the cycle whose edge follows them, so
// the cycle at which every beat and burst completes does not depend on when syncs happen.
//  - a cycle at or beyond the input horizon (the earliest time an MMIO access could arrive),
//    and a cycle with a pending register access (a barrier) until the access is done.
// When every core is idle and nothing is in flight, the domain sleeps until wake().
#pragma once
#include <deque>
#include <functional>
#include <set>
#include <memory>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "platform/axi/axi_ext.h"
#include "platform/sim/bus_if.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"

namespace zvp {

class AxiWave;
class StatsRegistry;
class ClockDomain;

// A cycle-stepped core's memory-mapped master, as an AXI initiator socket (m_axi).
class TlmMasterPort final : public sc_core::sc_module, public BusMasterIf {
 public:
  tlm_utils::simple_initiator_socket<TlmMasterPort> m_axi;

  TlmMasterPort(sc_core::sc_module_name name, ClockDomain& dom, unsigned max_outstanding,
                int master_id);
  ~TlmMasterPort() override;
  // Its five AXI channels in the VCD (`<name>.arvalid` ...), when a VcdWriter records.
  void trace_channels();

  // Minimum time from the moment a burst's completion is decided to its completion, for the
  // path behind this socket (the sync horizon). Zero is always safe (and slow).
  void set_lookahead(sc_core::sc_time t) { lookahead_ = t; }

  bool can_issue() const override { return outstanding_ < max_out_; }
  void issue(BusRequest* r, uint64_t cycle) override;
  BusRequest* poll(uint64_t cycle) override;
  unsigned outstanding() const override { return outstanding_; }

  bool has_unsent() const { return !unsent_.empty(); }
  bool has_undecided() const { return undecided_ > 0; }
  void send_all();  // at the current kernel time
  // Earliest cycle in which a decided completion is due (kNever if none).
  uint64_t next_done_cycle() const;
  sc_core::sc_time lookahead() const { return lookahead_; }

  uint64_t bursts = 0, bytes = 0, errors = 0;

 private:
  struct Slot {
    tlm::tlm_generic_payload p;
    AxiExt* ext = nullptr;
    BusRequest* req = nullptr;
    bool decided = false;
    sc_core::sc_time sent;  // when the address left (timeline)
  };
  tlm::tlm_sync_enum nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_core::sc_time& d);
  void decided(Slot* s, sc_core::sc_time done_at);

  ClockDomain& dom_;
  unsigned max_out_;
  int master_;
  sc_core::sc_time lookahead_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<Slot*> free_;
  std::deque<Slot*> unsent_;
  std::vector<Slot*> done_;  // decided, sorted by done cycle (then issue order)
  unsigned outstanding_ = 0;
  unsigned undecided_ = 0;
  int tl_r_ = -2, tl_w_ = -2;  // timeline tracks (-2: not asked yet)
  std::unique_ptr<AxiWave> wave_;
};

class ClockDomain final : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(ClockDomain);
  ClockDomain(sc_core::sc_module_name name, double mhz, unsigned quantum_cycles = 256);
  ~ClockDomain() override;

  // Once the simulation has stopped: brings every domain that sleeps to the end of simulated
  // time (its cycles up to and including an edge at that instant, as a stepping domain holds
  // them), so that every counter is read at that one instant.
  static void end_of_run();

  CycleEngine& engine() { return eng_; }
  double mhz() const { return mhz_; }
  sc_core::sc_time period() const { return period_; }
  // The first cycle whose edge is at or after time t.
  uint64_t cycle_at(const sc_core::sc_time& t) const;
  sc_core::sc_time time_of(uint64_t cycle) const {
    // sc_time's period x double(cycle) rounds the product; below 2^52 it is the exact integer.
    if (cycle <= exact_cycles_) return sc_core::sc_time::from_value(period_.value() * cycle);
    return period_ * static_cast<double>(cycle);
  }

  TlmMasterPort& add_master(const std::string& name, unsigned max_outstanding, int master_id = -1);
  // An interrupt output: probe() is sampled after every cycle; a change drives `out` at the
  // time of that cycle.
  // With `regs`: the probe is a function of those registers alone, so it is sampled only after
  // a cycle in which their version() changed (the same outputs, fewer samples).
  void add_irq(std::function<bool()> probe, sc_core::sc_signal<bool>& out,
               const RegBank* regs = nullptr);
  // Whether one of its interrupt outputs drives `line`.
  bool drives(const sc_core::sc_signal<bool>& line) const {
    for (const auto& q : irqs_)
      if (q.out == &line) return true;
    return false;
  }
  // Whether it changed an interrupt output at the current kernel time (the line shows the new
  // value only after this evaluation phase). A change also renews the stable horizons.
  bool irq_changed_now() const {
    return irq_changed_ && irq_change_time_ == sc_core::sc_time_stamp();
  }
  // Per-cycle trace hook (only called when tracing).
  void add_trace_hook(std::function<void()> f) { trace_hooks_.push_back(std::move(f)); }
  // Tracing: synchronise every cycle, run the trace hooks, show the masters' AXI channels.
  void set_tracing(bool on);
  // Called after every stepped cycle while a timeline records (not only when tracing); the
  // hooks must not change the simulation.
  void add_cycle_hook(std::function<void(uint64_t cycle)> f) {
    cycle_hooks_.push_back(std::move(f));
    set_dormancy(dormancy_);
  }
  void set_quantum(unsigned q) { quantum_ = q ? q : 1; }
  // Run-ahead (on by default): after a cycle that handed nothing to the outside, the next
  // cycles step without re-deciding, up to the first one that could need a wait. Off: every
  // cycle is decided on its own (the reference the run-ahead is tested against).
  void set_run_ahead(bool on) { run_ahead_ = on; }
  // Dormancy of the cores (on by default, see Tickable): a core blocked only on a stream is not
  // ticked until it changes. Off: every core is ticked every cycle (the reference the
  // dormancy is tested against). Tracing and cycle hooks turn it off (they show each cycle's
  // stall and starve flags). The sleepers' counters are settled before every wait.
  void set_dormancy(bool on) {
    dormancy_ = on;
    eng_.set_dormancy(on && !tracing_ && cycle_hooks_.empty());
  }

  // An input from outside arrived (register write, stream beat from another domain).
  void wake() { wake_ev_.notify(sc_core::SC_ZERO_TIME); }

  // Register accesses: an access arriving at time t takes effect at cycle cycle_at(t); the
  // domain stops before that cycle until release_barrier(). Returns the cycle.
  uint64_t add_barrier(const sc_core::sc_time& t);
  void release_barrier(uint64_t cycle);
  // Whether process `proc` (sc_core::sc_get_current_process_b() of the caller of add_barrier)
  // holds a barrier: it is blocked in that access until the domain reaches the barrier's cycle.
  bool barrier_held_by(const void* proc) const {
    for (const auto& b : barrier_owners_)
      if (b.second == proc) return true;
    return false;
  }
  // Earliest time an access from outside (MMIO) could arrive: the domain never runs ahead of
  // it. Without one, the domain runs ahead freely (bounded by the quantum).
  // `stable`: the bound depends only on the kernel time and on processes other than this
  // domain's, so it cannot change while the domain steps without waiting; it is then evaluated
  // once per wait instead of once per cycle.
  void set_input_horizon(std::function<sc_core::sc_time()> f, bool stable = false) {
    add_horizon(std::move(f), stable);
  }
  // Any bound of that kind (e.g. a clock converter's: the other domain's progress).
  void add_horizon(std::function<sc_core::sc_time()> f, bool stable = false) {
    horizons_.push_back(Horizon{std::move(f), stable, sc_core::SC_ZERO_TIME, 0});
  }
  // Schedules a re-evaluation at time t (an input becomes visible then).
  void wake_at(const sc_core::sc_time& t);
  // The time up to which this domain has simulated (the kernel time while it sleeps).
  sc_core::sc_time local_time() const;
  // The cycle a register access arriving now takes effect at (before that cycle's tick).
  uint64_t current_cycle() const;
  bool sleeping() const { return sleeping_; }

  // Bursts its masters issued and have not sent yet (kept by TlmMasterPort).
  unsigned unsent_bursts() const { return unsent_bursts_; }
  void add_unsent(int n) { unsent_bursts_ += n; }

  uint64_t syncs = 0, active_cycles = 0, skipped_cycles = 0;
  uint64_t run_ahead_cycles = 0;  // of the active cycles, those stepped by the run-ahead
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  void run();
  void sync_to(uint64_t cycle);
  bool masters_busy() const;
  // False when it synchronised (a burst to send, an interrupt change, tracing).
  bool after_cycle(uint64_t c);

  double mhz_;
  sc_core::sc_time period_;
  unsigned quantum_;
  uint64_t exact_cycles_ = 0;  // time_of() is an integer product up to this cycle
  CycleEngine eng_;
  std::vector<std::unique_ptr<TlmMasterPort>> masters_;
  struct Irq {
    std::function<bool()> probe;
    sc_core::sc_signal<bool>* out;
    bool last;
    const RegBank* regs;
    uint64_t seen;  // regs->version() when last sampled
  };
  std::vector<Irq> irqs_;
  // Changes of the registers the interrupt outputs are functions of (RegBank::share_version),
  // and their count when every output was last sampled; outputs without registers (or whose
  // bank counts into another domain) are sampled after every cycle.
  uint64_t irq_reg_changes_ = 0, irq_reg_changes_seen_ = ~0ull;
  unsigned irqs_unshared_ = 0;
  std::vector<std::function<void()>> trace_hooks_;
  std::vector<std::function<void(uint64_t)>> cycle_hooks_;
  sc_core::sc_event wake_ev_, barrier_ev_;
  std::multiset<uint64_t> barriers_;
  std::vector<std::pair<uint64_t, const void*>> barrier_owners_;  // (cycle, process) of each
  struct Horizon {
    std::function<sc_core::sc_time()> fn;
    bool stable;
    sc_core::sc_time value;  // of a stable bound, at wait number `epoch` (0: none yet)
    uint64_t epoch;
  };
  sc_core::sc_time horizon_of(Horizon& h) {
    if (!h.stable) return h.fn();
    if (h.epoch != waits_) {
      h.value = h.fn();
      h.epoch = waits_;
    }
    return h.value;
  }
  std::vector<Horizon> horizons_;
  // The domain's waits and interrupt output changes so far (+1): a stable bound's epoch.
  uint64_t waits_ = 1;
  bool irq_changed_ = false;
  sc_core::sc_time irq_change_time_;
  unsigned unsent_bursts_ = 0;
  bool sleeping_ = false;
  bool tick_once_ = false;
  uint64_t last_sync_cycle_ = 0;
  bool tracing_ = false;
  bool run_ahead_ = true;
  bool dormancy_ = true;
};

}  // namespace zvp
