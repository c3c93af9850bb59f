// The inline time conversions of the bus and DDR models and the instruction-set simulator give
// the kernel's own results to the last bit, for the kinds of values those models compute (clock
// multiples, byte times, sums of both, CPU cycles) and for arbitrary ones.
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
  EXPECT_EQ(checked, 2000000);
}

// Seconds as the instruction-set simulator computes them: CPU cycles (whole, halves, issue-model
// fractions) times the clock period in seconds, and arbitrary values.
TEST(FastTime, SecondsEqualTheKernelsConversion) {
  const FastTime ft;
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> any(0, 1e-2), frac(0, 1);
  const double periods_s[] = {1.0 / 666.667e6, 1.0 / 866.667e6, 1.0 / (333.3335e6 * 2.0), 1.0 / 1e9};
  for (int i = 0; i < 2000000; ++i) {
    double v;
    switch (i % 3) {
      case 0: v = any(g); break;
      case 1: v = (double(g() % 200000) + (g() % 2) * 0.5) * periods_s[i % 4]; break;
      default: v = (double(g() % 20000) + frac(g)) * periods_s[i % 4]; break;
    }
    ASSERT_EQ(ft.sec(v), sc_time(v, sc_core::SC_SEC)) << v;
  }
  EXPECT_EQ(ft.sec(0), sc_core::SC_ZERO_TIME);
}
