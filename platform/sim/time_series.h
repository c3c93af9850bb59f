// Time series of a run's counters (the report's `time_series`): the value of chosen cumulative
// counters (bytes through each port, DRAM busy cycles) at every boundary of a fixed sampling
// interval (report.sample_us). Nothing runs per cycle and no event is scheduled: the models
// call poll() where they already handle a burst, and the boundaries passed since the last
// poll are recorded with the counters as they are then (before the burst is counted). A
// counter changes only at such calls, so the value at a boundary is exact. The run's end
// closes the last, partial interval, so the intervals add up to the totals. When the number
// of intervals would exceed the limit, every second boundary is dropped and the interval
// doubles.
//
// A gauge is a level rather than a counter (a stream FIFO's occupancy): its model reports each
// change with the simulated time it happened at, and the series is the highest level in every
// interval (the level carried in from the previous interval counts). Reports may come in any
// time order (clock domains run ahead of each other); they are kept per interval of the same
// grid and merged when it coarsens.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "platform/sim/stats.h"

namespace zvp {

class TimeSeries {
 public:
  // Starts sampling every interval_s seconds of simulated time, at most max_intervals.
  static void start(double interval_s, size_t max_intervals);
  static TimeSeries* active() { return active_; }
  static void stop();
  // Samples the counter of `e` (copied: the registry may grow).
  void add(const StatEntry& e);
  // Records every boundary up to now_s (seconds of simulated time).
  static void poll(double now_s) {
    if (active_ && now_s >= active_->next_s_) active_->sample(now_s);
  }
  // Closes the last interval at the end of the run.
  void close(double end_s);
  // Increases with every start(): a model keeps its gauge's index for one generation.
  static uint64_t generation() { return generation_; }
  // A gauge named `name` at level `initial`, with levels in [0, limit]; returns its index.
  size_t add_gauge(const std::string& name, double initial, double limit);
  // Gauge k is at level v from t_s (seconds of simulated time) on.
  void gauge(size_t k, double t_s, double v);
  struct Gauge {
    std::string name;
    double initial = 0, limit = 0;
    struct Cell {
      bool seen = false;
      double max = 0, last = 0, last_t = 0;
    };
    std::vector<Cell> cells;  // per interval of the current grid
    // The interval of the last report and the times that fall in it, [hot_lo, hot_hi): a report
    // in it needs no division (reports come mostly in time order).
    size_t hot = 0;
    double hot_lo = 0, hot_hi = 0;
  };
  const std::vector<Gauge>& gauges() const { return g_; }
  // The highest level of gauge k in every interval of t_end().
  std::vector<double> gauge_max(size_t k) const;

  double interval_s() const { return interval_s_; }
  // End time of every interval (the last one is the end of the run).
  const std::vector<double>& t_end() const { return t_; }
  struct Series {
    StatEntry e;
    double at0 = 0;          // value when sampling started
    std::vector<double> at;  // cumulative value at the end of every interval
  };
  const std::vector<Series>& series() const { return s_; }
  // The increase of series k in interval i.
  double delta(size_t k, size_t i) const {
    return s_[k].at[i] - (i ? s_[k].at[i - 1] : s_[k].at0);
  }

 private:
  void sample(double now_s);
  void record(double t, bool last);
  // Interval of time t_s on the current grid: floor(t_s / interval), 0 before the start.
  size_t interval_of(double t_s) const {
    return static_cast<size_t>(std::max(0.0, std::floor(t_s / interval_s_)));
  }
  // The first time that falls in interval i or later (exactly, as interval_of rounds).
  double first_time_of(size_t i) const;
  static TimeSeries* active_;
  static uint64_t generation_;
  std::vector<Gauge> g_;
  double interval_s_ = 0, next_s_ = 0;
  size_t max_ = 0;
  std::vector<double> t_;
  std::vector<Series> s_;
};

}  // namespace zvp
