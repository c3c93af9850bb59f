#include "ps7_cpu.h"

#include "platform/sim/timeline.h"
#include "platform/ps7/ddr_controller.h"
#include "platform/sc/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

namespace {
Hal* g_current = nullptr;  // the CPU whose firmware thread runs (one CPU runs firmware)
const Ps7Cpu* g_fw_cpu = nullptr;
}

const Ps7Cpu* Ps7Cpu::firmware_cpu() { return g_fw_cpu; }

std::string Ps7Cpu::waiting_for() const {
  if (!wait_what_.empty()) return wait_what_;
  if (reads_since_write_ < 2) return "";
  std::string regs;
  for (const auto& r : polled_) {
    char b[64];
    std::snprintf(b, sizeof b, "0x%08llX (last read 0x%08X)", static_cast<unsigned long long>(r.first),
                  r.second);
    regs += (regs.empty() ? "" : ", ") + std::string(b);
  }
  return "register " + regs + ", polled " + std::to_string(reads_since_write_) +
         " times since the last write";
}

void CpuParams::read(Config& c, const std::string& s) {
  clock_mhz = c.get_double(s + ".clock_mhz", clock_mhz, 50, 3000, "CPU clock");
  cpi.alu = c.get_double(s + ".cpi_alu", cpi.alu, 0.1, 100, "cycles per integer ALU instruction");
  cpi.mul = c.get_double(s + ".cpi_mul", cpi.mul, 0.1, 100, "cycles per integer multiply");
  cpi.div = c.get_double(s + ".cpi_div", cpi.div, 0.1, 200, "cycles per integer divide");
  cpi.load = c.get_double(s + ".cpi_load", cpi.load, 0.1, 100, "cycles per L1-hit load");
  cpi.store = c.get_double(s + ".cpi_store", cpi.store, 0.1, 100, "cycles per store");
  cpi.branch = c.get_double(s + ".cpi_branch", cpi.branch, 0.1, 100, "cycles per branch");
  cpi.vfp = c.get_double(s + ".cpi_vfp", cpi.vfp, 0.1, 100, "cycles per VFP add/mul/mac");
  cpi.vfp_div = c.get_double(s + ".cpi_vfp_div", cpi.vfp_div, 0.1, 200, "cycles per VFP div/sqrt");
  cpi.neon = c.get_double(s + ".cpi_neon", cpi.neon, 0.1, 100, "cycles per NEON instruction");
  cpi.dual_issue = c.get_string(s + ".issue", cpi.dual_issue ? "dual" : "single",
                                {"dual", "single"},
                                "issue model: dual (two instructions per cycle under the A9 "
                                "pairing rules, result latencies) or single (one per cycle)") == "dual";
  A9Timing& t = cpi.a9;
  auto lat = [&](const char* key, double& v, const char* what) {
    v = c.get_double(s + "." + key, v, 0, 100, what);
  };
  lat("lat_alu", t.lat_alu, "integer ALU result latency (cycles)");
  lat("lat_mul", t.lat_mul, "integer multiply result latency");
  lat("lat_load", t.lat_load, "L1-hit load-to-use latency");
  lat("lat_vfp_move", t.lat_vfp_move, "core<->VFP register move latency");
  lat("lat_vfp_add", t.lat_vfp_add, "VFP add/sub/convert latency");
  lat("lat_vfp_cmp", t.lat_vfp_cmp, "VFP compare latency");
  lat("lat_vfp_mul", t.lat_vfp_mul, "VFP multiply latency");
  lat("lat_vfp_mac", t.lat_vfp_mac, "VFP multiply-accumulate latency");
  lat("lat_vfp_div", t.lat_vfp_div, "VFP divide latency");
  lat("lat_neon", t.lat_neon, "NEON integer operation latency");
  lat("lat_neon_mul", t.lat_neon_mul, "NEON multiply(-accumulate) latency");
  lat("vfp_div_occupancy", t.vfp_div_occupancy, "cycles the VFP divider stays busy");
  lat("mispredict_penalty", t.mispredict_penalty, "cycles lost per mispredicted branch");
  t.ooo_window = static_cast<unsigned>(c.get_int(
      s + ".ooo_window", t.ooo_window, 0, 64,
      "instructions that may issue ahead of an older one waiting for its operands (0: in order)"));
  cache_op_cycles_per_line = c.get_double(s + ".cache_op_cycles_per_line", cache_op_cycles_per_line,
                                          0, 1000, "cost of a cache clean/invalidate per line");
  mem_outstanding = static_cast<unsigned>(c.get_int(s + ".mem_outstanding", mem_outstanding, 1, 32,
                                                    "L2 line fills in flight"));
  irq_latency_cycles = c.get_double(s + ".irq_latency_cycles", irq_latency_cycles, 0, 100000,
                                    "interrupt entry latency in CPU cycles");
  stream_ahead = c.get_bool(s + ".stream_ahead", stream_ahead,
                            "the cost-model DRAM line stream is simulated ahead of the kernel while no "
                            "other process can act (same timing; off: line by line)");
}

Hal& Hal::current() {
  if (!g_current) throw std::logic_error("Hal::current(): no firmware thread is running");
  return *g_current;
}

uint32_t Hal::in32(uint64_t a) {
  uint32_t v = 0;
  cpu_.mmio(a, &v, 4, false);
  return v;
}
void Hal::out32(uint64_t a, uint32_t v) { cpu_.mmio(a, &v, 4, true); }
uint8_t Hal::in8(uint64_t a) {
  uint8_t v = 0;
  cpu_.mmio(a, &v, 1, false);
  return v;
}
void Hal::out8(uint64_t a, uint8_t v) { cpu_.mmio(a, &v, 1, true); }
uint16_t Hal::in16(uint64_t a) {
  uint16_t v = 0;
  cpu_.mmio(a, &v, 2, false);
  return v;
}
void Hal::out16(uint64_t a, uint16_t v) { cpu_.mmio(a, &v, 2, true); }
uint64_t Hal::in64(uint64_t a) {
  uint64_t lo = in32(a), hi = in32(a + 4);
  return lo | (hi << 32);
}
void Hal::out64(uint64_t a, uint64_t v) {
  out32(a, static_cast<uint32_t>(v));
  out32(a + 4, static_cast<uint32_t>(v >> 32));
}

void Hal::dcache_flush_range(uint64_t addr, uint64_t len) {
  const uint64_t line = cpu_.p_.cache_line;
  uint64_t lines = len ? ((addr + len + line - 1) / line - addr / line) : 0;
  cpu_.st.cache_lines += lines;
  wait_cycles(lines * cpu_.p_.cache_op_cycles_per_line);
}
void Hal::dcache_invalidate_range(uint64_t addr, uint64_t len) { dcache_flush_range(addr, len); }

bool Hal::irq_pending(unsigned f2p) const {
  return f2p < cpu_.irq_f2p.size() && cpu_.irq_f2p[f2p].read();
}

void Hal::wait_irq(unsigned f2p) {
  if (f2p >= cpu_.irq_f2p.size()) throw std::out_of_range("IRQ_F2P line out of range");
  ++cpu_.st.irq_waits;
  // Waiting for the line: no MMIO can come before the line rises plus the entry latency.
  cpu_.main_ = Ps7Cpu::Activity::IrqWait;
  cpu_.irq_wait_mask_ = static_cast<uint16_t>(1u << f2p);
  cpu_.wait_what_ = "interrupt IRQ_F2P[" + std::to_string(f2p) + "]";
  const sc_time w0 = sc_core::sc_time_stamp();
  while (!cpu_.irq_f2p[f2p].read()) sc_core::wait(cpu_.irq_ev_);
  if (Timeline::active()) cpu_.tl_slice("firmware", "wait " + cpu_.wait_what_, w0);
  cpu_.wait_what_.clear();
  cpu_.main_ = Ps7Cpu::Activity::Running;
  cpu_.irq_wait_mask_ = 0;
  wait_cycles(cpu_.p_.irq_latency_cycles);
}

unsigned Hal::wait_irq_any(uint16_t mask) {
  const unsigned f = wait_irq_line(mask, -1);
  wait_cycles(cpu_.p_.irq_latency_cycles);
  return f;
}

unsigned Hal::wait_irq_line(uint16_t mask, double entry_cycles) {
  if (mask == 0) throw std::invalid_argument("wait_irq_any: empty mask");
  ++cpu_.st.irq_waits;
  auto high = [&]() -> int {
    for (unsigned f = 0; f < cpu_.irq_f2p.size(); ++f)
      if ((mask >> f) & 1u && cpu_.irq_f2p[f].read()) return static_cast<int>(f);
    return -1;
  };
  std::string lines;
  for (unsigned f = 0; f < 16; ++f)
    if ((mask >> f) & 1u) lines += (lines.empty() ? "" : " or ") + std::string("IRQ_F2P[") + std::to_string(f) + "]";
  cpu_.main_ = Ps7Cpu::Activity::IrqWait;
  cpu_.irq_wait_entry_cycles_ = entry_cycles;
  cpu_.irq_wait_mask_ = mask;
  cpu_.wait_what_ = "interrupt " + lines;
  int f;
  const sc_time w0 = sc_core::sc_time_stamp();
  while ((f = high()) < 0) sc_core::wait(cpu_.irq_ev_);
  if (Timeline::active()) cpu_.tl_slice("firmware", "wait " + cpu_.wait_what_, w0);
  cpu_.wait_what_.clear();
  cpu_.main_ = Ps7Cpu::Activity::Running;
  cpu_.irq_wait_entry_cycles_ = -1;
  cpu_.irq_wait_mask_ = 0;
  return static_cast<unsigned>(f);
}

double Hal::counts_per_second() const { return cpu_.p_.clock_mhz * 1e6 / 2.0; }

static int f2p_of_gic(unsigned id) {
  if (id >= 61 && id <= 68) return static_cast<int>(id - 61);
  if (id >= 84 && id <= 91) return static_cast<int>(id - 84 + 8);
  return -1;
}

bool Hal::gic_connect(unsigned id, void (*h)(void*), void* ref) {
  int f = f2p_of_gic(id);
  if (f < 0) return false;
  cpu_.handlers_[f].fn = h;
  cpu_.handlers_[f].ref = ref;
  return true;
}

void Hal::gic_enable(unsigned id, bool on) {
  int f = f2p_of_gic(id);
  if (f < 0) return;
  cpu_.handlers_[f].enabled = on;
  cpu_.irq_ev_.notify(SC_ZERO_TIME);
}

void Hal::wfi() {
  cpu_.main_ = Ps7Cpu::Activity::IrqWait;
  cpu_.wait_what_ = "an interrupt handler to run (WFI)";
  sc_core::wait(cpu_.wfi_ev_);
  cpu_.wait_what_.clear();
  cpu_.main_ = Ps7Cpu::Activity::Running;
}

void Hal::usleep(double us) {
  if (us > 0) cpu_.timed_wait(sc_time(us, sc_core::SC_US));
}

void Hal::wait_cycles(double n) {
  if (n > 0) cpu_.timed_wait(cpu_.period_ * n);
}

void Hal::count_executed(double cpu_cycles, uint64_t instructions) {
  cpu_.st.compute_cycles += static_cast<uint64_t>(std::llround(cpu_cycles));
  cpu_.st.instructions += instructions;
}

void Hal::compute(const InstrMix& m) {
  const double cycles = cpu_.p_.cpi.cycles(m);
  cpu_.st.compute_cycles += static_cast<uint64_t>(std::llround(cycles));
  cpu_.st.instructions += m.instructions();
  const sc_time t0 = sc_core::sc_time_stamp();
  const sc_time t_compute = cpu_.period_ * cycles;
  // No MMIO before the computation ends: the clock domains may run ahead until then.
  cpu_.main_ = Ps7Cpu::Activity::TimedWait;
  cpu_.main_until_ = t0 + t_compute;
  cpu_.dram_traffic(m.dram_read_bytes, m.dram_write_bytes);
  const sc_time spent = sc_core::sc_time_stamp() - t0;
  if (t_compute > spent) sc_core::wait(t_compute - spent);
  cpu_.main_ = Ps7Cpu::Activity::Running;
  if (Timeline::active()) {
    char b[96];
    std::snprintf(b, sizeof b, "{\"cycles\":%.0f,\"instructions\":%llu}", cycles,
                  static_cast<unsigned long long>(m.instructions()));
    cpu_.tl_slice("firmware", cpu_.phase_.empty() ? "compute" : "compute: " + cpu_.phase_, t0, b);
  }
}

void Hal::phase_begin(const std::string& name) {
  phase_end();
  cpu_.phase_ = name;
  cpu_.phase_t0_ = sc_core::sc_time_stamp();
}

void Hal::phase_end() {
  if (cpu_.phase_.empty()) return;
  cpu_.tl_slice("firmware phases", cpu_.phase_, cpu_.phase_t0_);
  cpu_.phase_.clear();
}

uint64_t Hal::time_ticks() const {
  return static_cast<uint64_t>(sc_core::sc_time_stamp() / (cpu_.period_ * 2.0));
}
uint64_t Hal::time_ticks_after(double cpu_cycles) const {
  return static_cast<uint64_t>((sc_core::sc_time_stamp() + cpu_.period_ * cpu_cycles) / (cpu_.period_ * 2.0));
}

void Hal::load_ddr(uint64_t addr, const void* src, uint64_t len) {
  if (!cpu_.backdoor_) throw std::logic_error("Hal::load_ddr: no DRAM backdoor");
  cpu_.backdoor_(addr, const_cast<uint8_t*>(static_cast<const uint8_t*>(src)), len, true);
}
void Hal::read_ddr(uint64_t addr, void* dst, uint64_t len) {
  if (!cpu_.backdoor_) throw std::logic_error("Hal::read_ddr: no DRAM backdoor");
  cpu_.backdoor_(addr, static_cast<uint8_t*>(dst), len, false);
}

Ps7Cpu::Ps7Cpu(sc_core::sc_module_name name, const CpuParams& p)
    : sc_module(name), m_axi_gp0("m_axi_gp0"), m_ddr("m_ddr"), irq_f2p("irq_f2p", 16), p_(p),
      period_(1e6 / p.clock_mhz, sc_core::SC_PS), hal_(*this) {
  m_ddr.register_nb_transport_bw(this, &Ps7Cpu::ddr_bw);
  SC_THREAD(run);
  // Room for an instruction-set simulator running in the firmware thread (cpu.mode = iss).
  set_stack_size(8u << 20);
  SC_THREAD(irq_dispatch);
  SC_METHOD(irq_monitor);
  for (auto& i : irq_f2p) sensitive << i;
  dont_initialize();
}

void Ps7Cpu::irq_monitor() { irq_ev_.notify(SC_ZERO_TIME); }

void Ps7Cpu::timed_wait(const sc_time& d) {
  if (in_handler_) {  // an interrupt handler's wait says nothing about the main thread
    sc_core::wait(d);
    return;
  }
  main_ = Activity::TimedWait;
  main_until_ = sc_core::sc_time_stamp() + d;
  sc_core::wait(d);
  main_ = Activity::Running;
}

sc_time Ps7Cpu::mmio_horizon(uint16_t own, bool main_held) const {
  const sc_time now = sc_core::sc_time_stamp();
  const sc_time irq_entry = period_ * p_.irq_latency_cycles;
  static const sc_time kSecond(1, sc_core::SC_SEC);  // the resolution is fixed by now
  const sc_time far = now + kSecond;
  sc_time h = far;
  // The run ends now: nothing steps past this instant.
  if (returned_) return now;
  if (!main_held) switch (main_) {
    case Activity::Off: break;
    case Activity::Running: h = now; break;
    case Activity::TimedWait: h = std::max(now, main_until_); break;
    case Activity::IrqWait: {
      // Only the asker's lines, all low: the wait ends after the asker raises one (it asks
      // again then), at the earliest.
      bool only_own_low = irq_wait_mask_ != 0 && (irq_wait_mask_ & ~own) == 0;
      for (unsigned f = 0; only_own_low && f < irq_f2p.size(); ++f)
        if ((irq_wait_mask_ >> f) & 1u) only_own_low = !irq_f2p[f].read();
      if (!only_own_low)
        h = now + (irq_wait_entry_cycles_ >= 0 ? period_ * irq_wait_entry_cycles_ : irq_entry);
      break;
    }
  }
  if (in_handler_) h = now;
  // A handler already taken enters at a fixed instant, not "now + latency" as time passes.
  else if (handler_pending_) h = std::min(h, std::max(now, handler_due_));
  else
    for (const auto& x : handlers_)
      if (x.enabled && x.fn) {
        h = std::min(h, now + irq_entry);
        break;
      }
  return h;
}

void Ps7Cpu::irq_dispatch() {
  while (true) {
    bool ran = false;
    for (unsigned f = 0; f < 16; ++f) {
      Handler& h = handlers_[f];
      const bool high = irq_f2p[f].read();
      if (!high) h.served_high = false;
      if (!h.enabled || !h.fn || !high || h.served_high) continue;
      handler_pending_ = true;
      handler_due_ = sc_core::sc_time_stamp() + period_ * p_.irq_latency_cycles;
      sc_core::wait(period_ * p_.irq_latency_cycles);
      handler_pending_ = false;
      Hal* saved = g_current;
      g_current = &hal_;
      in_handler_ = true;
      const sc_time h0 = sc_core::sc_time_stamp();
      h.fn(h.ref);
      in_handler_ = false;
      if (Timeline::active()) tl_slice("interrupt handlers", "IRQ_F2P[" + std::to_string(f) + "] handler", h0);
      g_current = saved;
      ++st.irqs_handled;
      h.served_high = irq_f2p[f].read();
      ran = true;
    }
    if (ran) {
      wfi_ev_.notify(SC_ZERO_TIME);
      continue;
    }
    sc_core::wait(irq_ev_);
  }
}

void Ps7Cpu::run() {
  if (!fw_) return;  // no firmware: the CPU stays in reset
  g_current = &hal_;
  g_fw_cpu = this;
  started_ = true;
  main_proc_ = sc_core::sc_get_current_process_b();
  main_ = Activity::Running;
  fw_(hal_);
  hal_.phase_end();
  returned_ = true;
  main_ = Activity::Off;
  g_current = nullptr;
  // The end of the run is this instant: every clock domain steps its cycles up to it (those
  // whose edge is now, in whatever delta order they are woken) and none past it, so that every
  // counter is read at one instant however the domains were synchronised on the way.
  for (int d = 0; d < 10000 && sc_core::sc_pending_activity_at_current_time(); ++d)
    sc_core::wait(SC_ZERO_TIME);
  if (on_exit_) on_exit_();
  else sc_core::sc_stop();
}

void Ps7Cpu::tl_slice(const std::string& track, const std::string& what, const sc_time& t0,
                      const std::string& args) {
  Timeline* tl = Timeline::active();
  if (!tl) return;
  const double a = t0.to_seconds() * 1e6, b = sc_core::sc_time_stamp().to_seconds() * 1e6;
  tl->slice(tl->track("CPU", track), what, a, b - a, args);
}

void Ps7Cpu::mmio(uint64_t addr, void* data, unsigned len, bool write) {
  tlm::tlm_generic_payload p;
  p.set_address(addr);
  p.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
  p.set_data_ptr(static_cast<unsigned char*>(data));
  p.set_data_length(len);
  p.set_streaming_width(len);
  p.set_byte_enable_ptr(nullptr);
  p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  sc_time d = SC_ZERO_TIME;
  const sc_time t0 = sc_core::sc_time_stamp();
  m_axi_gp0->b_transport(p, d);
  if (d > SC_ZERO_TIME) timed_wait(d);  // the response's way back: known in advance
  ++(write ? st.mmio_writes : st.mmio_reads);
  if (Timeline::active()) {
    char b[64];
    uint32_t v = 0;
    std::memcpy(&v, data, std::min<unsigned>(len, 4));
    std::snprintf(b, sizeof b, "{\"addr\":\"0x%08llx\",\"data\":\"0x%08x\"}",
                  static_cast<unsigned long long>(addr), v);
    tl_slice("MMIO (M_AXI_GP0)", write ? "write" : "read", t0, b);
  }
  if (!in_handler_) {
    if (write) {
      polled_.clear();
      reads_since_write_ = 0;
    } else {
      uint32_t v = 0;
      std::memcpy(&v, data, std::min<unsigned>(len, 4));
      ++reads_since_write_;
      auto it = std::find_if(polled_.begin(), polled_.end(),
                             [addr](const std::pair<uint64_t, uint32_t>& r) { return r.first == addr; });
      if (it != polled_.end()) it->second = v;
      else if (polled_.size() < 4) polled_.emplace_back(addr, v);
    }
  }
  if (p.get_response_status() != tlm::TLM_OK_RESPONSE) {
    ++st.mmio_errors;
    if (!write) std::memset(data, 0, len);
  }
}

tlm::tlm_sync_enum Ps7Cpu::ddr_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_time& d) {
  if (ph == tlm::BEGIN_RESP) {
    const sc_time now = sc_core::sc_time_stamp();
    for (size_t i = 0; i < line_pool_.size(); ++i)
      if (line_pool_[i].get() == &p) {
        ddr_done_.emplace_back(now + d, int(i));
        // The stream's thread wakes only when this completion moves its next step earlier.
        sc_time at;
        if (stream_.active && !stream_.ahead && stream_wake(at))
          stream_ev_.notify(at > now ? at - now : SC_ZERO_TIME);
        return tlm::TLM_COMPLETED;
      }
    for (PostedLine& l : l2_lines_)
      if (l.p.get() == &p) {
        l.done = now + d;
        l.done_known = true;
      }
    ddr_ev_.notify(SC_ZERO_TIME);
  }
  return tlm::TLM_COMPLETED;
}

// The lines go out one per CPU cycle while fewer than mem_outstanding are in flight. The thread
// wakes only when it can issue (the next cycle with a free line, a free line being one whose
// completion time has passed) and at the end (the next cycle after the last issue, and the
// last completion): the times at which the per-cycle loop would issue and return.
bool Ps7Cpu::stream_wake(sc_time& at) const {
  const Stream& s = stream_;
  at = s.next_issue;
  if (s.left > 0 && s.in_flight < line_pool_.size()) return true;  // room: the next cycle
  if (s.in_flight == 0) return true;
  if (s.left == 0 && ddr_done_.size() < s.in_flight) return false;  // the end: all must be known
  if (ddr_done_.empty()) return false;
  sc_time d = ddr_done_.front().first;
  for (const auto& x : ddr_done_) d = s.left > 0 ? std::min(d, x.first) : std::max(d, x.first);
  at = std::max(at, d);
  return true;
}

bool Ps7Cpu::stream_step(StreamLines& l, const sc_time& at, bool ahead) {
  Stream& s = stream_;
  for (auto it = ddr_done_.begin(); it != ddr_done_.end();) {
    if (it->first <= at) {
      l.busy[it->second] = false;
      --s.in_flight;
      it = ddr_done_.erase(it);
    } else {
      ++it;
    }
  }
  if (s.left == 0 && s.in_flight == 0 && at >= s.next_issue) return true;
  if (s.left == 0 || s.in_flight >= line_pool_.size() || at < s.next_issue) return false;
  int idx = 0;
  while (l.busy[idx]) ++idx;
  l.busy[idx] = true;
  ++s.in_flight;
  --s.left;
  // Interleave reads and writes in proportion, as a streaming kernel would.
  const bool write = l.wr > 0 && (l.rd == 0 || l.wr * 2 > l.rd);
  (write ? l.wr : l.rd)--;
  tlm::tlm_generic_payload& p = *line_pool_[idx];
  const unsigned line = p_.cache_line;
  p.set_address(stream_addr_);
  stream_addr_ = kStreamBase + ((stream_addr_ - kStreamBase + line) % kStreamSpan);
  p.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
  p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  s.next_issue = at + period_;  // the L2 takes one request per CPU cycle at most
  const sc_time now = sc_core::sc_time_stamp();
  sc_time d = SC_ZERO_TIME;
  if (ahead) {
    ++lines_ahead;
    if (ddr_->ahead_request(DdrController::kCpu, p, at, d)) ddr_done_.emplace_back(now + d, idx);
  } else {
    tlm::tlm_phase ph = tlm::BEGIN_REQ;
    if (m_ddr->nb_transport_fw(p, ph, d) == tlm::TLM_COMPLETED) ddr_done_.emplace_back(now + d, idx);
  }
  return false;
}

// Ahead of the kernel: no other process acts before the kernel's next pending activity, so up
// to then the controller sees only this stream, and the stream's steps and the controller's
// decisions can be taken in time order here, at the times their processes would take them
// (the controller's first: its arbiter is a method and runs before this thread at one
// instant). What falls at or after that activity is left to the processes: the requests still
// queued, the arbiter's and this thread's next wake-ups.
bool Ps7Cpu::stream_ahead(StreamLines& l) {
  for (const PostedLine& x : l2_lines_)
    if (x.busy) return false;
  if (!ddr_->ahead_begin(1u << DdrController::kCpu)) return false;
  stream_ev_.cancel();
  const sc_time now = sc_core::sc_time_stamp();
  sc_time until = now;
  if (!sc_core::sc_pending_activity_at_current_time())
    until = std::min(now + sc_core::sc_time_to_pending_activity(sc_core::sc_get_curr_simcontext()), run_limit());
  bool done = false;
  sc_time at;
  stream_.ahead = true;  // the responses below need not wake the thread: it is running
  while (true) {
    const bool known = stream_wake(at);
    const sc_time serve = ddr_->ahead_next_serve();
    if (serve < until && (!known || serve <= at)) {
      ddr_->ahead_serve();
      continue;
    }
    if (!known || at >= until) break;
    if (stream_step(l, at, true)) {
      done = true;
      break;
    }
  }
  stream_.ahead = false;
  ddr_->ahead_end();
  if (done) sc_core::wait(at - now);
  return done;
}

void Ps7Cpu::dram_traffic(uint64_t rd, uint64_t wr) {
  if (!rd && !wr) return;
  st.dram_read_bytes += rd;
  st.dram_write_bytes += wr;
  const unsigned line = p_.cache_line;
  StreamLines l;
  l.rd = (rd + line - 1) / line;
  l.wr = (wr + line - 1) / line;
  if (line_pool_.empty())
    for (unsigned i = 0; i < p_.mem_outstanding; ++i) line_pool_.emplace_back(line_payload(false, kStreamBase));
  l.busy.assign(line_pool_.size(), false);
  Stream& s = stream_;
  s.active = true;
  s.left = l.rd + l.wr;
  s.in_flight = 0;
  s.next_issue = sc_core::sc_time_stamp();
  const bool ahead = p_.stream_ahead && ddr_;
  while (true) {
    const sc_time now = sc_core::sc_time_stamp();
    if (stream_step(l, now, false)) break;
    if (ahead && stream_ahead(l)) break;
    sc_time at;
    if (stream_wake(at)) stream_ev_.notify(at > now ? at - now : SC_ZERO_TIME);
    sc_core::wait(stream_ev_);
  }
  s.active = false;
}

tlm::tlm_generic_payload* Ps7Cpu::line_payload(bool write, uint64_t addr) {
  auto* p = new tlm::tlm_generic_payload;
  auto* e = new AxiExt;
  e->beats = static_cast<uint16_t>(p_.cache_line / 8);
  e->beat_bytes = 8;
  e->timing_only = true;
  p->set_extension(e);
  if (line_buf_.size() < p_.cache_line) line_buf_.assign(p_.cache_line, 0);
  p->set_data_ptr(line_buf_.data());
  p->set_data_length(p_.cache_line);
  p->set_streaming_width(p_.cache_line);
  p->set_address(addr);
  p->set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
  p->set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  return p;
}

void Hal::l2_fill(uint64_t addr) {
  Ps7Cpu& c = cpu_;
  if (!c.l2_fill_) c.l2_fill_.reset(c.line_payload(false, addr));
  tlm::tlm_generic_payload& p = *c.l2_fill_;
  p.set_address(addr);
  p.set_command(tlm::TLM_READ_COMMAND);
  p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  c.st.dram_read_bytes += c.p_.cache_line;
  sc_time d = SC_ZERO_TIME;
  c.m_ddr->b_transport(p, d);
  if (d > SC_ZERO_TIME) sc_core::wait(d);
}

Ps7Cpu::PostedLine* Ps7Cpu::free_line(bool write, unsigned buffers, const sc_time& at, uint64_t addr) {
  unsigned busy = 0;
  PostedLine* idle = nullptr;
  for (auto& l : l2_lines_) {
    if (l.busy && l.done_known && l.done <= at) l.busy = false;
    if (l.busy) busy += l.write == write;
    else if (!idle) idle = &l;
  }
  if (busy >= std::max(1u, buffers)) return nullptr;
  if (idle) return idle;
  l2_lines_.emplace_back();
  l2_lines_.back().p.reset(line_payload(write, addr));
  return &l2_lines_.back();
}

void Ps7Cpu::start_line(PostedLine& l, uint64_t addr, bool write, sc_time d) {
  tlm::tlm_generic_payload& p = *l.p;
  p.set_address(addr);
  p.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
  p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  (write ? st.dram_write_bytes : st.dram_read_bytes) += p_.cache_line;
  l.addr = addr;
  l.busy = true;
  l.write = write;
  l.done_known = false;
  tlm::tlm_phase ph = tlm::BEGIN_REQ;
  if (m_ddr->nb_transport_fw(p, ph, d) == tlm::TLM_COMPLETED) {
    l.done = sc_core::sc_time_stamp() + d;
    l.done_known = true;
  }
}

sc_time Hal::l2_post(uint64_t addr, bool write, unsigned buffers, const sc_time& ahead) {
  Ps7Cpu& c = cpu_;
  const sc_time t0 = sc_core::sc_time_stamp();
  sc_time d = ahead;
  Ps7Cpu::PostedLine* l = c.free_line(write, buffers, t0 + d, addr);
  while (!l) {  // every buffer busy: the CPU waits for the first one to be done
    if (d > SC_ZERO_TIME) wait_cycles(d / c.period_);
    d = SC_ZERO_TIME;
    l2_drain_one();
    l = c.free_line(write, buffers, sc_core::sc_time_stamp(), addr);
  }
  c.start_line(*l, addr, write, d);
  return sc_core::sc_time_stamp() - t0;
}

bool Hal::l2_try_post(uint64_t addr, unsigned buffers, const sc_time& ahead) {
  Ps7Cpu& c = cpu_;
  Ps7Cpu::PostedLine* l = c.free_line(false, buffers, sc_core::sc_time_stamp() + ahead, addr);
  if (!l) return false;
  c.start_line(*l, addr, false, ahead);
  return true;
}

bool Hal::l2_busy(uint64_t addr, const sc_time& ahead) {
  const sc_time at = sc_core::sc_time_stamp() + ahead;
  for (auto& l : cpu_.l2_lines_)
    if (l.busy && l.addr == addr && !(l.done_known && l.done <= at)) return true;
  return false;
}

void Hal::l2_wait(uint64_t addr) {
  Ps7Cpu& c = cpu_;
  while (true) {
    const sc_time now = sc_core::sc_time_stamp();
    Ps7Cpu::PostedLine* w = nullptr;
    for (auto& l : c.l2_lines_)
      if (l.busy && l.addr == addr) w = &l;
    if (!w) return;
    if (w->done_known && w->done <= now) {
      w->busy = false;
      return;
    }
    if (w->done_known) sc_core::wait(w->done - now, c.ddr_ev_);
    else sc_core::wait(c.ddr_ev_);
  }
}

void Hal::l2_drain_one() {
  Ps7Cpu& c = cpu_;
  while (true) {
    const sc_time now = sc_core::sc_time_stamp();
    bool any = false, have = false;
    sc_time next;
    for (auto& l : c.l2_lines_) {
      if (!l.busy) continue;
      if (l.done_known && l.done <= now) {
        l.busy = false;
        return;
      }
      any = true;
      if (l.done_known && (!have || l.done < next)) next = l.done, have = true;
    }
    if (!any) return;
    if (have) sc_core::wait(next - now, c.ddr_ev_);
    else sc_core::wait(c.ddr_ev_);
  }
}

void Hal::l2_drain() {
  auto busy = [&] {
    for (auto& l : cpu_.l2_lines_)
      if (l.busy) return true;
    return false;
  };
  while (busy()) l2_drain_one();
}

void Ps7Cpu::register_stats(StatsRegistry& reg, const std::string& pre) const {
  reg.counter(pre + ".mmio_reads", &st.mmio_reads, "count", "MMIO reads over M_AXI_GP0");
  reg.counter(pre + ".mmio_writes", &st.mmio_writes, "count", "MMIO writes over M_AXI_GP0");
  reg.counter(pre + ".mmio_errors", &st.mmio_errors, "count", "MMIO accesses answered with an error");
  reg.counter(pre + ".compute_cycles", &st.compute_cycles, "cycles", "cycles charged by the cost model");
  reg.derived(pre + ".busy_share",
              [this] {
                const double t = sc_core::sc_time_stamp().to_seconds();
                return t > 0 ? double(st.compute_cycles) / (t * p_.clock_mhz * 1e6) : 0.0;
              },
              "ratio", "compute cycles charged / (CPU clock x simulated time)");
  reg.counter(pre + ".instructions", &st.instructions, "count", "instructions charged");
  reg.counter(pre + ".dram_read_bytes", &st.dram_read_bytes, "B", "reads beyond L2 (cost model, or the ISS's line fills)");
  reg.counter(pre + ".dram_write_bytes", &st.dram_write_bytes, "B", "writes beyond L2 (cost model, or the ISS's write-backs)");
  reg.counter(pre + ".irq_waits", &st.irq_waits, "count", "interrupt waits");
  reg.counter(pre + ".cache_lines", &st.cache_lines, "lines", "lines cleaned or invalidated");
  reg.counter(pre + ".irqs_handled", &st.irqs_handled, "count", "interrupt handlers run");
}

}  // namespace zvp
