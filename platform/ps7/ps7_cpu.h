// The application CPU as an instruction-level stub. Firmware is C++ that runs in an
// SC_THREAD and reaches the hardware only through the Hal: MMIO over M_AXI_GP0, interrupts
// from IRQ_F2P[15:0] through the GIC, cache maintenance, a cycle counter, and a compute-cost
// call that charges instruction-class counts (CPI table from [cpu]) and sends the memory
// traffic beyond the caches to the DDR controller through the L2 port.
#pragma once
#ifdef ZVP_BAREMETAL
// The ARM build of the firmware: the same Hal on the Cortex-A9 itself.
#include "firmware/hal/hal_arm.h"
#else
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "platform/axi/axi_ext.h"
#include "platform/sim/cost_model.h"

namespace zvp {

class Config;
class DdrController;
class StatsRegistry;

struct CpuParams {
  double clock_mhz = 666.667;
  CpiTable cpi;
  unsigned cache_line = 32;
  double cache_op_cycles_per_line = 6;  // DCCMVAC / DCIMVAC loop per line
  unsigned mem_outstanding = 4;         // L2 line fills in flight
  double irq_latency_cycles = 300;      // GIC to handler entry, ISR prologue
  bool stream_ahead = true;             // the cost-model line stream runs ahead (dram_traffic)
  void read(Config& cfg, const std::string& section);
};

class Ps7Cpu;

// What firmware sees. One instance per CPU; Hal::current() is the CPU whose firmware thread
// is running (the BSP-style free functions in firmware/hal use it).
class Hal {
 public:
  explicit Hal(Ps7Cpu& cpu) : cpu_(cpu) {}
  static Hal& current();

  uint32_t in32(uint64_t addr);
  void out32(uint64_t addr, uint32_t v);
  uint8_t in8(uint64_t addr);
  void out8(uint64_t addr, uint8_t v);
  uint16_t in16(uint64_t addr);
  void out16(uint64_t addr, uint16_t v);
  uint64_t in64(uint64_t addr);
  void out64(uint64_t addr, uint64_t v);

  void dcache_flush_range(uint64_t addr, uint64_t len);
  void dcache_invalidate_range(uint64_t addr, uint64_t len);
  // Waits until IRQ_F2P line `f2p` (0..15) is high; costs the interrupt entry latency.
  void wait_irq(unsigned f2p);
  // Waits until any IRQ_F2P line of `mask` (bit n = line n) is high; returns the lowest such line.
  unsigned wait_irq_any(uint16_t mask);
  // The same wait for a CPU that executes the interrupt entry itself (the instruction-set
  // simulator): nothing is charged; its first MMIO access can come `entry_cycles` after the line
  // rises at the earliest.
  unsigned wait_irq_line(uint16_t mask, double entry_cycles);
  bool irq_pending(unsigned f2p) const;
  void usleep(double us);
  void wait_cycles(double cpu_cycles);
  // Charges an instruction mix: max(compute time, time of its DRAM traffic on the L2 port).
  void compute(const InstrMix& m);
  // An instruction-set simulator's executed code: counted as compute (busy share, instructions)
  // without a wait; the simulator advances the time itself.
  void count_executed(double cpu_cycles, uint64_t instructions);
  // Global timer (XTime_GetTime): counts at half the CPU clock.
  uint64_t time_ticks() const;
  // The same count `cpu_cycles` CPU clocks after the simulation time (a CPU ahead of it).
  uint64_t time_ticks_after(double cpu_cycles) const;
  double now_s() const { return sc_core::sc_time_stamp().to_seconds(); }

  double counts_per_second() const;
  // GIC: a handler per interrupt ID (61-68, 84-91 for IRQ_F2P); handlers run in the CPU's
  // interrupt context when an enabled line is high, after the entry latency.
  bool gic_connect(unsigned id, void (*handler)(void*), void* ref);
  void gic_enable(unsigned id, bool on);
  // The interrupt system's set-up (the GIC driver's initialisation, the exception vectors) that
  // the first wait_irq would otherwise do: firmware calls it before its measured part. Here the
  // GIC model is ready from the start: nothing to do.
  void irq_init() {}
  // WFI: returns after the next interrupt handler has run.
  void wfi();
  // Names the firmware's phase from now on (rectification, CONV layer ...) until the next
  // phase_begin() or phase_end(): a slice on the timeline's "firmware phases" track.
  void phase_begin(const std::string& name);
  void phase_end();

  // The L2 cache's own line transfers on the DDR port, at the line's address (the
  // instruction-set simulator's cache model; timing only, no data moves): l2_fill returns when
  // the line has been read; l2_post hands a read or write to one of `buffers` line buffers
  // (reads and writes counted apart) `ahead` after now and returns the time it waited (zero,
  // or when every buffer was busy `ahead` and until one was free); l2_try_post posts a read
  // only if a buffer is free `ahead` (a prefetch, dropped otherwise); l2_busy says whether a
  // posted transfer of the line at `addr` is not done `ahead` after now; l2_wait returns when
  // it is done; l2_drain returns when every posted line is done.
  void l2_fill(uint64_t addr);
  sc_core::sc_time l2_post(uint64_t addr, bool write, unsigned buffers, const sc_core::sc_time& ahead);
  bool l2_try_post(uint64_t addr, unsigned buffers, const sc_core::sc_time& ahead);
  bool l2_busy(uint64_t addr, const sc_core::sc_time& ahead);
  void l2_wait(uint64_t addr);
  void l2_drain();

  // Direct DRAM access for loading inputs before the measured part (a "JTAG download").
  void load_ddr(uint64_t addr, const void* src, uint64_t len);
  void read_ddr(uint64_t addr, void* dst, uint64_t len);

 private:
  void l2_drain_one();  // waits until one posted line is done (none busy: returns)
  Ps7Cpu& cpu_;
};

class Ps7Cpu final : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<Ps7Cpu> m_axi_gp0;
  tlm_utils::simple_initiator_socket<Ps7Cpu> m_ddr;  // L2 -> DDR controller port 0
  sc_core::sc_vector<sc_core::sc_in<bool>> irq_f2p;

  using Firmware = std::function<void(Hal&)>;

  SC_HAS_PROCESS(Ps7Cpu);
  Ps7Cpu(sc_core::sc_module_name name, const CpuParams& p);

  void set_firmware(Firmware fw) { fw_ = std::move(fw); }
  // Earliest time the CPU (firmware or interrupt handler) can act on the PL: issue an MMIO
  // access (which reaches a slave later still, after the GP path's latency) or end the run. The
  // clock domains' input horizon: a domain that never steps past it holds, at the end of the run,
  // exactly the state of the instant the firmware returned.
  sc_core::sc_time mmio_horizon() const { return mmio_horizon(0, false); }
  // The same bound as seen by the one process that drives the IRQ_F2P lines `own` (bit n = line
  // n) and asks again after changing any of them: while the firmware waits for interrupt lines
  // that are all low and all among `own`, nothing wakes it before that process raises one.
  // `main_held`: the firmware thread is blocked in a register access that the asker holds until
  // it reaches the access's cycle (a barrier) and asks again then; until then the firmware does
  // nothing else. Either way interrupt handlers still bound it.
  sc_core::sc_time mmio_horizon(uint16_t own, bool main_held) const;
  // The firmware thread (nullptr before it starts), as sc_core::sc_get_current_process_b() names it.
  const void* main_process() const { return main_proc_; }
  // Called once the firmware returns (default: sc_stop()).
  void set_on_exit(std::function<void()> f) { on_exit_ = std::move(f); }
  const CpuParams& params() const { return p_; }
  sc_core::sc_time period() const { return period_; }
  // The CPU whose firmware was started (nullptr if none), for the end-of-run report.
  static const Ps7Cpu* firmware_cpu();
  bool firmware_started() const { return started_; }
  bool firmware_returned() const { return returned_; }
  // What the firmware waits for now: an interrupt line, WFI, or the register it polls.
  std::string waiting_for() const;
  Hal& hal() { return hal_; }
  // The DDR controller behind m_ddr: with it, the cost-model line stream runs ahead of the
  // kernel while nothing else can happen (see dram_traffic).
  void set_ddr(DdrController* ddr) { ddr_ = ddr; }
  // Backdoor to DRAM contents for loading inputs (no bus time).
  void set_backdoor(std::function<void(uint64_t, uint8_t*, uint64_t, bool)> f) {
    backdoor_ = std::move(f);
  }

  struct Stats {
    uint64_t mmio_reads = 0, mmio_writes = 0, mmio_errors = 0;
    uint64_t compute_cycles = 0, instructions = 0;
    uint64_t dram_read_bytes = 0, dram_write_bytes = 0;
    uint64_t irq_waits = 0, cache_lines = 0, irqs_handled = 0;
  } st;
  uint64_t lines_ahead = 0;  // stream lines issued ahead of the kernel (not a report metric)
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  friend class Hal;
  void run();
  void mmio(uint64_t addr, void* data, unsigned len, bool write);
  // A slice from t0 to now on the timeline's CPU track `track` (when a timeline records).
  void tl_slice(const std::string& track, const std::string& what, const sc_core::sc_time& t0,
                const std::string& args = "");
  std::string phase_;
  sc_core::sc_time phase_t0_;
  void dram_traffic(uint64_t rd, uint64_t wr);  // returns when the lines are transferred
  tlm::tlm_sync_enum ddr_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_core::sc_time& d);
  void irq_monitor();
  void irq_dispatch();
  struct Handler {
    void (*fn)(void*) = nullptr;
    void* ref = nullptr;
    bool enabled = false;
    bool served_high = false;  // served while the line stayed high: wait for it to drop
  };
  std::array<Handler, 16> handlers_{};
  sc_core::sc_event wfi_ev_;
  enum class Activity { Off, Running, TimedWait, IrqWait };
  Activity main_ = Activity::Off;
  sc_core::sc_time main_until_;
  double irq_wait_entry_cycles_ = -1;  // >= 0: wait_irq_line's entry instead of irq_latency_cycles
  uint16_t irq_wait_mask_ = 0;         // the lines the main thread waits for (0: WFI, or none)
  const void* main_proc_ = nullptr;
  bool in_handler_ = false;
  // A handler taken but not yet entered (the interrupt latency): it starts at handler_due_.
  bool handler_pending_ = false;
  sc_core::sc_time handler_due_;
  void timed_wait(const sc_core::sc_time& d);  // main thread sleeps d, known in advance

  bool started_ = false, returned_ = false;
  std::string wait_what_;                 // set while blocked on an interrupt
  // Polling: the registers read since the last MMIO write (a few, with their last values) and
  // how many reads that were.
  std::vector<std::pair<uint64_t, uint32_t>> polled_;
  uint64_t reads_since_write_ = 0;
  CpuParams p_;
  sc_core::sc_time period_;
  Hal hal_;
  Firmware fw_;
  std::function<void()> on_exit_;
  std::function<void(uint64_t, uint8_t*, uint64_t, bool)> backdoor_;
  sc_core::sc_event irq_ev_, ddr_ev_;
  std::vector<std::pair<sc_core::sc_time, int>> ddr_done_;
  std::vector<std::unique_ptr<tlm::tlm_generic_payload>> line_pool_;
  // The cost-model line stream in progress (dram_traffic): lines still to issue, lines in
  // flight, the earliest time of the next issue (one per CPU cycle). Its thread sleeps on
  // stream_ev_, notified for the time it next has something to do.
  struct Stream {
    bool active = false, ahead = false;  // ahead: in stream_ahead()
    uint64_t left = 0;
    unsigned in_flight = 0;
    sc_core::sc_time next_issue;
  } stream_;
  sc_core::sc_event stream_ev_;
  // When the stream next issues a line or finishes, as far as the responses so far tell
  // (false: a response must come first).
  bool stream_wake(sc_core::sc_time& at) const;
  // The stream's step at time `at` (its thread awake then): the lines completed by then are
  // free, and a line is issued if one may be; true when the stream is done. With `ahead` the
  // step is simulated ahead of the kernel (DdrController::ahead_request).
  struct StreamLines {
    std::vector<bool> busy;
    uint64_t rd = 0, wr = 0;  // lines still to issue
  };
  bool stream_step(StreamLines& l, const sc_core::sc_time& at, bool ahead);
  // Runs the stream's steps and the controller's decisions ahead of the kernel up to the next
  // activity of any other process; true when the stream is done (the thread then waited until
  // its end).
  bool stream_ahead(StreamLines& l);
  DdrController* ddr_ = nullptr;
  std::vector<uint8_t> line_buf_;
  // Lines of the ISS's cache model (Hal::l2_fill, l2_post): the fill and the posted buffers,
  // each with the time its transfer is done (known once the response came).
  struct PostedLine {
    std::unique_ptr<tlm::tlm_generic_payload> p;
    bool busy = false, done_known = false, write = false;
    uint64_t addr = 0;  // the line's address (p's)
    sc_core::sc_time done;
  };
  // A line buffer free `at` for a transfer in the direction of `write` (fewer than `buffers`
  // of that direction busy), nullptr if there is none.
  PostedLine* free_line(bool write, unsigned buffers, const sc_core::sc_time& at, uint64_t addr);
  void start_line(PostedLine& l, uint64_t addr, bool write, sc_core::sc_time d);
  std::vector<PostedLine> l2_lines_;
  std::unique_ptr<tlm::tlm_generic_payload> l2_fill_;
  // A timing-only line transfer on the L2 port (cost-model streams and the ISS's lines).
  tlm::tlm_generic_payload* line_payload(bool write, uint64_t addr);
  // Cost-model traffic streams through this region (timing only: no data is moved).
  static constexpr uint64_t kStreamBase = 0x30000000, kStreamSpan = 64ull << 20;
  uint64_t stream_addr_ = kStreamBase;
};

}  // namespace zvp

#endif  // ZVP_BAREMETAL
