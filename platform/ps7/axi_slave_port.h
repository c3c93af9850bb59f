// A PS slave port for PL masters: S_AXI_HP0..3 (through the AFI to a DDR controller port) and
// S_AXI_ACP (through the SCU to L2 and DDR port 0). It checks the AXI3/AXI4 legality of every
// burst, limits the outstanding reads and writes (acceptance), holds read and write data FIFOs
// of limited depth and moves data on the PL side at one beat per port clock (UG585 ch. 5).
// Bursts that break the rules get an error response and a report, and touch no memory.
#pragma once
#include <deque>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "platform/axi/axi_ext.h"
#include "platform/sc/fast_time.h"

namespace zvp {

class AxiWave;
class Config;
class DdrController;
class StatsRegistry;

struct SlavePortParams {
  unsigned data_bits = 64;
  double clock_mhz = 150.0;      // the PL clock of the port's interface (saxihpN_aclk)
  unsigned max_beats = 16;       // AXI3
  unsigned rd_accept = 8;        // outstanding reads accepted
  unsigned wr_accept = 8;        // outstanding writes accepted
  unsigned rd_fifo_beats = 128;  // read data FIFO, beats of data_bits
  unsigned wr_fifo_beats = 128;
  unsigned latency_cycles = 8;       // request path to the DDR controller, port clocks
  unsigned resp_latency_cycles = 4;  // response path back to the PL, port clocks
  uint64_t base = 0x00080000;        // address window the port forwards (else DECERR)
  uint64_t size = 0x3FF80000;
  uint64_t size_max = 0;             // the window with the largest DRAM (before ddr.size_mb clips it)

  void read(Config& cfg, const std::string& section);
};

class AxiSlavePort final : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket_optional<AxiSlavePort> s_axi;  // from the PL master
  tlm_utils::simple_initiator_socket<AxiSlavePort> m_ddr;   // to the DDR controller port

  SC_HAS_PROCESS(AxiSlavePort);
  AxiSlavePort(sc_core::sc_module_name name, const SlavePortParams& p);
  ~AxiSlavePort() override;

  const SlavePortParams& params() const { return p_; }
  sc_core::sc_time period() const { return period_; }
  // Lower bound of request-to-response time through this port, given the controller's own.
  sc_core::sc_time min_latency(sc_core::sc_time ddr_min) const {
    return period_ * double(p_.latency_cycles + p_.resp_latency_cycles + 1) + ddr_min;
  }

  struct Stats {
    uint64_t read_bytes = 0, write_bytes = 0, read_bursts = 0, write_bursts = 0;
    uint64_t stall_cycles = 0;  // port clocks bursts waited for acceptance or FIFO space
    uint64_t latency_cycles_sum = 0;  // request to response, port clocks
    uint64_t latency_min = 0, latency_max = 0;
    uint64_t errors = 0;
  };
  const Stats& stats() const { return st_; }
  // Request-to-response latency quantile q (0..1) in port clocks (one bin per clock).
  double latency_quantile(double q) const;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;
  void trace(sc_core::sc_trace_file* tf);

  // The DDR controller behind m_ddr and this port's source there (ZynqPs sets them): a master
  // alone on this port may then run ahead of the kernel through it (TrafficGen).
  void set_ddr(DdrController* ddr, unsigned src) {
    ddr_ = ddr;
    ddr_src_ = src;
  }
  DdrController* ddr() const { return ddr_; }
  unsigned ddr_source() const { return ddr_src_; }
  // Ahead of the kernel (the caller knows that nothing else reaches this port or the controller
  // before the times it passes): possible while no waveform records the port, no blocking
  // caller waits, no burst waits for acceptance and the request path has a latency (a request
  // reaches the controller after it was sent).
  bool ahead_ok() const;
  // Whether a burst of `beats` sent at `at` would be accepted at once in either direction.
  bool ahead_accepts(const sc_core::sc_time& at, unsigned beats);
  // nb_fw() of a burst sent at `at` with no delay, the kernel's time taken as `at`: accepted and
  // queued at the controller (DdrController::ahead_queue), or answered at once with an error
  // (true, `up` the absolute time of the response).
  bool ahead_request(tlm::tlm_generic_payload& p, const sc_core::sc_time& at, sc_core::sc_time& up);
  // The controller's response to p at the absolute time `ddr_done`, decided at `at`: returns the
  // absolute time of the response toward the PL.
  sc_core::sc_time ahead_done(tlm::tlm_generic_payload& p, const sc_core::sc_time& ddr_done,
                              const sc_core::sc_time& at) {
    return on_ddr_done(p, ddr_done, at);
  }

 private:
  static constexpr size_t kLatBins = 4096;  // port clocks; the tail in the last bin
  std::vector<uint32_t> lat_hist_;
  uint64_t lat_n_ = 0;

  struct Pending {
    tlm::tlm_generic_payload* p;
    sc_core::sc_time arrival;
  };
  struct Waiter {
    sc_core::sc_event ev;
    sc_core::sc_time delay;
  };
  struct Release {
    sc_core::sc_time at;
    bool write;
    unsigned beats;
  };
  tlm::tlm_sync_enum nb_fw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_core::sc_time& d);
  void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& d);
  tlm::tlm_sync_enum nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_core::sc_time& d);
  bool fits(bool write, unsigned beats) const;
  // A burst arriving at `now` (>= ts, the time it is taken at): true with `up` (absolute) if it
  // was answered at once.
  bool request(tlm::tlm_generic_payload& p, const sc_core::sc_time& now, const sc_core::sc_time& ts,
               sc_core::sc_time& up);
  // Sends an accepted burst downstream at ts; returns true with `up` (absolute) if it completed
  // at once. With ahead_ the controller queues it without a process (ahead_request).
  bool forward(tlm::tlm_generic_payload& p, unsigned beats, sc_core::sc_time arrival, const sc_core::sc_time& ts,
               sc_core::sc_time& up);
  // Turns the controller's response at `ddr_done` (absolute), taken at `now`, into this port's
  // response time toward the PL (absolute).
  sc_core::sc_time on_ddr_done(tlm::tlm_generic_payload& p, const sc_core::sc_time& ddr_done,
                               const sc_core::sc_time& now);
  void respond(tlm::tlm_generic_payload& p, sc_core::sc_time delay);
  void release_proc();
  void apply_releases(sc_core::sc_time now);
  bool release_wake_needed() const;
  void schedule_release(sc_core::sc_time at, bool write, unsigned beats);

  SlavePortParams p_;
  DdrController* ddr_ = nullptr;
  unsigned ddr_src_ = 0;
  bool ahead_ = false;  // in ahead_request()
  sc_core::sc_time period_;
  sc_core::sc_time req_lat_, resp_lat_;  // latency_cycles, resp_latency_cycles x period_
  // period_ x beats, kept for the last burst length.
  const sc_core::sc_time& beats_time(unsigned beats) {
    if (beats != bt_beats_) {
      bt_beats_ = beats;
      bt_ = period_ * double(beats);
    }
    return bt_;
  }
  unsigned bt_beats_ = 0;
  sc_core::sc_time bt_;
  FastTime ft_;
  unsigned rd_out_ = 0, wr_out_ = 0, rd_fifo_used_ = 0, wr_fifo_used_ = 0;
  sc_core::sc_time rd_chan_free_, wr_chan_free_;
  std::deque<Pending> pend_rd_, pend_wr_;
  std::vector<std::pair<tlm::tlm_generic_payload*, sc_core::sc_time>> issued_at_;  // in flight
  std::vector<std::pair<tlm::tlm_generic_payload*, sc_core::sc_time>>::iterator find_issued(
      tlm::tlm_generic_payload* p);
  void set_issued(tlm::tlm_generic_payload* p, sc_core::sc_time at);
  std::unordered_map<tlm::tlm_generic_payload*, Waiter*> blocking_;
  std::vector<Release> releases_;  // min-heap by time
  sc_core::sc_event release_ev_;
  bool tracing_ = false;  // the outstanding counts are in a waveform: keep them current
  Stats st_;
  int tl_track_ = -2, tl_track_w_ = -2;  // timeline tracks of reads / writes (-2: not asked yet)
  std::unique_ptr<AxiWave> wave_;        // the port's AXI channels in the VCD
  // Applies f to the port's waveform and to that of the burst's master (VCD only).
  template <typename F>
  void waves(tlm::tlm_generic_payload& p, F f);
};

}  // namespace zvp
