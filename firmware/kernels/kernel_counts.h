// The instruction counters of the kernel loops shared by the host and the Cortex-A9 build
// (stereo_refine_core.h, fc_layers_core.h): the host counts each statement's instructions per
// class into Counts (added to a zvp::InstrMix once), the ARM program passes NoCounts and every
// count compiles away. No C++ library (the cross toolchain has none).
#pragma once
#include <stdint.h>

namespace zvp {
namespace kernel_counts {

struct Counts {
  uint64_t alu = 0, mul = 0, load = 0, store = 0, branch = 0, neon = 0, vfp = 0, vfp_div = 0;
};
struct NoCounts {
  struct Nothing {
    constexpr Nothing& operator+=(uint64_t) { return *this; }
  };
  Nothing alu, mul, load, store, branch, neon, vfp, vfp_div;
};

}  // namespace kernel_counts
}  // namespace zvp
