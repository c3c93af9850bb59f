// Zynq DDR memory controller: four AXI ports (0: CPU/ACP through L2, 1: central
// interconnect, 2: HP0+HP1, 3: HP2+HP3), each fed by one or two sources (one target socket per
// source: cpu, acp, cic, hp0, hp1, hp2, hp3), an arbiter, a fixed access latency and a bandwidth
// limit of DDR clock x 2 x bus width x efficiency (UG585 ch. 10). The arbiter decides, at the
// simulated time the DRAM data bus is free, which queued burst it serves next (round-robin
// over the ports, or by configured priority). Each port also has its own AXI bandwidth
// (port width x port clock). Time a burst waits for its turn is counted as stall time of the
// port and of the master (AxiExt::wait_time).
//
// ddr.model = device replaces the bandwidth server by the controller's queues and arbitration
// (DdrScheduler, UG585 ch. 10.4) over a DRAM device with banks, rows and JEDEC timing
// (DramDevice): efficiency and latency then follow from the access pattern. See docs/DDR.md.
// The sockets, the AT protocol and the existing statistics are the same in both models.
#pragma once
#include <array>
#include <deque>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "platform/axi/axi_ext.h"
#include "platform/mem/sparse_memory.h"
#include "platform/ps7/ddr_scheduler.h"
#include "platform/sc/fast_time.h"

namespace zvp {

class Config;
class StatsRegistry;

struct DdrParams {
  double clock_mhz = 533.333;  // DDR3-1066 on -1/-2 speed grades (UG585)
  unsigned bus_bits = 32;
  double eff_seq_read = 0.97;  // UG585 measured efficiencies, 4 HP masters, burst 16
  double eff_rand_read = 0.92;
  double eff_seq_write = 0.90;
  double eff_rand_write = 0.87;
  unsigned turnaround_cycles = 2;  // DRAM clocks lost when the bus changes direction
  unsigned latency_cycles = 40;    // fixed access latency, DRAM clocks
  double port_clock_mhz = 355.0;   // DDR_2x clock of the controller's AXI ports
  unsigned port_bits = 64;
  uint64_t size_bytes = 1ull << 30;
  bool priority_arbitration = false;
  std::array<int, 4> priority{{0, 0, 0, 0}};  // higher wins when priority_arbitration

  // ddr.model = device: controller queues and DRAM device timing (the keys below are read in
  // both models, used only by the device model).
  bool device = false;
  DdrTiming timing;
  DdrGeometry geometry;
  DdrSchedParams sched;
  unsigned pipeline_cycles = 26;  // controller + PHY path outside the DRAM timing, DRAM clocks

  void read(Config& cfg, const std::string& section);
  void read_device(Config& cfg, const std::string& section);
  double peak_bytes_per_s() const { return clock_mhz * 1e6 * 2.0 * bus_bits / 8.0; }
};

class DdrController final : public sc_core::sc_module,
                            private DdrScheduler::Listener,
                            private DdrScheduler::OccupancyWatch {
 public:
  static constexpr unsigned kPorts = 4;
  static constexpr unsigned kSources = 7;
  enum Source : unsigned { kCpu = 0, kAcp, kCic, kHp0, kHp1, kHp2, kHp3 };
  static const char* port_role(unsigned p);
  static const char* source_name(unsigned s);
  static unsigned port_of(unsigned source);

  sc_core::sc_vector<tlm_utils::simple_target_socket_tagged_optional<DdrController>> s_axi;

  SC_HAS_PROCESS(DdrController);
  DdrController(sc_core::sc_module_name name, const DdrParams& p);

  SparseMemory& memory() { return mem_; }
  const DdrParams& params() const { return p_; }
  sc_core::sc_time period() const { return period_; }
  // Lower bound of the time from a request's arrival to its response (empty controller).
  sc_core::sc_time min_latency(unsigned bytes) const;
  // Minimum time from the moment a burst's response time is decided (announced) to the
  // response itself: the sync horizon of the masters behind it.
  sc_core::sc_time decision_latency() const;
  // The device model's scheduler (nullptr with ddr.model = efficiency).
  const DdrScheduler* scheduler() const { return sched_.get(); }

  // Sources ahead of the kernel: while the caller knows that nothing else reaches the
  // controller, the requests of the sources in `srcs` (bit s for source s) are taken and served
  // at the times nb_fw() and the arbiter would take and serve them, without a process running.
  // ahead_begin() says whether that is possible now (efficiency model, no waveform or timeline,
  // nothing queued of another source, no blocking caller) and then takes the arbiter's wake-up
  // off the kernel's pending activity; ahead_end() gives it back at the time the arbiter next
  // has work.
  bool ahead_begin(unsigned srcs);
  void ahead_end();
  // When the arbiter next serves a queued request (sc_max_time() if none is queued).
  sc_core::sc_time ahead_next_serve() const;
  // The request the arbiter serves then (`at`, ahead_next_serve()'s time), served: its payload,
  // source and the (absolute) time of its response at the controller's port.
  struct Served {
    tlm::tlm_generic_payload* p;
    unsigned src;
    sc_core::sc_time done;
  };
  Served ahead_take(const sc_core::sc_time& at);
  // ahead_take() with the response sent back through the socket, its delay counted from the
  // kernel's time.
  void ahead_serve();
  // A request of `src` sent at `at` with no delay (not before the last one, and with every
  // queued request served before `at` served): true with `d` (from the kernel's time) if it was
  // served at once, as nb_fw() returns TLM_COMPLETED; else it is queued.
  bool ahead_request(unsigned src, tlm::tlm_generic_payload& p, const sc_core::sc_time& at,
                     sc_core::sc_time& d);
  // A request of `src` sent before it arrives at `arrival` (a path latency in front of the
  // controller): queued in arrival order, as nb_fw() queues it.
  void ahead_queue(unsigned src, tlm::tlm_generic_payload& p, const sc_core::sc_time& arrival);

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;
  void trace(sc_core::sc_trace_file* tf);

  struct PortStats {
    uint64_t read_bytes = 0, write_bytes = 0, read_bursts = 0, write_bursts = 0;
    uint64_t wait_cycles = 0;  // DRAM clocks requests of this port waited for the arbiter
  };
  const PortStats& port_stats(unsigned p) const { return ps_[p]; }
  uint64_t busy_cycles() const { return static_cast<uint64_t>(busy_ps_ / period_ps_); }
  uint64_t errors() const { return errors_; }

 private:
  struct Req {
    tlm::tlm_generic_payload* p;
    sc_core::sc_time arrival;
    unsigned port;
    unsigned src;
  };
  struct Waiter {
    sc_core::sc_event ev;
    sc_core::sc_time delay;
  };

  tlm::tlm_sync_enum nb_fw(int src, tlm::tlm_generic_payload& p, tlm::tlm_phase& ph,
                           sc_core::sc_time& d);
  void b_transport(int src, tlm::tlm_generic_payload& p, sc_core::sc_time& d);
  void arbitrate();
  // The port whose queue head the arbiter serves at `now` (-1: none may be served then).
  int pick(const sc_core::sc_time& now) const;
  // Serves the head of port i's queue at `at`.
  Served take(unsigned i, const sc_core::sc_time& at);
  // Queues r in arrival order; true if it is the head of its port's queue.
  bool enqueue(const Req& r);
  void wake_arbiter(const sc_core::sc_time& now);  // at the next time a burst can be served
  // Serves r at `now`; returns the delay from then to its response at this controller's port.
  sc_core::sc_time serve(const Req& r, const sc_core::sc_time& now);
  void respond(tlm::tlm_generic_payload* p, unsigned src, sc_core::sc_time delay);
  bool queues_empty() const;
  // Nothing queued, the data bus and port pt free at t: a request of pt arriving then is decided
  // at once.
  bool serves_at_once(unsigned pt, const sc_core::sc_time& t) const {
    return queues_empty() && dram_free_ <= t && port_free_[pt] <= t;
  }

  DdrParams p_;
  SparseMemory mem_;
  sc_core::sc_time period_;
  sc_core::sc_time never_;  // sc_max_time()
  double period_ps_;
  FastTime ft_;
  sc_core::sc_time pipe_time_;  // pipeline_cycles, the device model's path outside the DRAM
  double port_ps_per_byte_;
  std::array<std::deque<Req>, kPorts> q_;
  std::array<sc_core::sc_time, kPorts> port_free_{};
  std::array<uint64_t, kSources> next_addr_{};
  double dram_free_ps_ = 0;  // fractional picoseconds keep the long-run rate exact
  sc_core::sc_time dram_free_;  // ft_.ps(dram_free_ps_)
  double latency_ps_ = 0;       // latency_cycles x period
  // serve()'s last service time: the data bus's and (svc_port_) the port's for that burst size
  // and efficiency.
  uint64_t svc_bytes_ = 0;
  double svc_eff_ = 0, svc_ps_ = 0;
  sc_core::sc_time svc_port_;
  bool last_write_ = false;
  unsigned rr_ = 0;
  sc_core::sc_event wake_;
  std::unordered_map<tlm::tlm_generic_payload*, Waiter*> blocking_;

  std::array<PortStats, kPorts> ps_{};
  double busy_ps_ = 0;
  uint64_t errors_ = 0;
  uint64_t turnarounds_ = 0;
  bool busy_ = false;  // traced: a burst occupies the data bus
  bool tracing_ = false;
  sc_core::sc_event busy_off_ev_, busy_on_ev_;
  void busy_off();

  // ddr.model = device
  struct DevReq {
    tlm::tlm_generic_payload* p = nullptr;
    unsigned src = 0, port = 0;
    sc_core::sc_time arrival;
    sc_core::sc_time ready;
    uint64_t bus_bytes = 0;
  };
  static constexpr size_t kLatBins = 8192;
  // Latency distribution in DRAM clocks (one bin per clock, the tail in the last bin).
  struct LatHist {
    uint64_t n = 0;
    double sum_ps = 0, min_ps = 0, max_ps = 0;
    std::vector<uint32_t> bins;
    void add(double ps, double period_ps);
    double quantile_ps(double q, double period_ps) const;
  };
  tlm::tlm_sync_enum nb_fw_device(unsigned src, tlm::tlm_generic_payload& p, sc_core::sc_time& d);
  void sched_proc();
  void schedule_wake(int64_t next_event);  // next_event: the scheduler's next_event()
  int64_t cycle_floor(const sc_core::sc_time& t) const;
  int64_t cycle_ceil(const sc_core::sc_time& t) const;
  sc_core::sc_time cycle_time(int64_t c) const { return ft_.ps(double(c) * period_ps_); }
  void accepted(const DdrTxn& t, int64_t cycle) override;
  void scheduled(const DdrTxn& t, const DramDevice::Plan& p, int64_t cycle) override;
  void occupancy(unsigned store, unsigned bursts, int64_t cycle) override;
  // DRAM clocks of the run so far (at least up to the last planned data).
  int64_t elapsed_cycles() const;
  void dev_respond(DevReq* r, sc_core::sc_time done);
  void register_device_stats(StatsRegistry& reg, const std::string& prefix) const;

  std::unique_ptr<DdrScheduler> sched_;
  std::vector<std::unique_ptr<DevReq>> req_pool_;
  std::vector<DevReq*> req_free_;
  std::array<sc_core::sc_time, kPorts> port_rd_free_{}, port_wr_free_{};
  DevReq* inline_ = nullptr;
  bool inline_done_ = false;
  sc_core::sc_time inline_at_;
  sc_core::sc_event sched_ev_;
  int64_t wake_at_ = DdrScheduler::kNever;  // cycle of the pending sched_ev_ notification
  double period_units_ = 1;                 // DRAM clock in time-resolution units
  std::array<LatHist, kPorts * 2> lat_port_;     // port * 2 + write
  std::array<LatHist, kSources * 2> lat_src_;    // source * 2 + write
  uint64_t gauge_generation_ = 0;                // of the time series the store gauges are in
  std::array<size_t, 3> gauge_{{0, 0, 0}};
};

}  // namespace zvp
