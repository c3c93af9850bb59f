#include "ddr_controller.h"

#include <cmath>

#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

using sc_core::sc_time;
using sc_core::SC_PS;
using sc_core::SC_ZERO_TIME;

void DdrParams::read(Config& c, const std::string& s) {
  clock_mhz = c.get_double(s + ".clock_mhz", clock_mhz, 100, 2400, "DRAM clock (data rate / 2)");
  bus_bits = static_cast<unsigned>(
      c.get_int(s + ".bus_bits", bus_bits, 16, 128, "DRAM data bus width in bits"));
  if (bus_bits != 16 && bus_bits != 32 && bus_bits != 64 && bus_bits != 128)
    c.fail(s + ".bus_bits", "accepted 16, 32, 64 or 128");
  eff_seq_read = c.get_double(s + ".eff_seq_read", eff_seq_read, 0.05, 1.0,
                              "bus efficiency of sequential reads");
  eff_rand_read = c.get_double(s + ".eff_rand_read", eff_rand_read, 0.05, 1.0,
                               "bus efficiency of non-sequential reads");
  eff_seq_write = c.get_double(s + ".eff_seq_write", eff_seq_write, 0.05, 1.0,
                               "bus efficiency of sequential writes");
  eff_rand_write = c.get_double(s + ".eff_rand_write", eff_rand_write, 0.05, 1.0,
                                "bus efficiency of non-sequential writes");
  turnaround_cycles = static_cast<unsigned>(c.get_int(
      s + ".turnaround_cycles", turnaround_cycles, 0, 64, "DRAM clocks lost per read/write switch"));
  latency_cycles = static_cast<unsigned>(c.get_int(s + ".latency_cycles", latency_cycles, 0, 1000,
                                                   "fixed access latency in DRAM clocks"));
  port_clock_mhz = c.get_double(s + ".port_clock_mhz", port_clock_mhz, 50, 1200,
                                "clock of the controller's AXI ports");
  port_bits = static_cast<unsigned>(
      c.get_int(s + ".port_bits", port_bits, 32, 256, "width of each controller AXI port"));
  size_bytes = static_cast<uint64_t>(c.get_int(s + ".size_mb", static_cast<int64_t>(size_bytes >> 20),
                                               1, 4096, "DRAM size in MiB")) << 20;
  std::string arb = c.get_string(s + ".arbitration", priority_arbitration ? "priority" : "round_robin",
                                 {"round_robin", "priority"}, "port arbitration policy");
  priority_arbitration = arb == "priority";
  for (unsigned i = 0; i < 4; ++i)
    priority[i] = static_cast<int>(c.get_int(s + ".priority_port" + std::to_string(i), priority[i], 0,
                                             15, "port priority (higher wins) for arbitration=priority"));
}

const char* DdrController::source_name(unsigned s) {
  static const char* n[] = {"cpu", "acp", "cic", "hp0", "hp1", "hp2", "hp3"};
  return s < kSources ? n[s] : "?";
}

unsigned DdrController::port_of(unsigned s) {
  static const unsigned m[] = {0, 0, 1, 2, 2, 3, 3};
  return s < kSources ? m[s] : 0;
}

const char* DdrController::port_role(unsigned p) {
  static const char* r[] = {"l2", "cic", "hp01", "hp23"};
  return p < 4 ? r[p] : "?";
}

DdrController::DdrController(sc_core::sc_module_name name, const DdrParams& p)
    : sc_module(name), s_axi("s_axi", kSources), p_(p), mem_(p.size_bytes) {
  period_ps_ = 1e6 / p_.clock_mhz;
  period_ = sc_time(period_ps_, SC_PS);
  port_ps_per_byte_ = 1e6 / (p_.port_clock_mhz * p_.port_bits / 8.0);
  for (unsigned i = 0; i < kSources; ++i) {
    s_axi[i].register_nb_transport_fw(this, &DdrController::nb_fw, static_cast<int>(i));
    s_axi[i].register_b_transport(this, &DdrController::b_transport, static_cast<int>(i));
  }
  SC_METHOD(arbitrate);
  sensitive << wake_;
  dont_initialize();
  SC_METHOD(busy_off);
  sensitive << busy_off_ev_ << busy_on_ev_;
  dont_initialize();
}

sc_time DdrController::min_latency(unsigned bytes) const {
  double bw = p_.peak_bytes_per_s() * 1e-12;  // bytes per ps at full efficiency
  return sc_time(bytes / bw + p_.latency_cycles * period_ps_, SC_PS);
}

bool DdrController::queues_empty() const {
  for (auto& q : q_)
    if (!q.empty()) return false;
  return true;
}

tlm::tlm_sync_enum DdrController::nb_fw(int src, tlm::tlm_generic_payload& p, tlm::tlm_phase& ph,
                                        sc_time& d) {
  if (ph != tlm::BEGIN_REQ) return tlm::TLM_COMPLETED;  // END_RESP etc.: nothing to do
  const unsigned pt = port_of(static_cast<unsigned>(src));
  sc_time now = sc_core::sc_time_stamp();
  Req r{&p, now + d, pt, static_cast<unsigned>(src)};
  sc_time dram_free(dram_free_ps_, SC_PS);
  if (d == SC_ZERO_TIME && queues_empty() && dram_free <= now && port_free_[pt] <= now) {
    d = serve(r);  // bus idle: decided at once, early completion on the return path
    ph = tlm::BEGIN_RESP;
    return tlm::TLM_COMPLETED;
  }
  auto& q = q_[pt];
  auto it = q.end();
  while (it != q.begin() && (it - 1)->arrival > r.arrival) --it;  // keep arrival order
  q.insert(it, r);
  wake_.notify(d);
  return tlm::TLM_ACCEPTED;
}

void DdrController::b_transport(int src, tlm::tlm_generic_payload& p, sc_time& d) {
  if (d != SC_ZERO_TIME) {
    wait(d);
    d = SC_ZERO_TIME;
  }
  tlm::tlm_phase ph = tlm::BEGIN_REQ;
  sc_time delay = SC_ZERO_TIME;
  Waiter w;
  blocking_[&p] = &w;
  if (nb_fw(src, p, ph, delay) == tlm::TLM_COMPLETED) {
    blocking_.erase(&p);
    wait(delay);
    return;
  }
  wait(w.ev);
  blocking_.erase(&p);
  wait(w.delay);
}

void DdrController::respond(tlm::tlm_generic_payload* p, unsigned src, sc_time delay) {
  auto it = blocking_.find(p);
  if (it != blocking_.end()) {
    it->second->delay = delay;
    it->second->ev.notify(SC_ZERO_TIME);
    return;
  }
  tlm::tlm_phase ph = tlm::BEGIN_RESP;
  s_axi[src]->nb_transport_bw(*p, ph, delay);
}

void DdrController::arbitrate() {
  sc_time now = sc_core::sc_time_stamp();
  sc_time dram_free(dram_free_ps_, SC_PS);
  if (dram_free > now) {
    wake_.notify(dram_free - now);
    return;
  }
  int pick = -1;
  sc_time next = sc_core::SC_ZERO_TIME;
  bool have_next = false;
  for (unsigned k = 0; k < kPorts; ++k) {
    unsigned i = (rr_ + k) % kPorts;
    if (q_[i].empty()) continue;
    sc_time ready = std::max(q_[i].front().arrival, port_free_[i]);
    if (ready <= now) {
      if (pick < 0 || (p_.priority_arbitration && p_.priority[i] > p_.priority[pick])) pick = int(i);
    } else if (!have_next || ready < next) {
      next = ready;
      have_next = true;
    }
  }
  if (pick < 0) {
    if (have_next) wake_.notify(next - now);
    return;
  }
  Req r = q_[pick].front();
  q_[pick].pop_front();
  rr_ = (static_cast<unsigned>(pick) + 1) % kPorts;
  sc_time delay = serve(r);
  respond(r.p, r.src, delay);
  if (!queues_empty()) wake_.notify(sc_time(dram_free_ps_, SC_PS) - now);
}

sc_time DdrController::serve(const Req& r) {
  tlm::tlm_generic_payload& p = *r.p;
  sc_time now = sc_core::sc_time_stamp();
  const double now_ps = now.to_seconds() * 1e12;
  const uint64_t addr = p.get_address();
  const uint32_t len = p.get_data_length();
  const bool write = p.is_write();
  PortStats& st = ps_[r.port];
  AxiExt* ext = nullptr;
  p.get_extension(ext);
  if (now > r.arrival) {
    st.wait_cycles += static_cast<uint64_t>((now - r.arrival).to_seconds() * 1e12 / period_ps_);
    if (ext) ext->wait_time += now - r.arrival;
  }
  if (!mem_.contains(addr, len)) {
    ++errors_;
    p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    SC_REPORT_ERROR("zvp/ddr", ("access outside DRAM at 0x" + [&] {
                      char b[32];
                      std::snprintf(b, sizeof b, "%llx", (unsigned long long)addr);
                      return std::string(b);
                    }()).c_str());
    return sc_time(p_.latency_cycles * period_ps_, SC_PS);
  }
  if (!ext || !ext->timing_only) {
    if (write) mem_.write(addr, p.get_data_ptr(), len);
    else mem_.read(addr, p.get_data_ptr(), len);
  }
  p.set_response_status(tlm::TLM_OK_RESPONSE);

  // Sequential when the burst continues the previous one of the same source (UG585 measures
  // its efficiencies with every master streaming sequentially).
  const bool seq = addr == next_addr_[r.src];
  next_addr_[r.src] = addr + len;
  double eff = write ? (seq ? p_.eff_seq_write : p_.eff_rand_write)
                     : (seq ? p_.eff_seq_read : p_.eff_rand_read);
  // A burst occupies the data bus for its full beats even when strobes mask some bytes.
  AxiExt a = axi_of(p);
  uint64_t bus_bytes = std::max<uint64_t>(len, uint64_t(a.beats) * a.beat_bytes);
  double service_ps = bus_bytes * 1e12 / (p_.peak_bytes_per_s() * eff);
  double start_ps = std::max(dram_free_ps_, now_ps);
  if (write != last_write_ && (st.read_bursts + st.write_bursts + turnarounds_) > 0) {
    start_ps += p_.turnaround_cycles * period_ps_;
    ++turnarounds_;
  }
  last_write_ = write;
  dram_free_ps_ = start_ps + service_ps;
  busy_ps_ += service_ps;
  port_free_[r.port] = now + sc_time(bus_bytes * port_ps_per_byte_, SC_PS);
  if (write) {
    st.write_bytes += len;
    ++st.write_bursts;
  } else {
    st.read_bytes += len;
    ++st.read_bursts;
  }
  if (tracing_) {
    busy_on_ev_.notify(SC_ZERO_TIME);
    busy_off_ev_.notify(sc_time(dram_free_ps_ - now_ps, SC_PS));
  }
  double done_ps = std::max(dram_free_ps_, port_free_[r.port].to_seconds() * 1e12);
  return sc_time(done_ps - now_ps + p_.latency_cycles * period_ps_, SC_PS);
}

void DdrController::busy_off() {
  // The only writer of the signal: busy while a burst occupies the data bus.
  busy_ = sc_time(dram_free_ps_, SC_PS) > sc_core::sc_time_stamp();
}

void DdrController::trace(sc_core::sc_trace_file* tf) {
  tracing_ = true;
  sc_core::sc_trace(tf, busy_, std::string(name()) + ".busy");
}

void DdrController::register_stats(StatsRegistry& reg, const std::string& pre) const {
  for (unsigned i = 0; i < kPorts; ++i) {
    std::string s = pre + ".port" + std::to_string(i) + "_" + port_role(i);
    reg.counter(s + ".read_bytes", &ps_[i].read_bytes, "B", "bytes read through this DDR port");
    reg.counter(s + ".write_bytes", &ps_[i].write_bytes, "B", "bytes written through this DDR port");
    reg.counter(s + ".read_bursts", &ps_[i].read_bursts, "bursts", "read bursts served");
    reg.counter(s + ".write_bursts", &ps_[i].write_bursts, "bursts", "write bursts served");
    reg.counter(s + ".wait_cycles", &ps_[i].wait_cycles, "DRAM cycles",
                "queueing time of this port's bursts before the arbiter served them, summed");
  }
  reg.derived(pre + ".busy_cycles", [this] { return static_cast<double>(busy_cycles()); },
              "DRAM cycles", "cycles the DRAM data bus was transferring");
  reg.derived(pre + ".utilisation",
              [this] {
                double t = sc_core::sc_time_stamp().to_seconds() * 1e12;
                return t > 0 ? busy_ps_ / t : 0.0;
              },
              "ratio", "fraction of the elapsed time the data bus was busy");
  reg.derived(pre + ".peak_gbps", [this] { return p_.peak_bytes_per_s() / 1e9; }, "GB/s",
              "DRAM peak bandwidth (clock x 2 x width)");
  reg.derived(pre + ".limit_gbps", [this] { return p_.peak_bytes_per_s() * p_.eff_seq_read / 1e9; },
              "GB/s", "sustainable limit for sequential reads (peak x efficiency)");
  reg.counter(pre + ".errors", &errors_, "count", "accesses outside the DRAM");
  reg.counter(pre + ".turnarounds", &turnarounds_, "count", "read/write direction changes");
}

}  // namespace zvp
