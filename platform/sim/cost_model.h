// Instruction-class cost model of the PS ("instruction-level stub").
//
// Firmware kernels run natively for their results and count what the CPU would execute, per
// instruction class, plus the memory traffic that leaves the caches. A CPI table (from the
// config, section [cpu]) turns the counts into CPU cycles; the traffic goes to the DDR model
// through the L2 port, where it competes with the PL masters.
#pragma once
#include <cstdint>

namespace zvp {

struct InstrMix {
  uint64_t alu = 0;     // integer ALU, moves, compares, address arithmetic
  uint64_t mul = 0;     // integer multiply / multiply-accumulate
  uint64_t div = 0;     // integer divide (software or SDIV where present)
  uint64_t load = 0;    // loads that hit L1
  uint64_t store = 0;   // stores
  uint64_t branch = 0;  // taken or not
  uint64_t vfp = 0;     // scalar floating point (VFPv3): add, mul, mac
  uint64_t vfp_div = 0; // scalar fp divide / sqrt
  uint64_t neon = 0;    // NEON instructions (one D-register operation each)
  // Memory traffic beyond L2, in bytes: it costs DDR time in addition to the cycles above.
  uint64_t dram_read_bytes = 0;
  uint64_t dram_write_bytes = 0;

  InstrMix& operator+=(const InstrMix& o) {
    alu += o.alu, mul += o.mul, div += o.div, load += o.load, store += o.store;
    branch += o.branch, vfp += o.vfp, vfp_div += o.vfp_div, neon += o.neon;
    dram_read_bytes += o.dram_read_bytes, dram_write_bytes += o.dram_write_bytes;
    return *this;
  }
  uint64_t instructions() const {
    return alu + mul + div + load + store + branch + vfp + vfp_div + neon;
  }
};

// Cycles per instruction of each class on the modelled core.
struct CpiTable {
  double alu = 1.0, mul = 2.0, div = 20.0, load = 1.0, store = 1.0, branch = 1.0;
  double vfp = 1.0, vfp_div = 15.0, neon = 1.0;
  double cycles(const InstrMix& m) const {
    return alu * m.alu + mul * m.mul + div * m.div + load * m.load + store * m.store +
           branch * m.branch + vfp * m.vfp + vfp_div * m.vfp_div + neon * m.neon;
  }
};

}  // namespace zvp
