#include "ddr_scheduler.h"

#include <algorithm>
#include <cmath>

namespace zvp {

DdrScheduler::DdrScheduler(const DdrSchedParams& p, const DdrTiming& t, const DdrGeometry& g,
                           Listener* l)
    : p_(p), dev_(t, g), l_(l), next_ref_(t.refi) {}

unsigned DdrScheduler::cap(unsigned s) const {
  if (s == kWr) return p_.wr_cam;
  if (s == kLpr) return p_.lpr_entries;
  return p_.rd_cam - p_.lpr_entries;
}

bool DdrScheduler::idle() const {
  for (auto& q : req_)
    if (!q.empty()) return false;
  for (auto& s : store_)
    if (!s.empty()) return false;
  return true;
}

void DdrScheduler::push(const DdrTxn& t) {
  auto& q = req_[t.port * 2 + (t.write ? 1 : 0)];
  auto it = q.end();
  while (it != q.begin() && (it - 1)->ready > t.ready) --it;  // arrival order per requester
  q.insert(it, t);
}

int64_t DdrScheduler::fits_at(unsigned s, unsigned n) const {
  if (fits(s, n)) return cur_;
  unsigned occ = occ_[s];
  for (const Free& f : frees_) {
    if (f.store != s) continue;
    occ -= f.n;
    if (occ == 0 || occ + n <= cap(s)) return std::max(cur_, f.at);
  }
  return kNever;  // room comes only with a decision
}

int64_t DdrScheduler::decide_at() const {
  bool any = false;
  for (auto& s : store_) any = any || !s.empty();
  if (!any) return kNever;
  // inflight_ holds first-column cycles in increasing order; at most lookahead - 1 may still
  // be ahead of the decision.
  size_t ahead = 0;
  for (auto it = inflight_.rbegin(); it != inflight_.rend() && *it > cur_; ++it) ++ahead;
  int64_t t = ahead < p_.lookahead ? cur_ : inflight_[inflight_.size() - p_.lookahead];
  // The preferred direction has nothing queued: the other is served once the idle gap is over.
  const bool rd = !store_[kHpr].empty() || !store_[kLpr].empty();
  const bool wr = !store_[kWr].empty();
  if (mode_ == kRead && !rd && wr) t = std::max(t, idle_from_[0] + idle_gap());
  if (mode_ == kWrite && !wr && rd) t = std::max(t, idle_from_[1] + idle_gap());
  return t;
}

int64_t DdrScheduler::idle_gap() const {
  return static_cast<int64_t>(std::ceil(p_.rdwr_idle_gap * p_.core_ratio));
}

int64_t DdrScheduler::next_event() const {
  int64_t t = decide_at();
  for (const auto& q : req_) {
    if (q.empty()) continue;
    const DdrTxn& h = q.front();
    if (h.ready > cur_) t = std::min(t, h.ready);
    else t = std::min(t, fits_at(store_of(h), h.n));
  }
  return t;
}

int64_t DdrScheduler::run(int64_t now) {
  int64_t c;
  while (true) {
    c = next_event();
    if (c > now) break;
    cur_ = std::max(cur_, c);
    step(cur_);
  }
  // Moving cur_ up to now changes no event beyond now: c stays the next one.
  cur_ = std::max(cur_, now);
  return c;
}

void DdrScheduler::occ_add(unsigned s, int delta, int64_t c) {
  st_.occ_area[s] += double(occ_[s]) * double(c - occ_t_[s]);
  occ_t_[s] = c;
  occ_[s] = static_cast<unsigned>(int(occ_[s]) + delta);
  st_.max_occ[s] = std::max<uint64_t>(st_.max_occ[s], occ_[s]);
  if (watch_) watch_->occupancy(s, occ_[s], c);
}

const char* DdrScheduler::cause_name(unsigned c) {
  static const char* n[kCauses] = {"data", "row", "turnaround", "refresh", "no_request", "store_full", "other"};
  return c < kCauses ? n[c] : "?";
}

std::array<uint64_t, DdrScheduler::kCauses> DdrScheduler::cycle_breakdown(int64_t elapsed) const {
  auto b = st_.cycles;
  if (elapsed > st_.bus_end) b[kNoRequest] += static_cast<uint64_t>(elapsed - st_.bus_end);
  return b;
}

void DdrScheduler::attribute(const DdrTxn& t, const DramDevice::Plan& p, int64_t c) {
  const DdrTiming& tm = dev_.timing();
  const int64_t lat = t.write ? tm.cwl : tm.cl;
  int64_t x = st_.bus_end;  // the first clock not yet counted
  auto upto = [&](int64_t b, unsigned cause) {
    b = std::min(b, p.data_start);
    if (b > x) {
      st_.cycles[cause] += static_cast<uint64_t>(b - x);
      x = b;
    }
  };
  upto(t.ready + lat, kNoRequest);
  upto(t.granted + lat, kStoreFull);
  upto(c + lat, have_dir_ && t.write != last_write_ ? kTurnaround : kOther);
  // The rest of the gap to the device constraint that bound the first column command (on a tie
  // the first named).
  const std::pair<int64_t, unsigned> b[] = {{ref_done_ + tm.rcd + lat, kRefresh},
                                            {p.row_cas + lat, kRow},
                                            {p.turn_cas + lat, kTurnaround},
                                            {p.ccd_cas + lat, kOther},
                                            {p.data_cas + lat, kOther}};
  const auto* bind = &b[0];
  for (const auto& e : b)
    if (e.first > bind->first) bind = &e;
  upto(p.data_start, bind->second);
  // The data, and the clocks between the bursts of one access (tCCD beyond BL/2).
  const int64_t data = int64_t(t.n) * (tm.bl / 2);
  const int64_t from = std::max(x, p.data_start);
  const int64_t span = std::max<int64_t>(0, p.data_end - from);
  st_.cycles[kData] += static_cast<uint64_t>(std::min(data, span));
  st_.cycles[kOther] += static_cast<uint64_t>(span - std::min(data, span));
  st_.bus_end = std::max(st_.bus_end, p.data_end);
}

void DdrScheduler::apply_frees(int64_t c) {
  while (!frees_.empty() && frees_.front().at <= c) {
    const Free f = frees_.front();
    frees_.pop_front();
    occ_add(f.store, -int(f.n), f.at);
  }
  while (!inflight_.empty() && inflight_.front() <= c && inflight_.size() > p_.lookahead)
    inflight_.pop_front();
}

void DdrScheduler::step(int64_t c) {
  apply_frees(c);
  grant(c);
  if (decide_at() <= c) decide(c);
}

void DdrScheduler::grant(int64_t c) {
  while (true) {
    // Stage 1: per direction, the requester with the lowest aging level (the upper five bits of
    // its counter), then page match, then round-robin over that direction's ports.
    struct Win {
      int r = -1;
      unsigned level = 0, rr = 0;
      bool pm = false;
    };
    Win win[2];
    bool blocked[2] = {false, false};
    for (unsigned r = 0; r < 8; ++r) {
      const auto& q = req_[r];
      if (q.empty() || q.front().ready > c) continue;
      const DdrTxn& h = q.front();
      const unsigned w = h.write ? 1 : 0;
      if (!fits(store_of(h), h.n)) {  // the credit check
        blocked[w] = true;
        continue;
      }
      const unsigned port = r / 2;
      const unsigned prio = h.write ? p_.wr_priority[port] : p_.rd_priority[port];
      unsigned counter = prio;
      if (p_.aging) {
        const int64_t since = std::max(last_grant_[r], h.ready);
        const double waited = double(c - since) / p_.ctrl_ratio;
        counter = waited >= prio ? 0u : prio - static_cast<unsigned>(waited);
      }
      const unsigned level = counter >> 5;
      const bool pm = p_.page_match && have_last_grant_ && h.a.bank == last_grant_addr_.bank &&
                      h.a.row == last_grant_addr_.row;
      const unsigned rrd = (port + 4 - rr_[w]) % 4;
      Win& b = win[w];
      if (b.r < 0 || level < b.level || (level == b.level && (pm > b.pm || (pm == b.pm && rrd < b.rr))))
        b = Win{int(r), level, rrd, pm};
    }
    // Time a ready request spent waiting for room in its store.
    if (blocked[0] && rd_full_from_ < 0) rd_full_from_ = c;
    if (!blocked[0] && rd_full_from_ >= 0) st_.rd_full_cycles += c - rd_full_from_, rd_full_from_ = -1;
    if (blocked[1] && wr_full_from_ < 0) wr_full_from_ = c;
    if (!blocked[1] && wr_full_from_ >= 0) st_.wr_full_cycles += c - wr_full_from_, wr_full_from_ = -1;
    // Stage 2 (UG585 10.4.5): a winner of the type granted last with priority 0 wins; else one of
    // the other type with priority 0; else the type stays as it was while it has a request.
    const unsigned same = grant_write_ ? 1 : 0, other = 1 - same;
    unsigned pick;
    if (win[same].r >= 0 && win[same].level == 0) pick = same;
    else if (win[other].r >= 0 && win[other].level == 0) pick = other;
    else if (win[same].r >= 0) pick = same;
    else if (win[other].r >= 0) pick = other;
    else return;
    const int best = win[pick].r;
    auto& q = req_[best];
    DdrTxn t = q.front();
    q.pop_front();
    t.granted = c;
    const unsigned s = store_of(t);
    if (store_[s].empty()) ss_[s].starve_from = c;
    store_[s].push_back(t);
    occ_add(s, int(t.n), c);
    last_grant_[best] = c;
    rr_[pick] = (unsigned(best) / 2 + 1) % 4;
    grant_write_ = pick == 1;
    have_last_grant_ = true;
    last_grant_addr_ = t.a;
    if (l_) l_->accepted(t, c);
  }
}

int64_t DdrScheduler::starve_limit(unsigned s) const {
  return static_cast<int64_t>(std::ceil(sp(s).max_starve_x32 * 32.0 * p_.core_ratio));
}

void DdrScheduler::update_store(unsigned s, int64_t c) {
  StoreState& st = ss_[s];
  const auto& q = sp(s);
  if (st.state == kHardNonCritical) {
    const int64_t hold = static_cast<int64_t>(std::ceil(q.min_non_critical_x32 * 32.0 * p_.core_ratio));
    if (c - st.since >= hold) {
      st.state = kNormal;
      st.starve_from = std::max(st.starve_from, st.since + hold);
    }
  }
  if (st.state == kNormal && !store_[s].empty() && q.max_starve_x32 > 0 &&
      c - st.starve_from >= starve_limit(s)) {
    st.state = kCritical;
    st.since = c;
    st.run = 0;
    ++st_.critical[s];
  }
}

void DdrScheduler::refresh_until(int64_t c) {
  const int64_t refi = dev_.timing().refi;
  while (next_ref_ <= c) {
    const int64_t due = next_ref_;
    const int64_t done = dev_.refresh(due);
    ref_done_ = done;
    ++st_.refreshes;
    st_.refresh_cycles += static_cast<uint64_t>(done - due);
    next_ref_ += refi;
  }
}

void DdrScheduler::decide(int64_t c) {
  refresh_until(c);
  for (unsigned s = 0; s < 3; ++s) update_store(s, c);
  const bool rd = !store_[kHpr].empty() || !store_[kLpr].empty();
  const bool wr = !store_[kWr].empty();
  const bool rd_crit = (ss_[kHpr].state == kCritical && !store_[kHpr].empty()) ||
                       (ss_[kLpr].state == kCritical && !store_[kLpr].empty());
  const bool wr_crit = ss_[kWr].state == kCritical && wr;
  if (mode_ == kRead) {
    if (wr_crit || (!rd && wr && c >= idle_from_[0] + idle_gap())) mode_ = kWrite;
  } else {
    if (rd_crit || (!wr && rd && c >= idle_from_[1] + idle_gap())) mode_ = kRead;
  }
  unsigned s;
  if (mode_ == kWrite) {
    s = kWr;
  } else if (ss_[kLpr].state == kCritical && !store_[kLpr].empty()) {
    s = kLpr;
  } else {
    s = store_[kHpr].empty() ? kLpr : kHpr;
  }
  auto& v = store_[s];
  if (v.empty()) return;
  // First-ready, first-come: the oldest entry whose row is open, else the oldest entry. With
  // bank_ready, before the oldest: the oldest whose bank can take its PRE/ACT at once.
  size_t pick = v.size();
  for (size_t i = 0; i < v.size() && pick == v.size(); ++i)
    if (dev_.row_open(v[i].a.bank, v[i].a.row)) pick = i;
  unsigned before = 0;  // entries of the older transactions
  for (size_t i = 0; p_.bank_ready && i < v.size() && pick == v.size(); before += v[i].n, ++i) {
    if (p_.search_entries && before >= p_.search_entries) break;
    const DramDevice::Plan q = dev_.plan(v[i].a, v[i].write, v[i].n, c);
    if ((q.pre >= 0 ? q.pre : q.act) <= c) pick = i;
  }
  if (pick == v.size()) pick = 0;
  DdrTxn t = v[pick];
  int64_t cas_from = 0;
  if (t.write && p_.wr_path != DdrSchedParams::kWrPathNone) {
    // Burst i's data have crossed at start + (i + 1) x per_burst; its data go on the bus at
    // cas0 + i x tCCD + CWL.
    const DdrTiming& tm = dev_.timing();
    double& free = wr_path_free_[p_.wr_path == DdrSchedParams::kWrPathPort ? t.port : 0];
    const double start = std::max(double(c), free);
    const double per_burst = double(dev_.geometry().bus_bytes) * tm.bl / p_.wr_path_bytes * p_.ctrl_ratio;
    const double step = dev_.geometry().bank_groups > 1 ? tm.ccd_l : tm.ccd_s;
    double need = 0;
    for (unsigned i = 0; i < t.n; ++i) need = std::max(need, start + (i + 1) * per_burst - i * step - tm.cwl);
    cas_from = static_cast<int64_t>(std::ceil(need - 1e-9));
    free = start + t.n * per_burst + p_.wr_path_gap * p_.ctrl_ratio;
  }
  const DramDevice::Plan best = dev_.plan(t.a, t.write, t.n, c, cas_from);
  v.erase(v.begin() + static_cast<long>(pick));
  if (t.write ? store_[kWr].empty() : store_[kHpr].empty() && store_[kLpr].empty())
    idle_from_[t.write ? 1 : 0] = c;
  attribute(t, best, c);
  dev_.commit(t.a, best);
  if (p_.page_close) {
    bool more = false;
    for (auto& q : store_)
      for (auto& e : q) more = more || (e.a.bank == t.a.bank && e.a.row == t.a.row);
    if (!more) dev_.precharge(t.a.bank, best.casn);
  }
  if (best.outcome == DramDevice::kHit) ++st_.hits;
  else if (best.outcome == DramDevice::kMiss) ++st_.misses;
  else ++st_.conflicts;
  if (have_dir_ && t.write != last_write_) ++st_.switches;
  have_dir_ = true;
  last_write_ = t.write;
  st_.data_cycles += uint64_t(t.n) * (dev_.timing().bl / 2);
  StoreState& ss = ss_[s];
  ss.starve_from = c;
  if (ss.state == kCritical) {
    ss.run += t.n;
    if (ss.run >= sp(s).xact_run_length) {
      ss.state = kHardNonCritical;
      ss.since = c;
    }
  }
  frees_.push_back(Free{best.casn, s, t.n});
  inflight_.push_back(best.cas0);
  if (l_) l_->scheduled(t, best, c);
}

}  // namespace zvp
