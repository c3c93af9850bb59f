// Time series gauges: the interval a report falls in is the one floor(t / interval) names, with
// reports at and next to the boundaries, out of time order and across a coarsening of the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <vector>

#include "platform/sim/time_series.h"

using namespace zvp;

namespace {
struct Report {
  double t, v;
};

// The highest level per interval of `ends` from the reports, by the definition.
std::vector<double> expected_max(const std::vector<Report>& rs, double interval, size_t n, double initial) {
  std::vector<double> out(n, initial);
  std::vector<bool> seen(n, false);
  std::vector<double> last(n, 0), last_t(n, -1);
  for (const Report& r : rs) {
    size_t i = static_cast<size_t>(std::max(0.0, std::floor(r.t / interval)));
    if (i >= n) i = n - 1;
    out[i] = std::max(out[i], r.v);
    if (r.t >= last_t[i]) last[i] = r.v, last_t[i] = r.t;
    seen[i] = true;
  }
  double level = initial;
  for (size_t i = 0; i < n; ++i) {
    out[i] = std::max(out[i], level);
    if (seen[i]) level = last[i];
  }
  return out;
}
}  // namespace

TEST(TimeSeries, GaugeReportsLandInTheirInterval) {
  const double interval = 1e-7;  // not a binary fraction: boundaries round
  TimeSeries::start(interval, 1000);
  TimeSeries* ts = TimeSeries::active();
  const size_t k = ts->add_gauge("g", 0, 100);
  std::mt19937 rng(3);
  std::vector<Report> rs;
  for (unsigned i = 1; i < 40; ++i) {  // at, just below and just above every boundary
    const double b = i * interval;
    for (double t : {std::nextafter(b, 0.0), b, std::nextafter(b, 1.0)}) rs.push_back({t, double(rng() % 100)});
  }
  for (unsigned i = 0; i < 200; ++i) rs.push_back({40 * interval * (rng() % 10000) / 10000.0, double(rng() % 100)});
  std::shuffle(rs.begin() + 60, rs.end(), rng);  // partly out of time order
  for (const Report& r : rs) ts->gauge(k, r.t, r.v);
  ts->close(40 * interval);
  const auto got = ts->gauge_max(k);
  const auto want = expected_max(rs, interval, ts->t_end().size(), 0);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], want[i]) << "interval " << i;
  TimeSeries::stop();
}

TEST(TimeSeries, GaugeAfterTheGridCoarsens) {
  const double interval = 1e-7;
  TimeSeries::start(interval, 4);  // the fifth boundary halves the grid
  TimeSeries* ts = TimeSeries::active();
  const size_t k = ts->add_gauge("g", 0, 100);
  ts->gauge(k, 1.5 * interval, 7);  // interval 1 of the first grid, kept as the hot one
  ts->poll(5.5 * interval);          // coarsens: the intervals are now 2e-7 long
  ts->gauge(k, 1.7 * interval, 9);  // in the old hot range, but interval 0 of the new grid
  ts->gauge(k, 2.5 * interval, 3);  // interval 1 of the new grid
  ts->close(6 * interval);
  const auto got = ts->gauge_max(k);
  ASSERT_GE(got.size(), 2u);
  EXPECT_DOUBLE_EQ(ts->interval_s(), 2 * interval);
  EXPECT_EQ(got[0], 9);
  EXPECT_EQ(got[1], 9);  // the level carried in from interval 0, above the 3 reported in it
  TimeSeries::stop();
}
