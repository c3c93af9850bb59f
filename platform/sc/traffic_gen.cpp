#include "traffic_gen.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "platform/ps7/axi_slave_port.h"
#include "platform/ps7/ddr_controller.h"
#include "platform/sc/scenario.h"
#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

// The masters of one DDR controller that run ahead of the kernel together.
struct TrafficGen::Group {
  DdrController* ddr = nullptr;
  std::vector<TrafficGen*> members;
  std::array<TrafficGen*, DdrController::kSources> by_src{};
  unsigned srcs = 0;
  bool running = false;
  int rate_shared = -1;  // a rate-limited master shares a controller port (-1: not known yet)
  sc_time never = sc_core::sc_max_time();
  TrafficGen* first = nullptr;  // the member next() found, or none: the arbiter's decision
  void run_ahead();
  // The group's next activity, at t: false if none, or if it is one the kernel must take (two
  // masters of one controller port at one instant, a master's last activation, a burst its
  // port would not accept at once).
  bool next(sc_time& t);
  // Takes it.
  void step(const sc_time& t);
};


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
  ahead = c.get_bool(s + ".ahead", ahead,
                     "alone on its PS port: simulated ahead of the kernel together with the other such "
                     "masters of the DDR controller while no other process acts (same results)");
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

void TrafficGen::complete_at(Slot* s, const sc_time& at, const sc_time& now) {
  done_heap_.emplace_back(at, s);
  auto cmp = [](const auto& a, const auto& b) { return a.first > b.first; };
  std::push_heap(done_heap_.begin(), done_heap_.end(), cmp);
  // The blocked time is counted in pieces cut at every response.
  if (waiting_ && wait_blocked_) {
    blocked_ps += ps_between(wait_from_, now);
    wait_from_ = now;
  }
  // One wake at the earliest completion (an earlier pending notification stays).
  if (!have_wake_ || at < wake_at_) {
    wake_at_ = at;
    have_wake_ = true;
  }
  if (!group_ || !group_->running) wake_ev_.notify(at > now ? at - now : SC_ZERO_TIME);
}

uint64_t TrafficGen::ps_between(sc_time from, sc_time to) const {
  return static_cast<uint64_t>(ft_.seconds(to - from) * 1e12 + 0.5);
}

void TrafficGen::retire(Slot* s, const sc_time& now) {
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

TrafficGen::Slot* TrafficGen::slot_of(const tlm::tlm_generic_payload* p) {
  for (auto& s : slots_)
    if (&s.p == p) return &s;
  return nullptr;
}

tlm::tlm_sync_enum TrafficGen::nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_time& d) {
  if (ph == tlm::BEGIN_RESP)
    if (Slot* s = slot_of(&p)) {
      const sc_time now = sc_core::sc_time_stamp();
      complete_at(s, now + d, now);
    }
  return tlm::TLM_COMPLETED;
}

void TrafficGen::issue(const sc_time& now) {
  Slot* s = nullptr;
  for (auto& x : slots_)
    if (!x.busy) {
      s = &x;
      break;
    }
  // The draw of the read/write choice decides nothing when every burst is a read (or a write);
  // a sequential pattern makes no other draw, so it is left out then.
  std::uniform_real_distribution<double> u01(0, 1);
  std::uniform_int_distribution<uint64_t> ub(0, region_bursts_ - 1);
  uint64_t off = random_ ? ub(rng_) * burst_ : seq_addr_;
  seq_addr_ = (seq_addr_ + burst_) % (region_bursts_ * burst_);
  bool write = mixed_ ? u01(rng_) >= p_.read_fraction : p_.read_fraction == 0;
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
  issued_bytes_ += burst_;
  next_issue_ = now + step_;
  if (group_ && group_->running) {
    sc_time up;
    if (port_->ahead_request(s->p, now, up)) complete_at(s, up, now);
    return;
  }
  tlm::tlm_phase ph = tlm::BEGIN_REQ;
  sc_time d = SC_ZERO_TIME;
  if (m_axi->nb_transport_fw(s->p, ph, d) == tlm::TLM_COMPLETED) complete_at(s, now + d, now);
}

bool TrafficGen::activate(const sc_time& now) {
  if (waiting_) {
    waiting_ = false;
    if (wait_blocked_) blocked_ps += ps_between(wait_from_, now);
  }
  started_ = true;
  auto cmp = [](const auto& a, const auto& b) { return a.first > b.first; };
  while (true) {
    while (!done_heap_.empty() && done_heap_.front().first <= now) {
      Slot* s = done_heap_.front().second;
      std::pop_heap(done_heap_.begin(), done_heap_.end(), cmp);
      done_heap_.pop_back();
      retire(s, now);
    }
    if (issued_bytes_ >= p_.total_bytes && in_flight_ == 0) return true;
    bool can_issue = issued_bytes_ < p_.total_bytes && in_flight_ < p_.outstanding;
    if (can_issue && now >= next_issue_) {
      issue(now);
      continue;
    }
    // Sleep until the next completion, the next issue slot, or an earlier completion that a
    // response announces (complete_at).
    have_wake_ = false;
    if (!done_heap_.empty()) {
      wake_at_ = done_heap_.front().first;
      have_wake_ = true;
    }
    if (can_issue && (!have_wake_ || next_issue_ < wake_at_)) {
      wake_at_ = next_issue_;
      have_wake_ = true;
    }
    waiting_ = true;
    wait_blocked_ = issued_bytes_ < p_.total_bytes && in_flight_ >= p_.outstanding;
    wait_from_ = now;
    return false;
  }
}

bool TrafficGen::finishes_at(const sc_time& at) const {
  if (issued_bytes_ < p_.total_bytes || done_heap_.size() < in_flight_) return false;
  for (const auto& d : done_heap_)
    if (d.first > at) return false;
  return true;
}

void TrafficGen::run() {
  const sc_time period(1e6 / p_.clock_mhz, sc_core::SC_PS);
  burst_ = uint64_t(p_.burst_beats) * p_.beat_bytes;
  region_bursts_ = p_.region_bytes / burst_;
  random_ = p_.pattern == "random";
  mixed_ = random_ || (p_.read_fraction > 0 && p_.read_fraction < 1);
  next_issue_ = sc_core::sc_time_stamp();
  const sc_time per_burst_rate =
      p_.rate_mbps > 0 ? sc_time(burst_ / (p_.rate_mbps * 1e6), sc_core::SC_SEC) : SC_ZERO_TIME;
  step_ = std::max(period, per_burst_rate);
  while (true) {
    const sc_time now = sc_core::sc_time_stamp();
    if (activate(now)) break;
    if (have_wake_) wake_ev_.notify(wake_at_ - now);
    if (group_ && p_.ahead) group_->run_ahead();
    wait(wake_ev_);
  }
  done_ = true;
  finish_ = sc_core::sc_time_stamp();
  done_ev_.notify(SC_ZERO_TIME);
}

// ---- The masters of one DDR controller ahead of the kernel --------------------------------

void TrafficGen::set_ps_port(AxiSlavePort& port) {
  if (!p_.enable || !port.ddr()) return;
  // One group per controller, shared by its masters (and gone with them).
  static std::map<DdrController*, std::weak_ptr<Group>> groups;
  std::shared_ptr<Group> g = groups[port.ddr()].lock();
  if (!g) {
    g = std::make_shared<Group>();
    g->ddr = port.ddr();
    groups[port.ddr()] = g;
  }
  port_ = &port;
  ddr_port_ = DdrController::port_of(port.ddr_source());
  group_ = g;
  g->members.push_back(this);
  g->by_src[port.ddr_source()] = this;
  g->srcs |= 1u << port.ddr_source();
}

// Ahead of the kernel: no other process acts before the kernel's next pending activity, so up
// to then the controller and the ports see only these masters, and their activations and the
// arbiter's decisions can be taken in time order here, at the times their processes would take
// them. At one instant the order of a decision and an activation does not matter (a decision
// answers after its instant, a request reaches the controller after its instant: each port's
// request path has a latency); two activations of masters sharing a controller port at one
// instant could queue two requests arriving together in the kernel's order of its processes,
// so they are left to the kernel, as are a master's last activation, a burst its port would not
// accept at once and whatever falls at or after the next activity of another process.
void TrafficGen::Group::run_ahead() {
  if (rate_shared < 0) {
    // Rate-limited masters issue on a fixed grid: two of one controller port meet at one
    // instant again and again, and each such instant is the kernel's to take.
    rate_shared = 0;
    for (TrafficGen* a : members)
      for (TrafficGen* b : members)
        if (a != b && a->ddr_port_ == b->ddr_port_ && a->p_.rate_mbps > 0) rate_shared = 1;
  }
  if (rate_shared || sc_core::sc_pending_activity_at_current_time()) return;
  for (TrafficGen* m : members)
    if (!m->done_ && (!m->started_ || !m->p_.ahead || !m->port_->ahead_ok())) return;
  // The kernel's events are left alone unless the first activity can be taken here.
  sc_time t;
  if (!next(t) || !ddr->ahead_begin(srcs)) return;
  for (TrafficGen* m : members) m->wake_ev_.cancel();  // set again below
  running = true;
  const sc_time now = sc_core::sc_time_stamp();
  const sc_time until =
      std::min(now + sc_core::sc_time_to_pending_activity(sc_core::sc_get_curr_simcontext()), run_limit());
  if (t < until)
    do step(t);
    while (next(t) && t < until);
  running = false;
  ddr->ahead_end();
  for (TrafficGen* m : members)
    if (!m->done_ && m->have_wake_) m->wake_ev_.notify(m->wake_at_ > now ? m->wake_at_ - now : SC_ZERO_TIME);
}

bool TrafficGen::Group::next(sc_time& t) {
  t = ddr->ahead_next_serve();
  first = nullptr;
  for (TrafficGen* m : members)
    if (!m->done_ && m->have_wake_ && m->wake_at_ < t) {
      t = m->wake_at_;
      first = m;
    }
  if (!first) return t != never;
  TrafficGen* g = first;
  for (TrafficGen* h : members)
    if (h != g && h->ddr_port_ == g->ddr_port_ && !h->done_ && h->have_wake_ && h->wake_at_ == t) return false;
  return !g->finishes_at(t) && g->port_->ahead_accepts(t, g->p_.burst_beats);
}

void TrafficGen::Group::step(const sc_time& t) {
  if (TrafficGen* g = first) {
    g->activate(t);
    ++g->activations_ahead;
    return;
  }
  const DdrController::Served s = ddr->ahead_take(t);
  TrafficGen* m = by_src[s.src];
  const sc_time up = m->port_->ahead_done(*s.p, s.done, t);
  m->complete_at(m->slot_of(s.p), up, t);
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
