#include "ddr_controller.h"

#include "platform/sim/timeline.h"

#include <algorithm>
#include <cmath>

#include "platform/sim/config.h"
#include "platform/sim/stats.h"
#include "platform/sim/time_series.h"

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
  read_device(c, s);
}

void DdrParams::read_device(Config& c, const std::string& s) {
  const std::string p = s + ".";
  device = c.get_string(p + "model", device ? "device" : "efficiency", {"efficiency", "device"},
                        "DDR model: efficiency (bandwidth x UG585 efficiencies, fixed latency) or "
                        "device (controller queues and DRAM device timing)") == "device";
  timing.read(c, s);
  auto pow2 = [](uint64_t v) { return v && !(v & (v - 1)); };
  geometry.bus_bytes = bus_bits / 8;
  geometry.banks = static_cast<unsigned>(c.get_int(p + "banks", geometry.banks, 2, 32, "DRAM banks (all bank groups)"));
  if (!pow2(geometry.banks)) c.fail(p + "banks", "accepted a power of two 2..32");
  geometry.bank_groups = static_cast<unsigned>(
      c.get_int(p + "bank_groups", geometry.bank_groups, 1, 8, "DRAM bank groups (DDR4; 1 for DDR3)"));
  if (!pow2(geometry.bank_groups) || geometry.banks % geometry.bank_groups)
    c.fail(p + "bank_groups", "accepted a power of two dividing ddr.banks");
  geometry.columns = static_cast<unsigned>(
      c.get_int(p + "columns", geometry.columns, 128, 8192, "DRAM columns per row (page = columns x bus width)"));
  if (!pow2(geometry.columns)) c.fail(p + "columns", "accepted a power of two 128..8192");
  const uint64_t per_row = uint64_t(geometry.banks) * geometry.columns * geometry.bus_bytes;
  geometry.rows = std::max<uint64_t>(1, size_bytes / per_row);
  if (device && (!pow2(geometry.rows) || geometry.rows * per_row != size_bytes))
    c.fail(p + "size_mb", "with ddr.model = device: must be banks x columns x bus width x a power-of-two "
                          "number of rows");
  const std::string map = c.get_string(p + "addr_map", "row_bank_col", {"row_bank_col", "bank_row_col"},
                                       "physical address to DRAM mapping, most significant first");
  geometry.map = map == "row_bank_col" ? DdrGeometry::kRowBankCol : DdrGeometry::kBankRowCol;
  geometry.bank_xor = c.get_bool(p + "bank_xor", geometry.bank_xor, "bank ^= low row bits");

  auto& q = sched;
  q.rd_cam = static_cast<unsigned>(c.get_int(p + "rd_cam_entries", q.rd_cam, 1, 256,
                                             "read CAM entries (DRAM bursts), HPR + LPR"));
  q.wr_cam = static_cast<unsigned>(c.get_int(p + "wr_cam_entries", q.wr_cam, 1, 256,
                                             "write CAM entries (DRAM bursts)"));
  q.lpr_entries = static_cast<unsigned>(c.get_int(p + "lpr_entries", std::min(q.lpr_entries, q.rd_cam), 0, 256,
                                                  "read CAM entries of the low-priority store; the rest is HPR"));
  if (q.lpr_entries > q.rd_cam) c.fail(p + "lpr_entries", "must be at most ddr.rd_cam_entries");
  bool any_hpr = false, any_lpr = false;
  for (unsigned i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i);
    q.hpr_port[i] = c.get_bool(p + "hpr_port" + n, q.hpr_port[i], "reads of this port go to the HPR store");
    (q.hpr_port[i] ? any_hpr : any_lpr) = true;
    q.rd_priority[i] = static_cast<unsigned>(c.get_int(p + "rd_priority_port" + n, q.rd_priority[i], 0, 1023,
                                                       "read aging counter start (lower = more urgent)"));
    q.wr_priority[i] = static_cast<unsigned>(c.get_int(p + "wr_priority_port" + n, q.wr_priority[i], 0, 1023,
                                                       "write aging counter start (lower = more urgent)"));
  }
  if (any_hpr && q.lpr_entries == q.rd_cam) c.fail(p + "lpr_entries", "leaves no HPR entry for an hpr_port");
  if (any_lpr && q.lpr_entries == 0) c.fail(p + "lpr_entries", "leaves no LPR entry for a low-priority port");
  q.aging = c.get_bool(p + "aging", q.aging, "port aging counters count down while a request waits");
  q.page_match = c.get_bool(p + "page_match", q.page_match, "port arbiter prefers the page of the previous grant");
  auto store = [&](const std::string& n, DdrSchedParams::Store& st) {
    st.max_starve_x32 = static_cast<unsigned>(c.get_int(p + n + "_max_starve_x32", st.max_starve_x32, 0, 2047,
                                                        "store goes critical after this x 32 DDRC clocks (DRAM clocks) unserved"));
    st.xact_run_length = static_cast<unsigned>(c.get_int(p + n + "_xact_run_length", st.xact_run_length, 1, 255,
                                                         "bursts served while critical"));
    st.min_non_critical_x32 = static_cast<unsigned>(c.get_int(p + n + "_min_non_critical_x32", st.min_non_critical_x32, 0,
                                                              2047, "clocks x 32 before it may go critical again"));
  };
  store("hpr", q.hpr);
  store("lpr", q.lpr);
  store("wr", q.wr);
  q.page_close = c.get_bool(p + "page_close", q.page_close, "close a row when no queued access hits it");
  q.bank_ready = c.get_string(p + "sched_policy", q.bank_ready ? "bank_ready" : "frfcfs", {"frfcfs", "bank_ready"},
                              "order of queued accesses: page hits then oldest (frfcfs), or page hits, "
                              "then the oldest whose bank is ready, then oldest (bank_ready)") == "bank_ready";
  q.search_entries = static_cast<unsigned>(c.get_int(p + "sched_search_entries", q.search_entries, 0, 256,
                                                     "bank_ready: only accesses beginning within the oldest this "
                                                     "many store entries (DRAM bursts) may overtake (0: all)"));
  q.rdwr_idle_gap = static_cast<unsigned>(
      c.get_int(p + "rdwr_idle_gap", q.rdwr_idle_gap, 0, 127,
                "DDRC clocks (DRAM clocks) the preferred direction's store stays empty before the other is served"));
  q.lookahead = static_cast<unsigned>(c.get_int(p + "sched_lookahead", q.lookahead, 1, 8,
                                                "transactions planned ahead of their first column command"));
  const std::string wp = c.get_string(p + "wr_path", "none", {"none", "port", "shared"},
                                      "write data path from the ports' write RAM to the DRAM: keeps up "
                                      "(none), one per port, or one shared by the ports");
  q.wr_path = wp == "port" ? DdrSchedParams::kWrPathPort
              : wp == "shared" ? DdrSchedParams::kWrPathShared : DdrSchedParams::kWrPathNone;
  q.wr_path_bytes = c.get_double(p + "wr_path_bytes", port_bits / 8.0, 1, 1024,
                                 "write data path bytes per DDRI clock (ddr.port_clock_mhz)");
  q.wr_path_gap = c.get_double(p + "wr_path_gap", 0, 0, 64,
                               "write data path: DDRI clocks it rests after each write transaction");
  q.ctrl_ratio = clock_mhz / port_clock_mhz;
  const int64_t pipe_def = std::max<int64_t>(0, int64_t(latency_cycles) - timing.rcd - timing.cl);
  pipeline_cycles = static_cast<unsigned>(c.get_int(
      p + "pipeline_cycles", pipe_def, 0, 1000,
      "device model: controller + PHY latency outside the DRAM timing, DRAM clocks (default: "
      "latency_cycles - trcd - cl)"));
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
  never_ = sc_core::sc_max_time();
  latency_ps_ = p_.latency_cycles * period_ps_;
  period_units_ = period_ps_ * 1e-12 / sc_core::sc_get_time_resolution().to_seconds();
  port_ps_per_byte_ = 1e6 / (p_.port_clock_mhz * p_.port_bits / 8.0);
  pipe_time_ = sc_time(p_.pipeline_cycles * period_ps_, SC_PS);
  for (unsigned i = 0; i < kSources; ++i) {
    s_axi[i].register_nb_transport_fw(this, &DdrController::nb_fw, static_cast<int>(i));
    s_axi[i].register_b_transport(this, &DdrController::b_transport, static_cast<int>(i));
  }
  if (p_.device) {
    sched_ = std::make_unique<DdrScheduler>(p_.sched, p_.timing, p_.geometry,
                                           static_cast<DdrScheduler::Listener*>(this));
    sched_->set_occupancy_watch(this);
    for (auto& h : lat_port_) h.bins.assign(kLatBins, 0);
    for (auto& h : lat_src_) h.bins.assign(kLatBins, 0);
    SC_METHOD(sched_proc);
    sensitive << sched_ev_;
    dont_initialize();
  } else {
    SC_METHOD(arbitrate);
    sensitive << wake_;
    dont_initialize();
  }
  SC_METHOD(busy_off);
  sensitive << busy_off_ev_ << busy_on_ev_;
  dont_initialize();
}

sc_time DdrController::decision_latency() const {
  if (p_.device) return sc_time(p_.pipeline_cycles * period_ps_, SC_PS);
  return period_ * double(p_.latency_cycles);
}

sc_time DdrController::min_latency(unsigned bytes) const {
  if (p_.device) return sc_time(p_.pipeline_cycles * period_ps_, SC_PS);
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
  if (p_.device) {
    tlm::tlm_sync_enum r = nb_fw_device(static_cast<unsigned>(src), p, d);
    if (r == tlm::TLM_COMPLETED) ph = tlm::BEGIN_RESP;
    return r;
  }
  const unsigned pt = port_of(static_cast<unsigned>(src));
  sc_time now = sc_core::sc_time_stamp();
  Req r{&p, now + d, pt, static_cast<unsigned>(src)};
  const sc_time dram_free = dram_free_;
  if (d == SC_ZERO_TIME && serves_at_once(pt, now)) {
    d = serve(r, now);  // bus idle: decided at once, early completion on the return path
    ph = tlm::BEGIN_RESP;
    return tlm::TLM_COMPLETED;
  }
  // A queued request has a wake-up pending for it already: only a new head needs one (the
  // earliest notification wins).
  if (enqueue(r)) {
    const sc_time next = std::max({r.arrival, port_free_[pt], dram_free});
    wake_.notify(next > now ? next - now : SC_ZERO_TIME);
  }
  return tlm::TLM_ACCEPTED;
}

bool DdrController::enqueue(const Req& r) {
  auto& q = q_[r.port];
  if (q.empty() || q.back().arrival <= r.arrival) {  // the usual case: it arrives last
    const bool head = q.empty();
    q.push_back(r);
    return head;
  }
  auto it = q.end();
  while (it != q.begin() && (it - 1)->arrival > r.arrival) --it;  // keep arrival order
  const bool head = it == q.begin();
  q.insert(it, r);
  return head;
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
  auto it = blocking_.empty() ? blocking_.end() : blocking_.find(p);
  if (it != blocking_.end()) {
    it->second->delay = delay;
    it->second->ev.notify(SC_ZERO_TIME);
    return;
  }
  tlm::tlm_phase ph = tlm::BEGIN_RESP;
  s_axi[src]->nb_transport_bw(*p, ph, delay);
}

// The arbiter decides when the data bus is free and the head of a port's queue is ready (it
// has arrived and its port is free): it is woken at the first such time, not before.
void DdrController::wake_arbiter(const sc_time& now) {
  bool have = false;
  sc_time next;
  for (unsigned i = 0; i < kPorts; ++i) {
    if (q_[i].empty()) continue;
    const sc_time ready = std::max(q_[i].front().arrival, port_free_[i]);
    if (!have || ready < next) next = ready, have = true;
  }
  if (!have) return;
  next = std::max(next, dram_free_);
  wake_.notify(next > now ? next - now : SC_ZERO_TIME);
}

int DdrController::pick(const sc_time& now) const {
  int pick = -1;
  if (dram_free_ <= now)
    for (unsigned k = 0; k < kPorts; ++k) {
      unsigned i = (rr_ + k) % kPorts;
      if (q_[i].empty()) continue;
      sc_time ready = std::max(q_[i].front().arrival, port_free_[i]);
      if (ready <= now && (pick < 0 || (p_.priority_arbitration && p_.priority[i] > p_.priority[pick])))
        pick = int(i);
    }
  return pick;
}

DdrController::Served DdrController::take(unsigned i, const sc_time& at) {
  Req r = q_[i].front();
  q_[i].pop_front();
  rr_ = (i + 1) % kPorts;
  return Served{r.p, r.src, at + serve(r, at)};
}

void DdrController::arbitrate() {
  sc_time now = sc_core::sc_time_stamp();
  const int i = pick(now);
  if (i >= 0) {
    const Served s = take(static_cast<unsigned>(i), now);
    respond(s.p, s.src, s.done - now);
  }
  wake_arbiter(now);
}

// ---- One source ahead of the kernel (the CPU's cost-model line stream) ---------------------

bool DdrController::ahead_begin(unsigned srcs) {
  if (p_.device || tracing_ || Timeline::active() || !blocking_.empty()) return false;
  for (unsigned i = 0; i < kPorts; ++i)
    for (const Req& r : q_[i])
      if (!(srcs >> r.src & 1)) return false;
  wake_.cancel();  // ahead_end() sets it again
  return true;
}

void DdrController::ahead_end() { wake_arbiter(sc_core::sc_time_stamp()); }

sc_time DdrController::ahead_next_serve() const {
  // The time wake_arbiter() wakes the arbiter at.
  bool have = false;
  sc_time next = never_;
  for (unsigned i = 0; i < kPorts; ++i) {
    if (q_[i].empty()) continue;
    const sc_time ready = std::max(q_[i].front().arrival, port_free_[i]);
    if (!have || ready < next) next = ready, have = true;
  }
  return have ? std::max(next, dram_free_) : next;
}

DdrController::Served DdrController::ahead_take(const sc_time& at) {
  // What arbitrate() does then.
  return take(static_cast<unsigned>(pick(at)), at);
}

void DdrController::ahead_serve() {
  const Served s = ahead_take(ahead_next_serve());
  respond(s.p, s.src, s.done - sc_core::sc_time_stamp());
}

void DdrController::ahead_queue(unsigned src, tlm::tlm_generic_payload& p, const sc_time& arrival) {
  enqueue(Req{&p, arrival, port_of(src), src});
}

bool DdrController::ahead_request(unsigned src, tlm::tlm_generic_payload& p, const sc_time& at,
                                  sc_time& d) {
  // What nb_fw() does with a request sent at `at` with no delay.
  const unsigned pt = port_of(src);
  Req r{&p, at, pt, src};
  if (serves_at_once(pt, at)) {
    d = at - sc_core::sc_time_stamp() + serve(r, at);
    return true;
  }
  q_[pt].push_back(r);  // it arrives after every queued request
  return false;
}

sc_time DdrController::serve(const Req& r, const sc_time& now) {
  tlm::tlm_generic_payload& p = *r.p;
  const double now_s = ft_.seconds(now);
  TimeSeries::poll(now_s);
  const double now_ps = now_s * 1e12;
  const uint64_t addr = p.get_address();
  const uint32_t len = p.get_data_length();
  const bool write = p.is_write();
  PortStats& st = ps_[r.port];
  AxiExt* ext = nullptr;
  p.get_extension(ext);
  if (now > r.arrival) {
    st.wait_cycles += static_cast<uint64_t>(ft_.seconds(now - r.arrival) * 1e12 / period_ps_);
    if (ext) {
      ext->wait_time += now - r.arrival;
      ext->arb_from = r.arrival;
      ext->arb_wait = now - r.arrival;
    }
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
  // A burst occupies the data bus for its full beats even when strobes mask some bytes (a
  // payload without the extension is one beat of its length, as axi_of() says).
  uint64_t bus_bytes = std::max<uint64_t>(len, ext ? uint64_t(ext->beats) * ext->beat_bytes : len);
  // Bursts are mostly of one size and kind: the last service time is kept (the same doubles).
  if (bus_bytes != svc_bytes_ || eff != svc_eff_) {
    svc_bytes_ = bus_bytes;
    svc_eff_ = eff;
    svc_ps_ = bus_bytes * 1e12 / (p_.peak_bytes_per_s() * eff);
    svc_port_ = ft_.ps(bus_bytes * port_ps_per_byte_);
  }
  const double service_ps = svc_ps_;
  double start_ps = std::max(dram_free_ps_, now_ps);
  if (write != last_write_ && (st.read_bursts + st.write_bursts + turnarounds_) > 0) {
    start_ps += p_.turnaround_cycles * period_ps_;
    ++turnarounds_;
  }
  last_write_ = write;
  dram_free_ps_ = start_ps + service_ps;
  dram_free_ = ft_.ps(dram_free_ps_);
  busy_ps_ += service_ps;
  if (Timeline* tl = Timeline::active()) tl->busy("DDR", "DDR utilisation %", start_ps * 1e-6, dram_free_ps_ * 1e-6);
  port_free_[r.port] = now + svc_port_;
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
  double done_ps = std::max(dram_free_ps_, ft_.seconds(port_free_[r.port]) * 1e12);
  return ft_.ps(done_ps - now_ps + latency_ps_);
}

// ---- ddr.model = device ----------------------------------------------------------------

int64_t DdrController::cycle_floor(const sc_time& t) const {
  return static_cast<int64_t>(std::floor(double(t.value()) / period_units_ + 1e-3));
}

int64_t DdrController::cycle_ceil(const sc_time& t) const {
  return static_cast<int64_t>(std::ceil(double(t.value()) / period_units_ - 1e-3));
}

void DdrController::LatHist::add(double ps, double period_ps) {
  if (n == 0 || ps < min_ps) min_ps = ps;
  if (n == 0 || ps > max_ps) max_ps = ps;
  ++n;
  sum_ps += ps;
  size_t b = static_cast<size_t>(ps / period_ps);
  ++bins[std::min(b, bins.size() - 1)];
}

double DdrController::LatHist::quantile_ps(double q, double period_ps) const {
  if (n == 0) return 0;
  const uint64_t want = static_cast<uint64_t>(std::ceil(q * double(n)));
  uint64_t seen = 0;
  for (size_t b = 0; b < bins.size(); ++b) {
    seen += bins[b];
    if (seen >= want) {
      if (b + 1 == bins.size()) return max_ps;
      // The bin's upper edge, clamped to what was seen.
      return std::min(max_ps, std::max(min_ps, double(b + 1) * period_ps));
    }
  }
  return max_ps;
}

tlm::tlm_sync_enum DdrController::nb_fw_device(unsigned src, tlm::tlm_generic_payload& p,
                                               sc_time& d) {
  const sc_time now = sc_core::sc_time_stamp();
  const uint64_t addr = p.get_address();
  const uint32_t len = p.get_data_length();
  const bool write = p.is_write();
  const unsigned pt = port_of(src);
  AxiExt* ext = nullptr;
  p.get_extension(ext);
  if (!mem_.contains(addr, len)) {
    ++errors_;
    p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    char b[32];
    std::snprintf(b, sizeof b, "%llx", (unsigned long long)addr);
    SC_REPORT_ERROR("zvp/ddr", (std::string("access outside DRAM at 0x") + b).c_str());
    d += sc_time(p_.latency_cycles * period_ps_, SC_PS);
    return tlm::TLM_COMPLETED;
  }
  // The data moves at once (accesses are ordered by their issue); the timing follows.
  if (!ext || !ext->timing_only) {
    if (write) mem_.write(addr, p.get_data_ptr(), len);
    else mem_.read(addr, p.get_data_ptr(), len);
  }
  p.set_response_status(tlm::TLM_OK_RESPONSE);
  AxiExt a = axi_of(p);
  const uint64_t bus_bytes = std::max<uint64_t>(len, uint64_t(a.beats) * a.beat_bytes);

  DevReq* r;
  if (req_free_.empty()) {
    req_pool_.push_back(std::make_unique<DevReq>());
    r = req_pool_.back().get();
  } else {
    r = req_free_.back();
    req_free_.pop_back();
  }
  r->p = &p;
  r->src = src;
  r->port = pt;
  r->arrival = now + d;
  r->bus_bytes = bus_bytes;
  r->ready = r->arrival;
  if (write) {
    // The write data crosses the controller's AXI port before the request can be queued.
    sc_time start = std::max(r->arrival, port_wr_free_[pt]);
    port_wr_free_[pt] = start + ft_.ps(bus_bytes * port_ps_per_byte_);
    r->ready = port_wr_free_[pt];
  }
  DdrTxn t;
  t.tag = r;
  t.port = pt;
  t.src = src;
  t.write = write;
  t.a = p_.geometry.decode(addr);
  const uint64_t burst = uint64_t(p_.timing.bl) * p_.geometry.bus_bytes;
  t.n = static_cast<unsigned>((addr % burst + bus_bytes + burst - 1) / burst);
  t.ready = cycle_ceil(r->ready);
  const bool alone = sched_->idle();
  sched_->push(t);
  const int64_t c = cycle_floor(now);
  if (alone && t.ready <= c) {
    // Nothing else queued: decided now, and answered on the return path when possible.
    inline_ = r;
    inline_done_ = false;
    const int64_t next = sched_->run(c);
    inline_ = nullptr;
    schedule_wake(next);
    if (inline_done_) {
      d = inline_at_ - now;
      return tlm::TLM_COMPLETED;
    }
    return tlm::TLM_ACCEPTED;
  }
  schedule_wake(sched_->next_event());
  return tlm::TLM_ACCEPTED;
}

void DdrController::schedule_wake(int64_t n) {
  if (n == DdrScheduler::kNever || n >= wake_at_) return;  // an earlier wake is pending
  wake_at_ = n;
  const sc_time now = sc_core::sc_time_stamp();
  const sc_time t = cycle_time(n);
  sched_ev_.notify(t > now ? t - now : SC_ZERO_TIME);
}

void DdrController::sched_proc() {
  wake_at_ = DdrScheduler::kNever;
  schedule_wake(sched_->run(cycle_floor(sc_core::sc_time_stamp())));
}

const char* const kStoreName[3] = {"hpr", "lpr", "wr"};

void DdrController::occupancy(unsigned s, unsigned bursts, int64_t cycle) {
  TimeSeries* ts = TimeSeries::active();
  if (!ts) return;
  if (gauge_generation_ != TimeSeries::generation()) {
    for (unsigned k = 0; k < 3; ++k)
      gauge_[k] = ts->add_gauge(std::string("ports.ddr.") + kStoreName[k] + "_queue", sched_->occupancy(k),
                                sched_->capacity(k));
    gauge_generation_ = TimeSeries::generation();
  }
  ts->gauge(gauge_[s], double(cycle) * period_ps_ * 1e-12, bursts);
}

int64_t DdrController::elapsed_cycles() const {
  return std::max(cycle_floor(sc_core::sc_time_stamp()), sched_->stats().bus_end);
}

void DdrController::dev_respond(DevReq* r, sc_time done) {
  const sc_time now = sc_core::sc_time_stamp();
  if (done < now) done = now;
  const bool w = r->p->is_write();
  const double lat_ps = ft_.seconds(done - r->arrival) * 1e12;
  lat_port_[r->port * 2 + w].add(lat_ps, period_ps_);
  lat_src_[r->src * 2 + w].add(lat_ps, period_ps_);
  if (r == inline_) {
    inline_done_ = true;
    inline_at_ = done;
    return;
  }
  respond(r->p, r->src, done - now);
}

void DdrController::accepted(const DdrTxn& t, int64_t cycle) {
  if (!t.write) return;
  TimeSeries::poll(ft_.seconds(sc_core::sc_time_stamp()));
  DevReq* r = static_cast<DevReq*>(t.tag);
  const sc_time g = std::max(cycle_time(cycle), r->ready);
  AxiExt* ext = nullptr;
  r->p->get_extension(ext);
  PortStats& st = ps_[r->port];
  if (g > r->ready) {
    st.wait_cycles += static_cast<uint64_t>(ft_.seconds(g - r->ready) * 1e12 / period_ps_);
    if (ext) {
      ext->wait_time += g - r->ready;
      ext->arb_from = r->ready;
      ext->arb_wait = g - r->ready;
    }
  }
  st.write_bytes += r->p->get_data_length();
  ++st.write_bursts;
  // Posted: the response leaves once the controller holds the data.
  dev_respond(r, g + pipe_time_);
}

void DdrController::scheduled(const DdrTxn& t, const DramDevice::Plan& pl, int64_t cycle) {
  TimeSeries::poll(ft_.seconds(sc_core::sc_time_stamp()));
  DevReq* r = static_cast<DevReq*>(t.tag);
  const double busy = double(t.n) * (p_.timing.bl / 2) * period_ps_;
  busy_ps_ += busy;
  turnarounds_ = sched_->stats().switches;
  const sc_time end = cycle_time(pl.data_end);
  if (Timeline* tl = Timeline::active()) {
    // The data bus's beats of the burst, as busy_ps_ counts them.
    const double b0 = cycle_time(pl.data_start).to_seconds() * 1e6;
    tl->busy("DDR", "DDR utilisation %", b0, b0 + busy * 1e-6);
  }
  if (tracing_) {
    const sc_time now = sc_core::sc_time_stamp();
    const sc_time beg = cycle_time(pl.data_start);
    dram_free_ps_ = std::max(dram_free_ps_, ft_.seconds(end) * 1e12);
    dram_free_ = ft_.ps(dram_free_ps_);
    busy_on_ev_.notify(beg > now ? beg - now : SC_ZERO_TIME);
    busy_off_ev_.notify(end > now ? end - now : SC_ZERO_TIME);
  }
  if (!t.write) {
    AxiExt* ext = nullptr;
    r->p->get_extension(ext);
    PortStats& st = ps_[r->port];
    const sc_time dec = cycle_time(cycle);
    if (dec > r->arrival) {
      st.wait_cycles += static_cast<uint64_t>(ft_.seconds(dec - r->arrival) * 1e12 / period_ps_);
      if (ext) {
        ext->wait_time += dec - r->arrival;
        ext->arb_from = r->arrival;
        ext->arb_wait = dec - r->arrival;
      }
    }
    st.read_bytes += r->p->get_data_length();
    ++st.read_bursts;
    const sc_time& pipe = pipe_time_;
    // Read data leave through the controller's AXI port as they come from the PHY.
    const sc_time first = cycle_time(pl.data_start) + pipe;
    const sc_time start = std::max(port_rd_free_[r->port], first);
    port_rd_free_[r->port] = start + ft_.ps(r->bus_bytes * port_ps_per_byte_);
    dev_respond(r, std::max(end + pipe, port_rd_free_[r->port]));
  }
  req_free_.push_back(r);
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
    // The efficiency model moves reads and writes through one port channel; the device model
    // has one per direction.
    reg.derived(s + ".busy_share",
                [this, i] {
                  const double t = sc_core::sc_time_stamp().to_seconds() * 1e12;
                  const double b = p_.device ? double(std::max(ps_[i].read_bytes, ps_[i].write_bytes))
                                             : double(ps_[i].read_bytes + ps_[i].write_bytes);
                  return t > 0 ? b * port_ps_per_byte_ / t : 0.0;
                },
                "ratio", p_.device ? "busier direction's bytes / (port width x port clock x simulated time)"
                                   : "bytes / (port width x port clock x simulated time)");
  }
  reg.derived(pre + ".busy_cycles", [this] { return static_cast<double>(busy_cycles()); },
              "DRAM cycles", "cycles the DRAM data bus was transferring");
  reg.derived(pre + ".busy_time_us", [this] { return busy_ps_ / 1e6; }, "us",
              "time the DRAM data bus was transferring");
  reg.derived(pre + ".utilisation",
              [this] {
                double t = sc_core::sc_time_stamp().to_seconds() * 1e12;
                return t > 0 ? busy_ps_ / t : 0.0;
              },
              "ratio", "fraction of the elapsed time the data bus was busy");
  reg.derived(pre + ".peak_gbps", [this] { return p_.peak_bytes_per_s() / 1e9; }, "GB/s",
              "DRAM peak bandwidth (clock x 2 x width)");
  if (p_.device) {
    reg.derived(pre + ".limit_gbps",
                [this] { return p_.peak_bytes_per_s() * (1.0 - double(p_.timing.rfc) / p_.timing.refi) / 1e9; },
                "GB/s", "peak less the time refresh takes (tRFC / tREFI)");
  } else {
    reg.derived(pre + ".limit_gbps", [this] { return p_.peak_bytes_per_s() * p_.eff_seq_read / 1e9; },
                "GB/s", "sustainable limit for sequential reads (peak x efficiency)");
  }
  reg.counter(pre + ".errors", &errors_, "count", "accesses outside the DRAM");
  reg.counter(pre + ".turnarounds", &turnarounds_, "count", "read/write direction changes");
  if (p_.device) register_device_stats(reg, pre);
}

void DdrController::register_device_stats(StatsRegistry& reg, const std::string& pre) const {
  const DdrScheduler::Stats& st = sched_->stats();
  reg.counter(pre + ".row_hits", &st.hits, "count", "bursts whose row was open");
  reg.counter(pre + ".row_misses", &st.misses, "count", "bursts to a closed bank (ACT)");
  reg.counter(pre + ".row_conflicts", &st.conflicts, "count", "bursts to another row of an open bank (PRE + ACT)");
  reg.derived(pre + ".row_hit_rate",
              [&st] {
                double n = double(st.hits + st.misses + st.conflicts);
                return n > 0 ? st.hits / n : 0.0;
              },
              "ratio", "AXI bursts that found their row open");
  reg.counter(pre + ".refreshes", &st.refreshes, "count", "all-bank refreshes");
  reg.counter(pre + ".refresh_cycles", &st.refresh_cycles, "DRAM cycles",
              "time from each refresh being due to the banks being usable again, summed");
  reg.derived(pre + ".refresh_fraction",
              [this, &st] {
                double t = sc_core::sc_time_stamp().to_seconds() * 1e12 / period_ps_;
                return t > 0 ? std::min(1.0, st.refresh_cycles / t) : 0.0;
              },
              "ratio", "share of the elapsed time the banks were blocked by refresh");
  reg.counter(pre + ".data_cycles", &st.data_cycles, "DRAM cycles", "cycles the data bus carried data");
  static const char* cause_desc[DdrScheduler::kCauses] = {
      "DRAM clocks the data bus carried data",
      "DRAM clocks lost to row misses and conflicts: PRE/ACT timing (tRP, tRCD, tRAS, tRC, tRRD, tFAW)",
      "DRAM clocks lost to read/write turnarounds (tWTR, tRTW, the controller's change of direction)",
      "DRAM clocks lost to refresh (tRFC and the precharge before it)",
      "DRAM clocks with no request ready (the stores empty: the masters did not supply)",
      "DRAM clocks lost while the next request waited at the DDRI for room in its store",
      "DRAM clocks lost to other timing (tCCD, the commands planned ahead)"};
  for (unsigned k = 0; k < DdrScheduler::kCauses; ++k)
    reg.derived(pre + ".cycles." + DdrScheduler::cause_name(k),
                [this, k] { return double(sched_->cycle_breakdown(elapsed_cycles())[k]); }, "DRAM cycles",
                cause_desc[k] + std::string("; the ports.ddr.cycles.* causes sum to cycles.elapsed"));
  reg.derived(pre + ".cycles.elapsed", [this] { return double(elapsed_cycles()); }, "DRAM cycles",
              "DRAM clocks of the run (to the end of the last planned data if later)");
  reg.derived(pre + ".clock_cycles", [this] { return double(cycle_floor(sc_core::sc_time_stamp())); },
              "DRAM cycles", "DRAM clocks of simulated time so far (the time base of the *_queue_area means)");
  const auto& store = kStoreName;
  for (unsigned s = 0; s < 3; ++s) {
    reg.derived(pre + "." + store[s] + "_queue_area",
                [this, s] { return sched_->occupancy_area(s, cycle_floor(sc_core::sc_time_stamp())); },
                "bursts x DRAM cycles", "occupancy of this store integrated over time (mean = area / cycles)");
    reg.derived(pre + "." + store[s] + "_queue_mean",
                [this, s] {
                  double t = double(sched_->cycle());
                  return t > 0 ? sched_->stats().occ_area[s] / t : 0.0;
                },
                "bursts", "time-averaged occupancy of this transaction store (CAM)");
    reg.counter(pre + "." + store[s] + "_queue_max", &st.max_occ[s], "bursts", "highest occupancy of this store");
    reg.counter(pre + "." + store[s] + "_critical", &st.critical[s], "count", "times this store went critical (starved)");
  }
  reg.counter(pre + ".rd_queue_full_cycles", &st.rd_full_cycles, "DRAM cycles",
              "time a ready read waited for room in its read store");
  reg.counter(pre + ".wr_queue_full_cycles", &st.wr_full_cycles, "DRAM cycles",
              "time a ready write waited for room in the write store");
  auto lat = [&](const std::string& n, const LatHist& h, const std::string& what) {
    const double per = period_ps_;
    reg.derived(n + "_lat_min_ns", [&h] { return h.min_ps / 1e3; }, "ns", "lowest " + what + " latency");
    reg.derived(n + "_lat_mean_ns", [&h] { return h.n ? h.sum_ps / h.n / 1e3 : 0.0; }, "ns", "mean " + what + " latency");
    reg.derived(n + "_lat_p50_ns", [&h, per] { return h.quantile_ps(0.5, per) / 1e3; }, "ns",
                "median " + what + " latency (DRAM-clock bins)");
    reg.derived(n + "_lat_p99_ns", [&h, per] { return h.quantile_ps(0.99, per) / 1e3; }, "ns",
                "99th percentile " + what + " latency (DRAM-clock bins)");
    reg.derived(n + "_lat_max_ns", [&h] { return h.max_ps / 1e3; }, "ns", "highest " + what + " latency");
  };
  for (unsigned i = 0; i < kPorts; ++i) {
    const std::string s = pre + ".port" + std::to_string(i) + "_" + port_role(i);
    lat(s + ".rd", lat_port_[i * 2], "read (arrival at the controller to last data at its port)");
    lat(s + ".wr", lat_port_[i * 2 + 1], "write (arrival at the controller to its response)");
  }
  for (unsigned i = 0; i < kSources; ++i) {
    const std::string s = pre + ".master_" + source_name(i);
    lat(s + ".rd", lat_src_[i * 2], "read of this master at the controller");
    lat(s + ".wr", lat_src_[i * 2 + 1], "write of this master at the controller");
  }
}

}  // namespace zvp
