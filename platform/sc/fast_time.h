// SystemC time conversions for the per-burst paths of the bus and DDR models and the
// instruction-set simulator's line transfers, computed inline: equal to the last bit to
// sc_time(v, SC_PS), sc_time(v, SC_SEC) and sc_time::to_seconds() (the kernel
// scales by the time resolution the same way), without a call into the kernel and its context
// look-up at every use. The time resolution is read once, at construction (after
// sc_set_time_resolution). tests/platform/test_fast_time.cpp checks the equality.
#pragma once
#include <cmath>
#include <cstdint>

#include <systemc>

namespace zvp {

class FastTime {
 public:
  FastTime()
      : res_fs_(static_cast<double>(std::llround(sc_core::sc_get_time_resolution().to_seconds() * 1e15))),
        ps_scale_(1e3 / res_fs_),
        sec_scale_(1e15 / res_fs_),
        unit_(sc_core::sc_time::from_value(1)) {}

  // sc_core::sc_time(v, sc_core::SC_PS)
  sc_core::sc_time ps(double v) const { return scaled(v, ps_scale_); }
  // sc_core::sc_time(v, sc_core::SC_SEC)
  sc_core::sc_time sec(double v) const { return scaled(v, sec_scale_); }
  // t.to_seconds()
  double seconds(const sc_core::sc_time& t) const {
    return static_cast<double>(t.value()) * res_fs_ * 1e-15;
  }

 private:
  // The kernel's conversion of `v` in a unit of `scale` resolution units.
  sc_core::sc_time scaled(double v, double scale) const {
    if (v == 0) return sc_core::SC_ZERO_TIME;
    double scaled = v * scale;
    separate_rounding(scaled);  // the kernel rounds the product, then the sum
    const double tmp = scaled + 0.5;
    const int64_t n = static_cast<int64_t>(tmp);
    // sc_time::from_value(n) without the call: one resolution unit times n, which the kernel's
    // product (n + 0.5, truncated) gives exactly below 2^52.
    if (n >= 0 && n < (int64_t{1} << 52)) {
      sc_core::sc_time t = unit_;
      t *= static_cast<double>(n);
      return t;
    }
    return sc_core::sc_time::from_value(static_cast<uint64_t>(n));
  }
  // Keeps the compiler from fusing a multiply and the following add into one rounding.
  static void separate_rounding(double& x) {
#if defined(__x86_64__) || defined(__i386__)
    asm("" : "+x"(x));
#elif defined(__aarch64__)
    asm("" : "+w"(x));
#else
    volatile double v = x;
    x = v;
#endif
  }

  double res_fs_;    // time resolution in femtoseconds
  double ps_scale_;  // resolution units per picosecond
  double sec_scale_;  // resolution units per second
  sc_core::sc_time unit_;  // one resolution unit
};

}  // namespace zvp
