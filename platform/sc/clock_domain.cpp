#include "clock_domain.h"

#include <algorithm>
#include <cmath>

#include "platform/sc/vcd_writer.h"
#include "platform/sim/stats.h"
#include "platform/sim/timeline.h"

namespace zvp {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

namespace {
// The domains of this elaboration, for end_of_run().
std::vector<ClockDomain*>& all_domains() {
  static std::vector<ClockDomain*> v;
  return v;
}
}  // namespace

TlmMasterPort::TlmMasterPort(sc_core::sc_module_name name, ClockDomain& dom,
                             unsigned max_outstanding, int master_id)
    : sc_module(name), m_axi("m_axi"), dom_(dom), max_out_(max_outstanding), master_(master_id) {
  m_axi.register_nb_transport_bw(this, &TlmMasterPort::nb_bw);
  poll_from_ = kNever;  // nothing decided yet
  for (unsigned i = 0; i < max_out_; ++i) {
    slots_.push_back(std::make_unique<Slot>());
    Slot* s = slots_.back().get();
    s->ext = new AxiExt;
    s->p.set_extension(s->ext);  // owned by the payload
    free_.push_back(s);
  }
}

TlmMasterPort::~TlmMasterPort() = default;

void TlmMasterPort::trace_channels() {
  if (VcdWriter* w = VcdWriter::active())
    if (!wave_) wave_ = std::make_unique<AxiWave>(*w, name(), dom_.period());
}

void TlmMasterPort::issue(BusRequest* r, uint64_t cycle) {
  if (free_.empty()) return;  // a core must check can_issue(); the request is dropped otherwise
  Slot* s = free_.back();
  free_.pop_back();
  s->req = r;
  s->decided = false;
  r->issue_cycle = cycle;
  tlm::tlm_generic_payload& p = s->p;
  p.set_address(r->addr);
  p.set_command(r->write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
  p.set_data_ptr(r->data);
  p.set_data_length(r->len);
  p.set_streaming_width(r->len);
  p.set_byte_enable_ptr(nullptr);
  p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  s->ext->beats = static_cast<uint16_t>(r->beats);
  s->ext->beat_bytes = static_cast<uint16_t>(r->beat_bytes);
  s->ext->burst = static_cast<uint8_t>(r->burst);
  s->ext->id = r->id;
  s->ext->master = master_;
  s->ext->wait_time = SC_ZERO_TIME;
  s->ext->arb_wait = SC_ZERO_TIME;
  s->ext->wave = wave_.get();
  unsent_.push_back(s);
  dom_.add_unsent(1);
  ++outstanding_;
  ++bursts;
}

void TlmMasterPort::send_all() {
  const sc_time now = sc_core::sc_time_stamp();
  while (!unsent_.empty()) {
    Slot* s = unsent_.front();
    unsent_.pop_front();
    dom_.add_unsent(-1);
    tlm::tlm_phase ph = tlm::BEGIN_REQ;
    sc_time d = SC_ZERO_TIME;
    ++undecided_;
    s->sent = now;
    if (wave_) wave_->request(s->req->write, now, s->req->addr, s->req->beats, s->req->id);
    if (m_axi->nb_transport_fw(s->p, ph, d) == tlm::TLM_COMPLETED) decided(s, now + d);
  }
}

tlm::tlm_sync_enum TlmMasterPort::nb_bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph,
                                        sc_time& d) {
  if (ph != tlm::BEGIN_RESP) return tlm::TLM_ACCEPTED;
  for (auto& s : slots_)
    if (&s->p == &p && s->req && !s->decided) {
      decided(s.get(), sc_core::sc_time_stamp() + d);
      break;
    }
  return tlm::TLM_COMPLETED;
}

void TlmMasterPort::decided(Slot* s, sc_time done_at) {
  s->decided = true;
  --undecided_;
  BusRequest* r = s->req;
  switch (s->p.get_response_status()) {
    case tlm::TLM_OK_RESPONSE: r->resp = BusResp::Okay; break;
    case tlm::TLM_ADDRESS_ERROR_RESPONSE: r->resp = BusResp::DecErr; break;
    default: r->resp = BusResp::SlvErr; break;
  }
  if (r->resp != BusResp::Okay) ++errors;
  else bytes += r->len;
  r->done_cycle = std::max(dom_.cycle_at(done_at), r->issue_cycle + 1);
  if (Timeline* tl = Timeline::active()) {
    // The burst from the master's side: address out to the last beat / the response in, with
    // the DDR arbitration wait nested in it.
    if (tl_r_ == -2) {
      tl_r_ = tl->track("AXI masters", std::string(name()) + " reads");
      tl_w_ = tl->track("AXI masters", std::string(name()) + " writes");
    }
    char b[176];
    std::snprintf(b, sizeof b, "{\"addr\":\"0x%08llx\",\"bytes\":%u,\"beats\":%u,\"id\":%u,\"wait_ns\":%.3f}",
                  static_cast<unsigned long long>(r->addr), r->len, r->beats, r->id,
                  s->ext->wait_time.to_seconds() * 1e9);
    const double t0 = s->sent.to_seconds() * 1e6;
    tl->burst(r->write ? tl_w_ : tl_r_, r->write, t0, done_at.to_seconds() * 1e6 - t0, r->len,
              s->ext->arb_from.to_seconds() * 1e6, s->ext->arb_wait.to_seconds() * 1e6, b);
  }
  auto it = std::upper_bound(done_.begin(), done_.end(), r->done_cycle,
                             [](uint64_t c, const Slot* x) { return c < x->req->done_cycle; });
  done_.insert(it, s);
  poll_from_ = done_.front()->req->done_cycle;
}

BusRequest* TlmMasterPort::poll(uint64_t cycle) {
  if (done_.empty() || done_.front()->req->done_cycle > cycle) return nullptr;
  Slot* s = done_.front();
  done_.erase(done_.begin());
  poll_from_ = done_.empty() ? kNever : done_.front()->req->done_cycle;
  BusRequest* r = s->req;
  s->req = nullptr;
  free_.push_back(s);
  --outstanding_;
  return r;
}

uint64_t TlmMasterPort::next_done_cycle() const {
  return done_.empty() ? kNever : done_.front()->req->done_cycle;
}

ClockDomain::ClockDomain(sc_core::sc_module_name name, double mhz, unsigned quantum_cycles)
    : sc_module(name), mhz_(mhz), period_(1e6 / mhz, sc_core::SC_PS), quantum_(quantum_cycles) {
  if (period_.value() != 0) exact_cycles_ = ((1ull << 52) - 1) / period_.value();
  SC_THREAD(run);
  all_domains().push_back(this);
  eng_.set_dormancy(true);
}

ClockDomain::~ClockDomain() {
  auto& v = all_domains();
  v.erase(std::remove(v.begin(), v.end(), this), v.end());
}

void ClockDomain::end_of_run() {
  const uint64_t tv = sc_core::sc_time_stamp().value();
  for (ClockDomain* d : all_domains()) {
    d->eng_.settle();
    if (!d->sleeping_) continue;
    const uint64_t end = tv / d->period_.value() + 1;  // the first cycle whose edge is later
    if (end > d->eng_.cycle()) {
      d->skipped_cycles += end - d->eng_.cycle();
      d->eng_.set_cycle(end);
    }
  }
}

uint64_t ClockDomain::cycle_at(const sc_time& t) const {
  const uint64_t tv = t.value(), pv = period_.value();
  return (tv + pv - 1) / pv;
}

TlmMasterPort& ClockDomain::add_master(const std::string& name, unsigned max_outstanding,
                                       int master_id) {
  masters_.push_back(std::make_unique<TlmMasterPort>(name.c_str(), *this, max_outstanding, master_id));
  return *masters_.back();
}

void ClockDomain::set_tracing(bool on) {
  tracing_ = on;
  set_dormancy(dormancy_);
  if (on)
    for (auto& m : masters_) m->trace_channels();
}

void ClockDomain::add_irq(std::function<bool()> probe, sc_core::sc_signal<bool>& out,
                          const RegBank* regs) {
  irqs_.push_back(Irq{std::move(probe), &out, false, regs, regs ? regs->version() - 1 : 0});
  if (!regs || !regs->share_version(&irq_reg_changes_)) ++irqs_unshared_;
  irq_reg_changes_seen_ = ~0ull;  // the new output is sampled after the next cycle
}

uint64_t ClockDomain::add_barrier(const sc_time& t) {
  uint64_t c = std::max(cycle_at(t), eng_.cycle());  // never in the domain's past
  barriers_.insert(c);
  barrier_owners_.emplace_back(c, sc_core::sc_get_current_process_b());
  wake_ev_.notify(time_of(c) - sc_core::sc_time_stamp());
  return c;
}

void ClockDomain::release_barrier(uint64_t c) {
  auto it = barriers_.find(c);
  if (it != barriers_.end()) barriers_.erase(it);
  const void* self = sc_core::sc_get_current_process_b();
  auto ob = std::find(barrier_owners_.begin(), barrier_owners_.end(), std::make_pair(c, self));
  if (ob == barrier_owners_.end())
    ob = std::find_if(barrier_owners_.begin(), barrier_owners_.end(),
                      [c](const std::pair<uint64_t, const void*>& b) { return b.first == c; });
  if (ob != barrier_owners_.end()) barrier_owners_.erase(ob);
  barrier_ev_.notify(SC_ZERO_TIME);
  wake_ev_.notify(SC_ZERO_TIME);  // a sleeping domain re-evaluates what the access changed
  tick_once_ = true;              // the cores see the access in that cycle even if idle
}

void ClockDomain::wake_at(const sc_time& t) {
  const sc_time now = sc_core::sc_time_stamp();
  wake_ev_.notify(t > now ? t - now : SC_ZERO_TIME);
}

sc_time ClockDomain::local_time() const {
  const sc_time now = sc_core::sc_time_stamp();
  const sc_time t = time_of(eng_.cycle());
  return sleeping_ && now > t ? now : t;
}

uint64_t ClockDomain::current_cycle() const {
  if (!sleeping_) return eng_.cycle();
  return std::max(eng_.cycle(), cycle_at(sc_core::sc_time_stamp()));
}

bool ClockDomain::masters_busy() const {
  for (const auto& m : masters_)
    if (m->outstanding() > 0) return true;
  return false;
}

void ClockDomain::sync_to(uint64_t c) {
  const sc_time tc = time_of(c);
  const sc_time now = sc_core::sc_time_stamp();
  if (tc > now) {
    eng_.settle();
    wait(tc - now);
    ++waits_;
    ++syncs;
  }
  last_sync_cycle_ = c;
}

bool ClockDomain::after_cycle(uint64_t c) {
  if (!cycle_hooks_.empty())
    for (auto& f : cycle_hooks_) f(c);
  const bool unsent = unsent_bursts_ != 0;
  bool irq_change = false;
  // No register an output is a function of changed since every output was sampled: skip.
  const uint64_t marks = irq_reg_changes_;
  if (irqs_unshared_ != 0 || marks != irq_reg_changes_seen_) {
    irq_reg_changes_seen_ = marks;
    for (auto& q : irqs_) {
      if (q.regs) {
        const uint64_t v = q.regs->version();
        if (v == q.seen) continue;  // the registers it is a function of did not change
        if (q.probe() == q.last) {
          q.seen = v;
          continue;
        }
      } else if (q.probe() == q.last) {
        continue;
      }
      irq_change = true;
    }
    if (irq_change) irq_reg_changes_seen_ = ~0ull;  // sampled again after the sync below
  }
  if (!unsent && !irq_change && !tracing_) return true;
  sync_to(c);
  for (auto& m : masters_)
    if (m->has_unsent()) m->send_all();
  const uint64_t marks2 = irq_reg_changes_;
  for (auto& q : irqs_) {  // after the wait: what the kernel did meanwhile counts too
    if (q.regs && q.regs->version() == q.seen) continue;
    const bool v = q.probe();
    if (q.regs) q.seen = q.regs->version();
    if (v != q.last) {
      q.last = v;
      q.out->write(v);
      irq_changed_ = true;
      irq_change_time_ = sc_core::sc_time_stamp();
      ++waits_;  // a bound that depends on the domain's own lines (ZynqPs) is asked again
    }
  }
  irq_reg_changes_seen_ = marks2;
  if (tracing_)
    for (auto& f : trace_hooks_) f();
  return false;
}

void ClockDomain::run() {
  while (true) {
    const sc_time now = sc_core::sc_time_stamp();
    uint64_t c = eng_.cycle();
    if (!barriers_.empty() && *barriers_.begin() <= c) {
      // A register access lands on this cycle: be there, and let it happen first.
      const sc_time tc = time_of(c);
      eng_.settle();
      if (tc > now) {
        wait(tc - now);
        ++waits_;
        ++syncs;
        last_sync_cycle_ = c;
      } else {
        wait(barrier_ev_);
        ++waits_;
      }
      continue;
    }
    const bool idle = eng_.all_idle() && !tick_once_;
    if (idle && !masters_busy()) {
      // A core that must act by itself later (a timer's terminal count) wakes the domain then.
      const uint64_t ev = eng_.next_event();
      if (ev != kNever) {
        const sc_time te = time_of(std::max(ev, c));
        wake_ev_.notify(te > now ? te - now : SC_ZERO_TIME);
      }
      sleeping_ = true;
      eng_.settle();
      wait(wake_ev_);
      ++waits_;
      sleeping_ = false;
      uint64_t cn = cycle_at(sc_core::sc_time_stamp());
      if (cn > eng_.cycle()) {
        skipped_cycles += cn - eng_.cycle();
        eng_.set_cycle(cn);
      }
      last_sync_cycle_ = eng_.cycle();
      continue;
    }
    // Earliest time an undecided completion could fall on.
    sc_time horizon = sc_core::SC_ZERO_TIME;
    bool bounded = false;
    uint64_t next_done = kNever;
    for (const auto& m : masters_) {
      next_done = std::min(next_done, m->next_done_cycle());
      if (m->has_undecided()) {
        sc_time h = now + m->lookahead();
        if (!bounded || h < horizon) horizon = h;
        bounded = true;
      }
    }
    if (idle) {  // every core waits for the bus: jump to the next cycle anything can happen in
      uint64_t target = std::min(next_done, eng_.next_event());
      if (bounded) target = std::min(target, cycle_at(horizon));
      // Nor past the earliest cycle an input from outside (a register access, a beat through a
      // clock converter) could take effect in: the jump cannot be undone once the input shows.
      for (auto& h : horizons_) target = std::min(target, cycle_at(horizon_of(h)));
      // Nor past a register access that is on its way (it lands on its cycle).
      if (!barriers_.empty()) target = std::min(target, *barriers_.begin());
      if (target != kNever && target > c) {
        skipped_cycles += target - c;
        eng_.set_cycle(target);
        c = target;
      }
    }
    const sc_time tc = time_of(c);
    if (tc > now) {
      bool need = tracing_ || c - last_sync_cycle_ >= quantum_ || (bounded && tc >= horizon);
      for (size_t i = 0; !need && i < horizons_.size(); ++i) need = tc >= horizon_of(horizons_[i]);
      if (need) {
        eng_.settle();
        wait(tc - now);
        ++waits_;
        ++syncs;
        last_sync_cycle_ = c;
        continue;
      }
    }
    eng_.step();
    tick_once_ = false;
    ++active_cycles;
    if (!after_cycle(c)) continue;
    // Run ahead: while no cycle hands anything to the outside (a burst, an interrupt change),
    // nothing this loop decides on can change (no wait happened: the kernel time, the barriers,
    // the masters' bounds and the stable horizons hold), so the next cycles step without
    // re-deciding, up to the first one that could need a wait or a barrier, or an idle engine.
    if (tracing_ || !run_ahead_) continue;
    uint64_t lim = last_sync_cycle_ + quantum_;
    if (bounded) lim = std::min(lim, cycle_at(horizon));
    if (!barriers_.empty()) lim = std::min(lim, *barriers_.begin());
    bool unstable = false;
    for (auto& h : horizons_) {
      if (h.stable) lim = std::min(lim, cycle_at(horizon_of(h)));
      else unstable = true;
    }
    while (eng_.cycle() < lim && !eng_.all_idle()) {
      const uint64_t c2 = eng_.cycle();
      if (unstable) {
        const sc_time t2 = time_of(c2);
        bool need = false;
        for (size_t i = 0; !need && i < horizons_.size(); ++i)
          need = !horizons_[i].stable && t2 >= horizons_[i].fn();
        if (need) break;  // the full decision above
      }
      eng_.step();
      ++active_cycles;
      ++run_ahead_cycles;
      if (!after_cycle(c2)) break;
    }
  }
}

void ClockDomain::register_stats(StatsRegistry& reg, const std::string& pre) const {
  reg.counter(pre + ".active_cycles", &active_cycles, "cycles", "cycles the domain stepped");
  reg.counter(pre + ".skipped_cycles", &skipped_cycles, "cycles",
              "cycles skipped while every core was idle");
  reg.counter(pre + ".syncs", &syncs, "count", "synchronisations with the SystemC kernel");
}

}  // namespace zvp
