// The loops of the int8 FC layers and of the softmax (fc_layers.h) with no C++ library: the same
// source is the host kernel (counting the Cortex-A9 instructions of each statement,
// kernel_counts.h) and the Cortex-A9 code of firmware/arm (NoCounts). On the host the NEON
// intrinsics are the lane emulation of neon_emu.h, on the A9 the compiler's <arm_neon.h>. The
// shape checks are the caller's (inputs a positive multiple of 8, outputs > 0, quant_shift
// 1..31; the GEMV's weights in [-127, 127]; softmax n a positive multiple of 1 or 8, nf 1..15).
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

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

// The tuned int8 NEON GEMV (fc_layer_neon_gemv of fc_layers.h): kRows output rows share every
// input load, two products per 16-bit lane (vmull.s8 + vmlal.s8), one vpadal.s16 per row and
// 16 inputs; one pld per row and 32-byte line of weights.
template <unsigned kRows, class N>
void layer_gemv(const int8_t* weights, const int8_t* in, unsigned inputs, unsigned outputs,
                unsigned shift, int32_t* acc, int8_t* out, N& n) {
  const unsigned R = kRows;
  for (unsigned j0 = 0; j0 < outputs; j0 += R) {
    const unsigned rows = outputs - j0 < R ? outputs - j0 : R;
    // vmov.i32 q8..q8+rows-1,#0 (2 each); mov xp,in; add w1,w0,#n ... (rows-1); mov cnt,#n/32
    int32x4_t vacc[kRows];
    for (unsigned r = 0; r < rows; ++r) vacc[r] = vdupq_n_s32(0);
    n.neon += 2 * rows, n.alu += 2 + (rows - 1);
    const int8_t* wrow[kRows];
    for (unsigned r = 0; r < rows; ++r) wrow[r] = weights + static_cast<size_t>(j0 + r) * inputs;
    unsigned i = 0;
    auto step16 = [&]() {
      // vld1.8 {d0,d1},[xp]!: 16 inputs for every row
      const int8x8_t x0 = vld1_s8(in + i), x1 = vld1_s8(in + i + 8);
      n.load += 1;
      for (unsigned r = 0; r < rows; ++r) {
        // vld1.8 {d2,d3},[wr]!; vmull.s8 q12,d2,d0 (2); vmlal.s8 q12,d3,d1 (2);
        // vpadal.s16 q8+r,q12 (2)
        const int8_t* w = wrow[r] + i;
        int16x8_t p = vmull_s8(vld1_s8(w), x0);
        p = vmlal_s8(p, vld1_s8(w + 8), x1);
        vacc[r] = vpadalq_s16(vacc[r], p);
      }
      n.load += rows, n.neon += 6 * rows;
      i += 16;
    };
    for (; i + 32 <= inputs;) {
      // Loop body unrolled twice (32 inputs): pld [wr,#ahead] once per row (one 32-byte line
      // of its weights); subs cnt; bne
#if defined(__ARM_NEON)
      for (unsigned r = 0; r < rows; ++r) __builtin_prefetch(wrow[r] + i + 256);
#endif
      step16();
      step16();
      n.load += rows, n.alu += 1, n.branch += 1;
    }
    if (i + 16 <= inputs) step16();
    if (i < inputs) {  // 8 inputs left: vld1.8 {d0}; per row vld1.8 {d2}; vmull (2); vpadal (2)
      const int8x8_t x0 = vld1_s8(in + i);
      n.load += 1;
      for (unsigned r = 0; r < rows; ++r) vacc[r] = vpadalq_s16(vacc[r], vmull_s8(vld1_s8(wrow[r] + i), x0));
      n.load += rows, n.neon += 4 * rows;
    }
    // Reduction: vpadd.i32 d,dlo,dhi per row (1), then vpadd of row pairs (1 per pair):
    // q8 = acc[j0 .. j0+3]; vst1.32 {q8},[accp]!
    for (unsigned r = 0; r < rows; ++r) {
      const int32x2_t h = vpadd_s32(vget_low_s32(vacc[r]), vget_high_s32(vacc[r]));
      acc[j0 + r] = vget_lane_s32(vpadd_s32(h, h), 0);
    }
    n.neon += rows + (rows + 1) / 2, n.store += 1;
    // Per row: vmov.32 a,d16[x] (1); cmp/movlt/usatge (3); strb
    for (unsigned r = 0; r < rows; ++r) out[j0 + r] = relu_quant(acc[j0 + r], shift);
    n.neon += rows, n.alu += 3 * rows, n.store += rows;
    // next rows: mov w0,w3 (past the group's last row); subs j; bne
    n.alu += 2, n.branch += 1;
  }
}

// exp(x) in single precision as a VFPv3 sequence (exp_vfp of fc_layers.h): Cody-Waite range
// reduction, degree-7 Horner polynomial, scaling by 2^k through the exponent field.
template <class N>
float exp_vfp(float x, N& n) {
  // bl exp_vfp ... bx lr
  n.branch += 2;
  // vcmp.f32 x,#hi; vmrs APSR_nzcv,fpscr; bgt
  n.vfp += 2, n.branch += 1;
  if (x > 88.0f) return __builtin_inff();
  // vcmp.f32 x,#lo; vmrs; blt
  n.vfp += 2, n.branch += 1;
  if (x < -87.0f) return 0.0f;
  const float kLog2e = 1.44269504088896341f;
  const float kRound = 12582912.0f;         // 1.5 * 2^23: adding it rounds to an integer
  const float kLn2Hi = 0.693145751953125f;  // 16 significant bits: k * kLn2Hi is exact
  const float kLn2Lo = 1.42860676533018570e-06f;
  // vmul t,x,log2e; vadd t,t,round; vsub kf,t,round
  const float t = x * kLog2e + kRound;
  const float kf = t - kRound;
  n.vfp += 3;
  // vcvt.s32.f32 sk,kf; vmov k,sk
  const int k = static_cast<int>(kf);
  n.vfp += 2;
  // vmls r,kf,ln2hi (r in x's register); vmls r,kf,ln2lo
  float r = x - kf * kLn2Hi;
  r = r - kf * kLn2Lo;
  n.vfp += 2;
  // Horner, p = c7; then 7 x (vmov acc,#c_k; vmla acc,p,r)
  const float c[8] = {1.0f, 1.0f, 0.5f, 1.0f / 6, 1.0f / 24, 1.0f / 120, 1.0f / 720, 1.0f / 5040};
  float p = c[7];
  n.vfp += 1;
  for (int i = 6; i >= 0; --i) {
    p = c[i] + p * r;
    n.vfp += 2;
  }
  // add e,k,#127; lsl e,e,#23; vmov s,e; vmul p,p,s
  const uint32_t bits = static_cast<uint32_t>(k + 127) << 23;
  float scale;
  memcpy(&scale, &bits, sizeof scale);
  n.alu += 2, n.vfp += 2;
  return p * scale;
}

// Softmax of eq. (18), plain VFP code, sequential sum.
template <class N>
void softmax_plain(const int8_t* in, unsigned cnt, unsigned nf, float* out, N& n) {
  const float scale = 1.0f / static_cast<float>(1u << nf);  // exact power of two
  // vmov scale,#imm; vmov totsum,#0
  n.vfp += 2;
  float totsum = 0.0f;
  for (unsigned i = 0; i < cnt; ++i) {
    // ldrsb; vmov s,r; vcvt.f32.s32; vmul (x / 2^nf)
    const float e = exp_vfp(static_cast<float>(in[i]) * scale, n);
    n.load += 1, n.vfp += 3;
    // vstr e,[out]; vadd totsum; subs; bne
    out[i] = e;
    totsum += e;
    n.store += 1, n.vfp += 1, n.alu += 1, n.branch += 1;
  }
  // vdiv inv,#1,totsum
  const float inv = 1.0f / totsum;
  n.vfp_div += 1, n.vfp += 1;
  for (unsigned i = 0; i < cnt; ++i) {
    // vldr; vmul; vstr; subs; bne
    out[i] *= inv;
    n.load += 1, n.vfp += 1, n.store += 1, n.alu += 1, n.branch += 1;
  }
}

// Figure 5.11: exps into two float32x4 vectors per 8 values, vaddq_f32, lane sums into totsum,
// vmulq_n_f32 by 1/totsum (cnt a multiple of 8).
template <class N>
void softmax_neon(const int8_t* in, unsigned cnt, unsigned nf, float* out, N& n) {
  const float scale = 1.0f / static_cast<float>(1u << nf);
  n.vfp += 2;
  float totsum = 0.0f;
  for (unsigned j = 0; j < cnt / 8; ++j) {
    float* o = out + 8 * j;
    for (int i = 0; i < 4; ++i) {
      // twice: ldrsb; vmov; vcvt; vmul; bl exp; vstr into vexp[j][i] / vexp2[j][i]
      o[i] = exp_vfp(static_cast<float>(in[8 * j + i]) * scale, n);
      o[i + 4] = exp_vfp(static_cast<float>(in[8 * j + i + 4]) * scale, n);
      // loop i: add; cmp; bne
      n.load += 2, n.vfp += 6, n.store += 2, n.alu += 2, n.branch += 1;
    }
    // vld1.32 {q0}; vld1.32 {q1}; vadd.f32 q2,q0,q1 (2); 4 x vadd.f32 totsum,totsum,s(lane)
    const float32x4_t sumexp = vaddq_f32(vld1q_f32(o), vld1q_f32(o + 4));
    totsum = totsum + vgetq_lane_f32(sumexp, 0) + vgetq_lane_f32(sumexp, 1) + vgetq_lane_f32(sumexp, 2) +
             vgetq_lane_f32(sumexp, 3);
    n.load += 2, n.neon += 2, n.vfp += 4;
    // loop j: add; cmp; bne
    n.alu += 2, n.branch += 1;
  }
  const float inv = 1.0f / totsum;
  n.vfp_div += 1, n.vfp += 1;
  for (unsigned j = 0; j < cnt / 8; ++j) {
    float* o = out + 8 * j;
    // vld1.32 x2; vmul.f32 q,q,d[0] x2 (2 each); vst1.32 x2; subs; bne
    vst1q_f32(o, vmulq_n_f32(vld1q_f32(o), inv));
    vst1q_f32(o + 4, vmulq_n_f32(vld1q_f32(o + 4), inv));
    n.load += 2, n.neon += 4, n.store += 2, n.alu += 1, n.branch += 1;
  }
}

}  // namespace fc_core
}  // namespace zvp
