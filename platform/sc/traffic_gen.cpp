#include "traffic_gen.h"

#include <algorithm>
#include <cmath>

#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

void TrafficParams::read(Config& c, const std::string& s, bool default_enable) {
  enable = c.get_bool(s + ".enable", default_enable, "run this traffic generator");
  pattern = c.get_string(s + ".pattern", pattern, {"sequential", "random"}, "address pattern");
  read_fraction = c.get_double(s + ".read_fraction", read_fraction, 0, 1, "share of read bursts");
  burst_beats = static_cast<unsigned>(c.get_int(s + ".burst_beats", burst_beats, 1, 256, "beats per burst"));
  beat_bytes = static_cast<unsigned>(c.get_int(s + ".beat_bytes", beat_bytes, 1, 64, "bytes per beat"));
  if (beat_bytes & (beat_bytes - 1)) c.fail(s + ".beat_bytes", "accepted a power of two 1..64");
  outstanding = static_cast<unsigned>(c.get_int(s + ".outstanding", outstanding, 1, 64,
                                                "bursts in flight at most"));
  clock_mhz = c.get_double(s + ".clock_mhz", clock_mhz, 1, 1000, "master clock");
  rate_mbps = c.get_double(s + ".rate_mbps", rate_mbps, 0, 100000, "demand in MB/s (0 = unlimited)");
  base = static_cast<uint64_t>(c.get_addr(s + ".base", static_cast<int64_t>(base), 0, 0xFFFFFFFFll, "first address"));
  region_bytes = static_cast<uint64_t>(c.get_int(s + ".region_kb", static_cast<int64_t>(region_bytes >> 10),
                                                 4, 1 << 22, "address region size in KiB")) << 10;
  total_bytes = static_cast<uint64_t>(c.get_int(s + ".total_kb", static_cast<int64_t>(total_bytes >> 10),
                                                1, 1ll << 32, "bytes to move in KiB")) << 10;
  seed = static_cast<uint32_t>(c.get_int(s + ".seed", seed, 0, 0xFFFFFFFFll, "random seed"));
  if ((base & 0xFFF) != 0) c.fail(s + ".base", "must be 4 KiB aligned");
  uint64_t burst = uint64_t(burst_beats) * beat_bytes;
  if (burst > 4096) c.fail(s + ".burst_beats", "burst_beats x beat_bytes must be at most 4096");
  if (region_bytes % burst) c.fail(s + ".region_kb", "must be a multiple of the burst size");
}

TrafficGen::TrafficGen(sc_core::sc_module_name name, const TrafficParams& p, int master_id)
    : sc_module(name), m_axi("m_axi"), p_(p), master_(master_id), slots_(p.outstanding),
      rng_(p.seed) {
  m_axi.register_nb_transport_bw(this, &TrafficGen::nb_bw);
  const unsigned burst = p_.burst_beats * p_.beat_bytes;
  for (auto& s : slots_) {
    s.buf.assign(burst, 0);
    s.ext = new AxiExt;
    s.p.set_extension(s.ext);  // owned by the payload
    s.p.set_data_ptr(s.buf.data());
    s.p.set_data_length(burst);
    s.p.set_streaming_width(burst);
    s.p.set_byte_enable_ptr(nullptr);
  }
  if (p_.enable) SC_THREAD(run);
}

void TrafficGen::complete_at(Slot* s, sc_time at) {
  done_heap_.emplace_back(at, s);
  auto cmp = [](const auto& a, const auto& b) { return a.first > b.first; };
  std::push_heap(done_heap_.begin(), done_heap_.end(), cmp);
  const sc_time now = sc_core::sc_time_stamp();
  // The blocked time is counted in pieces cut at every response.
  if (waiting_ && wait_blocked_) {
    blocked_ps += ps_between(wait_from_, now);
    wait_from_ = now;
  }
  // One wake at the earliest completion (an earlier pending notification stays).
  wake_ev_.notify(at > now ? at - now : SC_ZERO_TIME);
}

uint64_t TrafficGen::ps_between(sc_time from, sc_time to) const {
  return static_cast<uint64_t>(ft_.seconds(to - from) * 1e12 + 0.5);
}

void TrafficGen::retire(Slot* s) {
  sc_time now = sc_core::sc_time_stamp();
  uint64_t lat = ps_between(s->issued, now);
  latency_ps_sum += lat;
  latency_ps_min = std::min(latency_ps_min, lat);
  latency_ps_max = std::max(latency_ps_max, lat);
  wait_ps += static_cast<uint64_t>(ft_.seconds(s->ext->wait_time) * 1e12 + 0.5);
  if (s->p.get_response_status() != tlm::TLM_OK_RESPONSE) ++errors;
  else bytes_ += s->p.get_data_length();
  s->busy = false;
  --in_flight_;
}

tlm::tlm_sync_enum TrafficGen::nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_time& d) {
  if (ph == tlm::BEGIN_RESP) {
    for (auto& s : slots_)
      if (&s.p == &p) {
        complete_at(&s, sc_core::sc_time_stamp() + d);
        break;
      }
  }
  return tlm::TLM_COMPLETED;
}

void TrafficGen::run() {
  const sc_time period(1e6 / p_.clock_mhz, sc_core::SC_PS);
  const uint64_t burst = uint64_t(p_.burst_beats) * p_.beat_bytes;
  const uint64_t region_bursts = p_.region_bytes / burst;
  std::uniform_real_distribution<double> u01(0, 1);
  std::uniform_int_distribution<uint64_t> ub(0, region_bursts - 1);
  const bool random = p_.pattern == "random";
  // The draw of the read/write choice decides nothing when every burst is a read (or a write);
  // a sequential pattern makes no other draw, so it is left out then.
  const bool mixed = random || (p_.read_fraction > 0 && p_.read_fraction < 1);
  auto cmp = [](const auto& a, const auto& b) { return a.first > b.first; };
  sc_time next_issue = sc_core::sc_time_stamp();
  const sc_time per_burst_rate =
      p_.rate_mbps > 0 ? sc_time(burst / (p_.rate_mbps * 1e6), sc_core::SC_SEC) : SC_ZERO_TIME;
  while (true) {
    sc_time now = sc_core::sc_time_stamp();
    while (!done_heap_.empty() && done_heap_.front().first <= now) {
      Slot* s = done_heap_.front().second;
      std::pop_heap(done_heap_.begin(), done_heap_.end(), cmp);
      done_heap_.pop_back();
      retire(s);
    }
    if (issued_bytes_ >= p_.total_bytes && in_flight_ == 0) break;
    bool can_issue = issued_bytes_ < p_.total_bytes && in_flight_ < p_.outstanding;
    if (can_issue && now >= next_issue) {
      Slot* s = nullptr;
      for (auto& x : slots_)
        if (!x.busy) {
          s = &x;
          break;
        }
      uint64_t off = random ? ub(rng_) * burst : seq_addr_;
      seq_addr_ = (seq_addr_ + burst) % (region_bursts * burst);
      bool write = mixed ? u01(rng_) >= p_.read_fraction : p_.read_fraction == 0;
      s->p.set_address(p_.base + off);
      s->p.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
      s->p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      s->ext->beats = static_cast<uint16_t>(p_.burst_beats);
      s->ext->beat_bytes = static_cast<uint16_t>(p_.beat_bytes);
      s->ext->burst = 1;
      s->ext->id = 0;
      s->ext->master = master_;
      s->ext->wait_time = SC_ZERO_TIME;
      s->busy = true;
      s->issued = now;
      ++in_flight_;
      ++bursts;
      ++(write ? write_bursts : read_bursts);
      issued_bytes_ += burst;
      next_issue = now + std::max(period, per_burst_rate);
      tlm::tlm_phase ph = tlm::BEGIN_REQ;
      sc_time d = SC_ZERO_TIME;
      if (m_axi->nb_transport_fw(s->p, ph, d) == tlm::TLM_COMPLETED) complete_at(s, now + d);
      continue;
    }
    // Sleep until the next completion, the next issue slot, or an earlier completion that a
    // response announces (complete_at).
    bool have = false;
    sc_time wake;
    if (!done_heap_.empty()) {
      wake = done_heap_.front().first;
      have = true;
    }
    if (can_issue && (!have || next_issue < wake)) {
      wake = next_issue;
      have = true;
    }
    if (have) wake_ev_.notify(wake - now);
    waiting_ = true;
    wait_blocked_ = issued_bytes_ < p_.total_bytes && in_flight_ >= p_.outstanding;
    wait_from_ = now;
    wait(wake_ev_);
    waiting_ = false;
    if (wait_blocked_) blocked_ps += ps_between(wait_from_, sc_core::sc_time_stamp());
  }
  done_ = true;
  finish_ = sc_core::sc_time_stamp();
  done_ev_.notify(SC_ZERO_TIME);
}

void TrafficGen::register_stats(StatsRegistry& reg, const std::string& pre) const {
  reg.derived(pre + ".bytes", [this] { return double(bytes_); }, "B", "bytes moved");
  reg.counter(pre + ".bursts", &bursts, "bursts", "bursts issued");
  reg.counter(pre + ".errors", &errors, "count", "bursts answered with an error");
  reg.derived(pre + ".gbps",
              [this] {
                double t = (done_ ? finish_ : sc_core::sc_time_stamp()).to_seconds();
                return t > 0 ? bytes_ / t / 1e9 : 0.0;
              },
              "GB/s", "bytes moved / time to finish");
  reg.derived(pre + ".avg_latency_ns",
              [this] { return bursts ? latency_ps_sum / 1000.0 / double(bursts) : 0.0; }, "ns",
              "mean burst latency, issue to last beat / write response");
  reg.derived(pre + ".min_latency_ns",
              [this] { return bursts ? latency_ps_min / 1000.0 : 0.0; }, "ns", "lowest burst latency");
  reg.derived(pre + ".max_latency_ns", [this] { return latency_ps_max / 1000.0; }, "ns",
              "highest burst latency");
  reg.derived(pre + ".stall_cycles",
              [this] { return std::floor(double(blocked_ps) / (1e6 / p_.clock_mhz)); }, "cycles",
              "master clocks it could not issue because all its outstanding slots were in flight");
  reg.derived(pre + ".path_wait_cycles",
              [this] { return std::floor(double(wait_ps) / (1e6 / p_.clock_mhz)); }, "cycles",
              "time its bursts queued for port acceptance and DDR arbitration, summed over bursts");
  reg.derived(pre + ".finish_us", [this] { return finish_.to_seconds() * 1e6; }, "us",
              "time the last burst completed");
}

}  // namespace zvp
