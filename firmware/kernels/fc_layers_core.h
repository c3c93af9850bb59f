// The loops of the int8 FC layer (fc_layers.h) with no C++ library: the same source is the host
// kernel (counting the Cortex-A9 instructions of each statement, kernel_counts.h) and the
// Cortex-A9 program of firmware/arm (NoCounts). On the host the NEON intrinsics are the lane
// emulation of neon_emu.h, on the A9 the compiler's <arm_neon.h>. The shape checks are the
// caller's (inputs a positive multiple of 8, outputs > 0, quant_shift 1..31).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "firmware/kernels/kernel_counts.h"
#if defined(__ARM_NEON)
#include <arm_neon.h>
#else
#include "firmware/kernels/neon_emu.h"
#endif

namespace zvp {
namespace fc_core {

#if !defined(__ARM_NEON)
using namespace ::zvp::neon;
#endif

// ReLU then quantisation to 8 bits: "cmp acc,#0; movlt q,#0; usatge q,#7,acc,asr #shift".
inline int8_t relu_quant(int32_t acc, unsigned shift) {
  if (acc < 0) return 0;
  const int32_t q = acc >> shift;
  return static_cast<int8_t>(q > 127 ? 127 : q);
}

// Plain scalar code (ldrsb, ldrsb, mla per MAC): the golden model of the NEON versions.
template <class N>
void layer_plain(const int8_t* weights, const int8_t* in, unsigned inputs, unsigned outputs,
                 unsigned shift, int32_t* acc, int8_t* out, N& n) {
  const int8_t* wp = weights;
  for (unsigned j = 0; j < outputs; ++j) {
    // mov a,#0; mov xp,in; add end,xp,#inputs
    n.alu += 3;
    uint32_t a = 0;  // unsigned: the 32-bit register wraps
    for (unsigned i = 0; i < inputs; ++i) {
      // ldrsb w,[wp],#1; ldrsb x,[xp],#1; cmp xp,end; mla a,w,x,a; bne
      a += static_cast<uint32_t>(int32_t{wp[i]} * int32_t{in[i]});
      n.load += 2, n.alu += 1, n.mul += 1, n.branch += 1;
    }
    wp += inputs;
    acc[j] = static_cast<int32_t>(a);
    out[j] = relu_quant(acc[j], shift);
    // str a; cmp/movlt/usatge; strb; subs j; bne
    n.store += 2, n.alu += 4, n.branch += 1;
  }
}

// Figure 5.11: vmull_s8, then vaddw_s16 of the high and of the low half into two int32x4
// accumulators, lane-by-lane reduction.
template <class N>
void layer_neon(const int8_t* weights, const int8_t* in, unsigned inputs, unsigned outputs,
                unsigned shift, int32_t* acc, int8_t* out, N& n) {
  const unsigned npc = inputs / 8;
  const int8_t* wp = weights;
  for (unsigned j = 0; j < outputs; ++j) {
    // vmov.i32 q8,#0; vmov.i32 q9,#0 (Q: 2 each); mov xp,in; mov cnt,#nPC
    int32x4_t vecsum = vdupq_n_s32(0), vecsum2 = vdupq_n_s32(0);
    n.neon += 4, n.alu += 2;
    const int8_t* xp = in;
    for (unsigned i = 0; i < npc; ++i) {
      // vld1.8 {d0},[wp]!  (Coeff, Xil_In64 + vreinterpret_s8_s64)
      const int8x8_t coeff = vld1_s8(wp);
      // vld1.8 {d1},[xp]!  (Ifmap)
      const int8x8_t ifmap = vld1_s8(xp);
      wp += 8, xp += 8;
      // vmull.s8 q1,d0,d1 (2); vget_high/low are d3/d2: free; vaddw.s16 q8,q8,d3 (2);
      // vaddw.s16 q9,q9,d2 (2); subs cnt; bne
      const int16x8_t prod_q = vmull_s8(coeff, ifmap);
      vecsum = vaddw_s16(vecsum, vget_high_s16(prod_q));
      vecsum2 = vaddw_s16(vecsum2, vget_low_s16(prod_q));
      n.load += 2, n.neon += 6, n.alu += 1, n.branch += 1;
    }
    // simdsum[j] = 0 + vecsum[0] + ... + vecsum2[3]: mov a,#0; 8 x (vmov.32 r,dN[x]; add)
    uint32_t a = 0;
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum, 0));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum, 1));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum, 2));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum, 3));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum2, 0));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum2, 1));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum2, 2));
    a += static_cast<uint32_t>(vgetq_lane_s32(vecsum2, 3));
    n.alu += 1 + 8, n.neon += 8;
    acc[j] = static_cast<int32_t>(a);
    out[j] = relu_quant(acc[j], shift);
    // str a; cmp/movlt/usatge; strb; subs j; bne
    n.store += 2, n.alu += 4, n.branch += 1;
  }
}

}  // namespace fc_core
}  // namespace zvp
