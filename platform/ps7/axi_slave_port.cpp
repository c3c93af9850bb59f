#include "axi_slave_port.h"

#include "platform/ps7/ddr_controller.h"
#include "platform/sim/timeline.h"
#include "platform/sc/vcd_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "platform/sim/config.h"
#include "platform/sim/stats.h"
#include "platform/sim/time_series.h"

namespace zvp {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

void SlavePortParams::read(Config& c, const std::string& s) {
  data_bits = static_cast<unsigned>(c.get_int(s + ".data_bits", data_bits, 32, 128, "AXI data width"));
  if (data_bits != 32 && data_bits != 64 && data_bits != 128)
    c.fail(s + ".data_bits", "accepted 32, 64 or 128");
  clock_mhz = c.get_double(s + ".clock_mhz", clock_mhz, 1, 400, "PL clock of the port interface");
  rd_accept = static_cast<unsigned>(c.get_int(s + ".rd_accept", rd_accept, 1, 64, "outstanding reads accepted"));
  wr_accept = static_cast<unsigned>(c.get_int(s + ".wr_accept", wr_accept, 1, 64, "outstanding writes accepted"));
  rd_fifo_beats = static_cast<unsigned>(c.get_int(s + ".rd_fifo_beats", rd_fifo_beats, 16, 1024,
                                                  "read data FIFO depth in beats"));
  wr_fifo_beats = static_cast<unsigned>(c.get_int(s + ".wr_fifo_beats", wr_fifo_beats, 16, 1024,
                                                  "write data FIFO depth in beats"));
  latency_cycles = static_cast<unsigned>(c.get_int(s + ".latency_cycles", latency_cycles, 0, 256,
                                                   "request path latency in port clocks"));
  resp_latency_cycles = static_cast<unsigned>(c.get_int(
      s + ".resp_latency_cycles", resp_latency_cycles, 0, 256, "response path latency in port clocks"));
  if (rd_fifo_beats < max_beats) c.fail(s + ".rd_fifo_beats", "must hold one maximum burst");
  if (wr_fifo_beats < max_beats) c.fail(s + ".wr_fifo_beats", "must hold one maximum burst");
}

AxiSlavePort::AxiSlavePort(sc_core::sc_module_name name, const SlavePortParams& p)
    : sc_module(name), s_axi("s_axi"), m_ddr("m_ddr"), p_(p) {
  period_ = sc_time(1e6 / p_.clock_mhz, sc_core::SC_PS);
  req_lat_ = period_ * double(p_.latency_cycles);
  resp_lat_ = period_ * double(p_.resp_latency_cycles);
  s_axi.register_nb_transport_fw(this, &AxiSlavePort::nb_fw);
  s_axi.register_b_transport(this, &AxiSlavePort::b_transport);
  m_ddr.register_nb_transport_bw(this, &AxiSlavePort::nb_bw);
  SC_METHOD(release_proc);
  sensitive << release_ev_;
  dont_initialize();
}

AxiSlavePort::~AxiSlavePort() = default;

template <typename F>
void AxiSlavePort::waves(tlm::tlm_generic_payload& p, F f) {
  if (wave_) f(*wave_);
  AxiExt* e = nullptr;
  p.get_extension(e);
  if (e && e->wave) f(*e->wave);
}

// The bursts in flight are few (acceptance limits them): a short list beats a hash map.
std::vector<std::pair<tlm::tlm_generic_payload*, sc_time>>::iterator AxiSlavePort::find_issued(
    tlm::tlm_generic_payload* p) {
  return std::find_if(issued_at_.begin(), issued_at_.end(), [p](const auto& e) { return e.first == p; });
}

void AxiSlavePort::set_issued(tlm::tlm_generic_payload* p, sc_time at) {
  auto it = find_issued(p);
  if (it != issued_at_.end()) it->second = at;
  else issued_at_.emplace_back(p, at);
}

bool AxiSlavePort::fits(bool write, unsigned beats) const {
  if (write) return wr_out_ < p_.wr_accept && wr_fifo_used_ + beats <= p_.wr_fifo_beats;
  return rd_out_ < p_.rd_accept && rd_fifo_used_ + beats <= p_.rd_fifo_beats;
}

// What axi_of() reads, without the copy: the payload's extension, or `d` made a single beat of
// the payload's length.
static const AxiExt& ext_of(const tlm::tlm_generic_payload& p, AxiExt& d) {
  AxiExt* e = nullptr;
  p.get_extension(e);
  if (e) return *e;
  d.beats = 1;
  d.beat_bytes = static_cast<uint16_t>(p.get_data_length());
  return d;
}

static std::string hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%08llx", static_cast<unsigned long long>(v));
  return b;
}

tlm::tlm_sync_enum AxiSlavePort::nb_fw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph,
                                       sc_time& d) {
  if (ph != tlm::BEGIN_REQ) return tlm::TLM_COMPLETED;
  const sc_time ts = sc_core::sc_time_stamp();
  sc_time up;
  if (!request(p, ts + d, ts, up)) return tlm::TLM_ACCEPTED;
  d = up - ts;  // relative to the caller's time
  ph = tlm::BEGIN_RESP;
  return tlm::TLM_COMPLETED;
}

bool AxiSlavePort::request(tlm::tlm_generic_payload& p, const sc_time& now, const sc_time& ts, sc_time& up) {
  AxiExt d;
  const AxiExt& a = ext_of(p, d);
  const uint64_t addr = p.get_address();
  const uint32_t len = p.get_data_length();
  const char* err = axi_burst_error(addr, len, a, p_.max_beats, p_.data_bits / 8);
  bool decerr = !err && (addr < p_.base || addr + len > p_.base + p_.size);
  if (err || decerr) {
    ++st_.errors;
    p.set_response_status(err ? tlm::TLM_GENERIC_ERROR_RESPONSE : tlm::TLM_ADDRESS_ERROR_RESPONSE);
    std::string msg = std::string(name()) + ": " + (p.is_write() ? "write" : "read") + " at " +
                      hex(addr) + " length " + std::to_string(len) + " beats " +
                      std::to_string(a.beats) + ": " +
                      (err ? err : "address outside the port's window (DECERR)");
    SC_REPORT_ERROR("zvp/axi_port", msg.c_str());
    up = now + period_ * double(p_.latency_cycles + p_.resp_latency_cycles);
    return true;
  }
  set_issued(&p, now);
  const bool w = p.is_write();
  apply_releases(ts);
  if (wave_) wave_->request(w, now, addr, a.beats, a.id);
  if ((w ? pend_wr_ : pend_rd_).empty() && fits(w, a.beats)) return forward(p, a.beats, now, ts, up);
  (w ? pend_wr_ : pend_rd_).push_back(Pending{&p, now});
  if (!releases_.empty()) release_ev_.notify(releases_.front().at - ts);
  return false;
}

bool AxiSlavePort::ahead_ok() const {
  return ddr_ && !tracing_ && !wave_ && !VcdWriter::active() && blocking_.empty() && pend_rd_.empty() &&
         pend_wr_.empty() && p_.latency_cycles > 0;
}

bool AxiSlavePort::ahead_accepts(const sc_time& at, unsigned beats) {
  apply_releases(at);
  return fits(false, beats) && fits(true, beats);
}

bool AxiSlavePort::ahead_request(tlm::tlm_generic_payload& p, const sc_time& at, sc_time& up) {
  ahead_ = true;
  const bool done = request(p, at, at, up);
  ahead_ = false;
  return done;
}

bool AxiSlavePort::forward(tlm::tlm_generic_payload& p, unsigned beats, sc_time arrival, const sc_time& ts,
                           sc_time& up) {
  const bool w = p.is_write();
  const sc_time& now = ts;
  sc_time delay;
  if (w) {
    ++wr_out_;
    wr_fifo_used_ += beats;
    // The PL moves the write beats into the FIFO at one beat per port clock.
    sc_time start = std::max(arrival, wr_chan_free_);
    wr_chan_free_ = start + beats_time(beats);
    delay = wr_chan_free_ - now + req_lat_;
    if (VcdWriter::active()) waves(p, [&](AxiWave& v) {
      v.accepted(true, arrival);
      v.data(true, start, wr_chan_free_);
    });
  } else {
    if (VcdWriter::active()) waves(p, [&](AxiWave& v) { v.accepted(false, arrival); });
    ++rd_out_;
    rd_fifo_used_ += beats;
    delay = arrival - now + req_lat_;
  }
  if (ahead_) {
    ddr_->ahead_queue(ddr_src_, p, now + delay);  // a latency > 0: never decided on arrival
    return false;
  }
  tlm::tlm_phase ph = tlm::BEGIN_REQ;
  if (m_ddr->nb_transport_fw(p, ph, delay) == tlm::TLM_COMPLETED) {
    up = on_ddr_done(p, now + delay, now);
    return true;
  }
  return false;
}

sc_time AxiSlavePort::on_ddr_done(tlm::tlm_generic_payload& p, const sc_time& ddr_done, const sc_time& now) {
  AxiExt d;
  const AxiExt& a = ext_of(p, d);
  sc_time done_at;
  if (p.is_write()) {
    done_at = ddr_done + resp_lat_;
    schedule_release(ddr_done, true, a.beats);
    if (VcdWriter::active()) waves(p, [&](AxiWave& v) { v.response(done_at); });
  } else {
    // Read beats leave the FIFO toward the PL at one per port clock.
    sc_time start = std::max(ddr_done, rd_chan_free_);
    rd_chan_free_ = start + beats_time(a.beats);
    done_at = rd_chan_free_ + resp_lat_;
    schedule_release(rd_chan_free_, false, a.beats);
    if (VcdWriter::active()) waves(p, [&](AxiWave& v) { v.data(false, start, rd_chan_free_); });
  }
  auto it = find_issued(&p);
  if (it != issued_at_.end()) {
    if (Timeline* tl = Timeline::active()) {
      if (tl_track_ == -2) {
        tl_track_ = tl->track("PS slave ports", std::string(name()) + " reads");
        tl_track_w_ = tl->track("PS slave ports", std::string(name()) + " writes");
      }
      char b[160];
      std::snprintf(b, sizeof b,
                    "{\"addr\":\"0x%08llx\",\"bytes\":%u,\"beats\":%u,\"id\":%u,\"master\":%d,\"wait_ns\":%.3f}",
                    static_cast<unsigned long long>(p.get_address()), p.get_data_length(), a.beats, a.id,
                    a.master, a.wait_time.to_seconds() * 1e9);
      const double t0 = it->second.to_seconds() * 1e6;
      tl->burst(p.is_write() ? tl_track_w_ : tl_track_, p.is_write(), t0, done_at.to_seconds() * 1e6 - t0,
                p.get_data_length(), a.arb_from.to_seconds() * 1e6, a.arb_wait.to_seconds() * 1e6, b);
    }
    const uint64_t lat = static_cast<uint64_t>((done_at - it->second) / period_);
    st_.latency_cycles_sum += lat;
    if (lat_n_ == 0 || lat < st_.latency_min) st_.latency_min = lat;
    if (lat_n_ == 0 || lat > st_.latency_max) st_.latency_max = lat;
    if (lat_hist_.empty()) lat_hist_.assign(kLatBins, 0);
    ++lat_hist_[std::min<uint64_t>(lat, kLatBins - 1)];
    ++lat_n_;
    *it = issued_at_.back();
    issued_at_.pop_back();
  }
  TimeSeries::poll(ft_.seconds(now));
  if (p.is_write()) {
    st_.write_bytes += p.get_data_length();
    ++st_.write_bursts;
  } else {
    st_.read_bytes += p.get_data_length();
    ++st_.read_bursts;
  }
  return done_at;
}

tlm::tlm_sync_enum AxiSlavePort::nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph,
                                       sc_time& d) {
  if (ph != tlm::BEGIN_RESP) return tlm::TLM_ACCEPTED;
  const sc_time now = sc_core::sc_time_stamp();
  sc_time done_at = on_ddr_done(p, now + d, now);
  respond(p, done_at - now);
  return tlm::TLM_COMPLETED;
}

void AxiSlavePort::respond(tlm::tlm_generic_payload& p, sc_time delay) {
  auto it = blocking_.empty() ? blocking_.end() : blocking_.find(&p);
  if (it != blocking_.end()) {
    it->second->delay = delay;
    it->second->ev.notify(SC_ZERO_TIME);
    return;
  }
  tlm::tlm_phase ph = tlm::BEGIN_RESP;
  s_axi->nb_transport_bw(p, ph, delay);
}

// Acceptance slots and FIFO space come back at their release times. Only a waiting burst (or
// a waveform of the counts) needs a wake at those times; otherwise they are applied when the
// next burst arrives.
bool AxiSlavePort::release_wake_needed() const {
  return tracing_ || !pend_rd_.empty() || !pend_wr_.empty();
}

void AxiSlavePort::schedule_release(sc_time at, bool write, unsigned beats) {
  releases_.push_back(Release{at, write, beats});
  std::push_heap(releases_.begin(), releases_.end(),
                 [](const Release& a, const Release& b) { return a.at > b.at; });
  if (release_wake_needed()) release_ev_.notify(at - sc_core::sc_time_stamp());
}

void AxiSlavePort::apply_releases(sc_time now) {
  auto cmp = [](const Release& a, const Release& b) { return a.at > b.at; };
  while (!releases_.empty() && releases_.front().at <= now) {
    Release r = releases_.front();
    std::pop_heap(releases_.begin(), releases_.end(), cmp);
    releases_.pop_back();
    if (r.write) {
      --wr_out_;
      wr_fifo_used_ -= r.beats;
    } else {
      --rd_out_;
      rd_fifo_used_ -= r.beats;
    }
  }
}

void AxiSlavePort::release_proc() {
  const sc_time now = sc_core::sc_time_stamp();
  apply_releases(now);
  // Admit waiting bursts in order.
  for (bool w : {false, true}) {
    auto& q = w ? pend_wr_ : pend_rd_;
    while (!q.empty() && fits(w, axi_of(*q.front().p).beats)) {
      Pending pd = q.front();
      q.pop_front();
      // A burst may have been queued with an arrival still ahead of now (path latency in
      // front of the port): it then waited for nothing.
      const sc_time start = std::max(now, pd.arrival);
      if (start > pd.arrival) {
        st_.stall_cycles += static_cast<uint64_t>((start - pd.arrival) / period_);
        AxiExt* e = nullptr;
        pd.p->get_extension(e);
        if (e) e->wait_time += start - pd.arrival;
      }
      sc_time up;
      if (forward(*pd.p, axi_of(*pd.p).beats, start, now, up)) respond(*pd.p, up - now);
    }
  }
  if (!releases_.empty() && release_wake_needed()) release_ev_.notify(releases_.front().at - now);
}

void AxiSlavePort::b_transport(tlm::tlm_generic_payload& p, sc_time& d) {
  if (d != SC_ZERO_TIME) {
    wait(d);
    d = SC_ZERO_TIME;
  }
  Waiter w;
  blocking_[&p] = &w;
  tlm::tlm_phase ph = tlm::BEGIN_REQ;
  sc_time delay = SC_ZERO_TIME;
  if (nb_fw(p, ph, delay) == tlm::TLM_COMPLETED) {
    blocking_.erase(&p);
    wait(delay);
    return;
  }
  wait(w.ev);
  blocking_.erase(&p);
  wait(w.delay);
}

void AxiSlavePort::trace(sc_core::sc_trace_file* tf) {
  // Plain members traced by reference: the VCD samples them at the end of every time step.
  sc_core::sc_trace(tf, rd_out_, std::string(name()) + ".rd_outstanding");
  sc_core::sc_trace(tf, wr_out_, std::string(name()) + ".wr_outstanding");
  tracing_ = true;
  if (auto* w = dynamic_cast<VcdWriter*>(tf)) wave_ = std::make_unique<AxiWave>(*w, name(), period_);
}

double AxiSlavePort::latency_quantile(double q) const {
  if (lat_n_ == 0) return 0;
  const uint64_t want = std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * double(lat_n_))));
  uint64_t seen = 0;
  for (size_t b = 0; b + 1 < lat_hist_.size(); ++b) {
    seen += lat_hist_[b];
    if (seen >= want) return double(b);
  }
  return double(st_.latency_max);
}

void AxiSlavePort::register_stats(StatsRegistry& reg, const std::string& pre) const {
  reg.counter(pre + ".read_bytes", &st_.read_bytes, "B", "bytes read by PL masters");
  reg.counter(pre + ".write_bytes", &st_.write_bytes, "B", "bytes written by PL masters");
  reg.counter(pre + ".read_bursts", &st_.read_bursts, "bursts", "read bursts");
  reg.counter(pre + ".write_bursts", &st_.write_bursts, "bursts", "write bursts");
  reg.counter(pre + ".stall_cycles", &st_.stall_cycles, "cycles",
              "port clocks bursts waited for acceptance or FIFO space");
  reg.counter(pre + ".errors", &st_.errors, "count", "bursts answered with an error");
  reg.derived(pre + ".avg_latency_cycles",
              [this] {
                uint64_t n = st_.read_bursts + st_.write_bursts;
                return n ? double(st_.latency_cycles_sum) / double(n) : 0.0;
              },
              "cycles", "mean request-to-response time in port clocks");
  reg.derived(pre + ".latency_min_cycles", [this] { return double(st_.latency_min); }, "cycles",
              "shortest request-to-response time of a burst, port clocks");
  reg.derived(pre + ".latency_p50_cycles", [this] { return latency_quantile(0.5); }, "cycles",
              "median request-to-response time of a burst, port clocks");
  reg.derived(pre + ".latency_p99_cycles", [this] { return latency_quantile(0.99); }, "cycles",
              "99th percentile of the request-to-response time of a burst, port clocks");
  reg.derived(pre + ".latency_max_cycles", [this] { return double(st_.latency_max); }, "cycles",
              "longest request-to-response time of a burst, port clocks");
  // The port moves one beat per clock in each direction: the busier channel's share of the run.
  for (const bool w : {false, true})
    reg.derived(pre + (w ? ".write_busy_share" : ".read_busy_share"),
                [this, w] {
                  const double t = sc_core::sc_time_stamp().to_seconds();
                  const double cap = t * p_.clock_mhz * 1e6 * p_.data_bits / 8.0;
                  return cap > 0 ? double(w ? st_.write_bytes : st_.read_bytes) / cap : 0.0;
                },
                "ratio", std::string(w ? "write" : "read") +
                             " channel: bytes / (data width x port clock x simulated time)");
  reg.derived(pre + ".read_gbps",
              [this] {
                double t = sc_core::sc_time_stamp().to_seconds();
                return t > 0 ? st_.read_bytes / t / 1e9 : 0.0;
              },
              "GB/s", "read bandwidth over the simulated time");
  reg.derived(pre + ".write_gbps",
              [this] {
                double t = sc_core::sc_time_stamp().to_seconds();
                return t > 0 ? st_.write_bytes / t / 1e9 : 0.0;
              },
              "GB/s", "write bandwidth over the simulated time");
}

}  // namespace zvp
