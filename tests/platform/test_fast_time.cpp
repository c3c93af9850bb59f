// The inline time conversions of the bus and DDR models give the kernel's own results to the
// last bit, for the kinds of values those models compute (clock multiples, byte times, sums of
// both) and for arbitrary ones.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "platform/sc/fast_time.h"

using sc_core::sc_time;
using zvp::FastTime;

TEST(FastTime, EqualsTheKernelsConversions) {
  const FastTime ft;
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> any(0, 1e10);  // up to 10 ms in ps
  const double periods[] = {1e6 / 525.0, 1e6 / 533.333, 1e6 / 150.0, 1e6 / 250.0, 1e6 / 1200.0};
  long checked = 0;
  for (int i = 0; i < 2000000; ++i) {
    double v;
    switch (i % 4) {
      case 0: v = any(g); break;
      case 1: v = double(g() % 10000000) * periods[i % 5]; break;  // a clock edge
      case 2: v = double(g() % 4096) * (1e6 / (355.0 * 8)) + double(g() % 1000) * periods[i % 5]; break;
      default: v = any(g) * 1e-7; break;  // below a picosecond
    }
    const sc_time k(v, sc_core::SC_PS);
    ASSERT_EQ(ft.ps(v), k) << v;
    ASSERT_EQ(ft.seconds(k), k.to_seconds()) << v;
    ++checked;
  }
  EXPECT_EQ(ft.ps(0), sc_core::SC_ZERO_TIME);
  for (uint64_t v : {uint64_t(0), uint64_t(1), uint64_t(12345678901234), (uint64_t(1) << 52) - 1, uint64_t(1) << 52,
                     (uint64_t(1) << 53) + 1, ~uint64_t(0)})
    EXPECT_EQ(ft.value(v), sc_time::from_value(v)) << v;
  EXPECT_EQ(checked, 2000000);
}
