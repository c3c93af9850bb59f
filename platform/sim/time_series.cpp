#include "time_series.h"

#include <algorithm>
#include <cmath>

namespace zvp {

TimeSeries* TimeSeries::active_ = nullptr;
uint64_t TimeSeries::generation_ = 0;

void TimeSeries::start(double interval_s, size_t max_intervals) {
  stop();
  active_ = new TimeSeries();
  active_->interval_s_ = interval_s;
  active_->next_s_ = interval_s;
  active_->max_ = max_intervals < 2 ? 2 : max_intervals;
  ++generation_;
}

void TimeSeries::stop() {
  delete active_;
  active_ = nullptr;
}

void TimeSeries::add(const StatEntry& e) {
  Series s;
  s.e = e;
  s.at0 = e.read();
  s_.push_back(std::move(s));
}

void TimeSeries::record(double t, bool last) {
  t_.push_back(t);
  for (auto& s : s_) s.at.push_back(s.e.read());
  if (last || t_.size() <= max_) return;
  // Too many intervals: keep every second boundary (the cumulative values stay exact).
  size_t n = 0;
  for (size_t i = 1; i < t_.size(); i += 2, ++n) {
    t_[n] = t_[i];
    for (auto& s : s_) s.at[n] = s.at[i];
  }
  t_.resize(n);
  for (auto& s : s_) s.at.resize(n);
  // Gauges: interval j of the new grid is intervals 2j and 2j+1 of the old one.
  for (auto& g : g_) {
    std::vector<Gauge::Cell> c((g.cells.size() + 1) / 2);
    for (size_t i = 0; i < g.cells.size(); ++i) {
      const Gauge::Cell& o = g.cells[i];
      if (!o.seen) continue;
      Gauge::Cell& m = c[i / 2];
      m.max = m.seen ? std::max(m.max, o.max) : o.max;
      if (!m.seen || o.last_t >= m.last_t) m.last = o.last, m.last_t = o.last_t;
      m.seen = true;
    }
    g.cells.swap(c);
    g.hot_lo = g.hot_hi = 0;  // the grid changes: no interval is known
  }
  interval_s_ *= 2;
  next_s_ = (t_.empty() ? 0 : t_.back()) + interval_s_;
}

void TimeSeries::sample(double now_s) {
  while (now_s >= next_s_) {
    const double b = next_s_;
    record(b, false);
    if (next_s_ == b) next_s_ = b + interval_s_;  // (else the grid coarsened)
  }
}

size_t TimeSeries::add_gauge(const std::string& name, double initial, double limit) {
  Gauge g;
  g.name = name;
  g.initial = initial;
  g.limit = limit;
  g_.push_back(std::move(g));
  return g_.size() - 1;
}

double TimeSeries::first_time_of(size_t i) const {
  if (i == 0) return -HUGE_VAL;
  double x = double(i) * interval_s_;
  while (x > 0 && interval_of(std::nextafter(x, 0.0)) >= i) x = std::nextafter(x, 0.0);
  while (interval_of(x) < i) x = std::nextafter(x, HUGE_VAL);
  return x;
}

void TimeSeries::gauge(size_t k, double t_s, double v) {
  Gauge& g = g_[k];
  size_t i = g.hot;
  if (!(t_s >= g.hot_lo && t_s < g.hot_hi)) {
    i = interval_of(t_s);
    g.hot = i;
    g.hot_lo = first_time_of(i);
    g.hot_hi = first_time_of(i + 1);
  }
  auto& cells = g.cells;
  if (i >= cells.size()) cells.resize(i + 1);
  Gauge::Cell& c = cells[i];
  c.max = c.seen ? std::max(c.max, v) : v;
  if (!c.seen || t_s >= c.last_t) c.last = v, c.last_t = t_s;
  c.seen = true;
}

std::vector<double> TimeSeries::gauge_max(size_t k) const {
  const Gauge& g = g_[k];
  std::vector<double> out(t_.size(), g.initial);
  double level = g.initial;  // carried in from the previous interval
  for (size_t i = 0; i < out.size(); ++i) {
    double m = level;
    // The last interval also takes what was reported at or after its end (the run's end).
    const size_t hi = i + 1 == out.size() ? std::max(g.cells.size(), i + 1) : i + 1;
    double last_t = -1;
    for (size_t j = i; j < hi && j < g.cells.size(); ++j) {
      const Gauge::Cell& c = g.cells[j];
      if (!c.seen) continue;
      m = std::max(m, c.max);
      if (c.last_t >= last_t) level = c.last, last_t = c.last_t;
    }
    out[i] = m;
  }
  return out;
}

void TimeSeries::close(double end_s) {
  sample(end_s);
  if (t_.empty() || end_s > t_.back()) record(end_s, true);
}

}  // namespace zvp
