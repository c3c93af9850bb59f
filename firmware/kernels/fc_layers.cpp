// FC layers and softmax of thesis section 5.2.4 (Figure 5.11, eq. 18) with instruction counting.
// The comment at each count names the Cortex-A9 instructions the statement compiles to; loop
// invariants (pointers, constants) are in registers, loops count down with subs/bne. The plain
// and the Figure 5.11 layer are the loops of fc_layers_core.h (also built for the A9).
#include "firmware/kernels/fc_layers.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "firmware/kernels/fc_layers_core.h"
#include "firmware/kernels/neon_emu.h"

namespace zvp {

void FcLayerShape::validate() const {
  if (inputs == 0 || inputs % 8 != 0)
    throw std::invalid_argument("fc.inputs = " + std::to_string(inputs) +
                                ": must be a positive multiple of 8 (64-bit packets)");
  if (outputs == 0)
    throw std::invalid_argument("fc.outputs = " + std::to_string(outputs) + ": must be > 0");
  if (quant_shift < 1 || quant_shift > 31)
    throw std::invalid_argument("fc.quant_shift = " + std::to_string(quant_shift) +
                                ": accepted 1..31");
}

std::vector<FcLayerShape> vgg16_fc_layers() {
  FcLayerShape fc6, fc7, fc8;
  fc6.inputs = 25088, fc6.outputs = 4096, fc6.input_in_dram = true;
  fc7.inputs = 4096, fc7.outputs = 4096;
  fc8.inputs = 4096, fc8.outputs = 1000;
  return {fc6, fc7, fc8};
}

namespace {

using fc_core::relu_quant;

// The counts of a core loop into the mix.
void add_to(const kernel_counts::Counts& n, InstrMix& m) {
  m.alu += n.alu, m.mul += n.mul, m.load += n.load, m.store += n.store, m.branch += n.branch;
  m.neon += n.neon;
}

void add_layer_traffic(const FcLayerShape& s, InstrMix& mix) {
  mix.dram_read_bytes += static_cast<uint64_t>(s.inputs) * s.outputs;
  if (s.input_in_dram) mix.dram_read_bytes += s.inputs;
}

}  // namespace

void fc_layer_plain(const FcLayerShape& s, const int8_t* weights, const int8_t* in, int32_t* acc,
                    int8_t* out, InstrMix& mix) {
  s.validate();
  kernel_counts::Counts n;
  fc_core::layer_plain(weights, in, s.inputs, s.outputs, s.quant_shift, acc, out, n);
  add_to(n, mix);
  add_layer_traffic(s, mix);
}

void fc_layer_neon(const FcLayerShape& s, const int8_t* weights, const int8_t* in, int32_t* acc,
                   int8_t* out, InstrMix& mix) {
  s.validate();
  kernel_counts::Counts n;
  fc_core::layer_neon(weights, in, s.inputs, s.outputs, s.quant_shift, acc, out, n);
  add_to(n, mix);
  add_layer_traffic(s, mix);
}

void fc_layer_neon_pairwise(const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                            int32_t* acc, int8_t* out, InstrMix& mix) {
  s.validate();
  uint64_t alu = 0, neon = 0, load = 0, store = 0, branch = 0;
  const unsigned npc = s.inputs / 8;
  const int8_t* wp = weights;
  for (unsigned j = 0; j < s.outputs; ++j) {
    // vmov.i32 q8,#0 (2); mov xp,in; mov cnt,#nPC
    neon::int32x4_t vecsum = neon::vdupq_n_s32(0);
    neon += 2, alu += 2;
    const int8_t* xp = in;
    for (unsigned i = 0; i < npc; ++i) {
      // vld1.8 {d0},[wp]!; vld1.8 {d1},[xp]!; vmull.s8 q1,d0,d1 (2); vpadal.s16 q8,q1 (2);
      // subs cnt; bne
      const neon::int16x8_t prod_q = neon::vmull_s8(neon::vld1_s8(wp), neon::vld1_s8(xp));
      vecsum = neon::vpadalq_s16(vecsum, prod_q);
      wp += 8, xp += 8;
      load += 2, neon += 4, alu += 1, branch += 1;
    }
    // vpadd.i32 d16,d16,d17; vpadd.i32 d16,d16,d16; vmov.32 a,d16[0]
    const neon::int32x2_t half =
        neon::vpadd_s32(neon::vget_low_s32(vecsum), neon::vget_high_s32(vecsum));
    acc[j] = neon::vget_lane_s32(neon::vpadd_s32(half, half), 0);
    neon += 3;
    out[j] = relu_quant(acc[j], s.quant_shift);
    // str a; cmp/movlt/usatge; strb; subs j; bne
    store += 2, alu += 4, branch += 1;
  }
  mix.alu += alu, mix.neon += neon, mix.load += load, mix.store += store, mix.branch += branch;
  add_layer_traffic(s, mix);
}

void fc_layer_neon_gemv(const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                        int32_t* acc, int8_t* out, InstrMix& mix) {
  s.validate();
  const size_t nw = static_cast<size_t>(s.inputs) * s.outputs;
  for (size_t i = 0; i < nw; ++i)
    if (weights[i] == -128)
      throw std::invalid_argument("fc_layer_neon_gemv: weight " + std::to_string(i) +
                                  " (output " + std::to_string(i / s.inputs) + ", input " +
                                  std::to_string(i % s.inputs) +
                                  ") = -128: the kernel sums two products per 16-bit lane and "
                                  "needs weights in [-127, 127]");
  uint64_t alu = 0, neon = 0, load = 0, store = 0, branch = 0;
  constexpr unsigned R = kFcGemvRows;
  const unsigned n = s.inputs;
  for (unsigned j0 = 0; j0 < s.outputs; j0 += R) {
    const unsigned rows = std::min(R, s.outputs - j0);
    // vmov.i32 q8..q8+rows-1,#0 (2 each); mov xp,in; add w1,w0,#n ... (rows-1); mov cnt,#n/32
    neon::int32x4_t vacc[R];
    for (unsigned r = 0; r < rows; ++r) vacc[r] = neon::vdupq_n_s32(0);
    neon += 2 * rows, alu += 2 + (rows - 1);
    const int8_t* wrow[R];
    for (unsigned r = 0; r < rows; ++r) wrow[r] = weights + static_cast<size_t>(j0 + r) * n;
    unsigned i = 0;
    auto step16 = [&]() {
      // vld1.8 {d0,d1},[xp]!: 16 inputs for every row
      const neon::int8x8_t x0 = neon::vld1_s8(in + i), x1 = neon::vld1_s8(in + i + 8);
      load += 1;
      for (unsigned r = 0; r < rows; ++r) {
        // vld1.8 {d2,d3},[wr]!; vmull.s8 q12,d2,d0 (2); vmlal.s8 q12,d3,d1 (2);
        // vpadal.s16 q8+r,q12 (2)
        const int8_t* w = wrow[r] + i;
        neon::int16x8_t p = neon::vmull_s8(neon::vld1_s8(w), x0);
        p = neon::vmlal_s8(p, neon::vld1_s8(w + 8), x1);
        vacc[r] = neon::vpadalq_s16(vacc[r], p);
      }
      load += rows, neon += 6 * rows;
      i += 16;
    };
    for (; i + 32 <= n;) {
      // Loop body unrolled twice (32 inputs): pld [wr,#ahead] once per row (one 32-byte line
      // of its weights); subs cnt; bne
      step16();
      step16();
      load += rows, alu += 1, branch += 1;
    }
    if (i + 16 <= n) step16();
    if (i < n) {  // 8 inputs left: vld1.8 {d0}; per row vld1.8 {d2}; vmull (2); vpadal (2)
      const neon::int8x8_t x0 = neon::vld1_s8(in + i);
      load += 1;
      for (unsigned r = 0; r < rows; ++r)
        vacc[r] = neon::vpadalq_s16(vacc[r], neon::vmull_s8(neon::vld1_s8(wrow[r] + i), x0));
      load += rows, neon += 4 * rows;
    }
    // Reduction: vpadd.i32 d,dlo,dhi per row (1), then vpadd of row pairs (1 per pair):
    // q8 = acc[j0 .. j0+3]; vst1.32 {q8},[accp]!
    for (unsigned r = 0; r < rows; ++r) {
      const neon::int32x2_t h =
          neon::vpadd_s32(neon::vget_low_s32(vacc[r]), neon::vget_high_s32(vacc[r]));
      acc[j0 + r] = neon::vget_lane_s32(neon::vpadd_s32(h, h), 0);
    }
    neon += rows + (rows + 1) / 2, store += 1;
    // Per row: vmov.32 a,d16[x] (1); cmp/movlt/usatge (3); strb
    for (unsigned r = 0; r < rows; ++r) out[j0 + r] = relu_quant(acc[j0 + r], s.quant_shift);
    neon += rows, alu += 3 * rows, store += rows;
    // next rows: mov w0,w3 (past the group's last row); subs j; bne
    alu += 2, branch += 1;
  }
  mix.alu += alu, mix.neon += neon, mix.load += load, mix.store += store, mix.branch += branch;
  add_layer_traffic(s, mix);
}

void fc_layer_run(FcKernel k, const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                  int32_t* acc, int8_t* out, InstrMix& mix) {
  if (k == FcKernel::kGemv)
    fc_layer_neon_gemv(s, weights, in, acc, out, mix);
  else
    fc_layer_neon(s, weights, in, acc, out, mix);
}

float exp_vfp(float x, InstrMix& mix) {
  // bl exp_vfp ... bx lr
  mix.branch += 2;
  // vcmp.f32 x,#hi; vmrs APSR_nzcv,fpscr; bgt
  mix.vfp += 2, mix.branch += 1;
  if (x > 88.0f) return std::numeric_limits<float>::infinity();
  // vcmp.f32 x,#lo; vmrs; blt
  mix.vfp += 2, mix.branch += 1;
  if (x < -87.0f) return 0.0f;
  constexpr float kLog2e = 1.44269504088896341f;
  constexpr float kRound = 12582912.0f;         // 1.5 * 2^23: adding it rounds to an integer
  constexpr float kLn2Hi = 0.693145751953125f;  // 16 significant bits: k * kLn2Hi is exact
  constexpr float kLn2Lo = 1.42860676533018570e-06f;
  // vmul t,x,log2e; vadd t,t,round; vsub kf,t,round
  const float t = x * kLog2e + kRound;
  const float kf = t - kRound;
  mix.vfp += 3;
  // vcvt.s32.f32 sk,kf; vmov k,sk
  const int k = static_cast<int>(kf);
  mix.vfp += 2;
  // vmls r,kf,ln2hi (r in x's register); vmls r,kf,ln2lo
  float r = x - kf * kLn2Hi;
  r = r - kf * kLn2Lo;
  mix.vfp += 2;
  // Horner, p = c7; then 7 x (vmov acc,#c_k; vmla acc,p,r)
  constexpr float c[8] = {1.0f,      1.0f,       0.5f,       1.0f / 6,
                          1.0f / 24, 1.0f / 120, 1.0f / 720, 1.0f / 5040};
  float p = c[7];
  mix.vfp += 1;
  for (int i = 6; i >= 0; --i) {
    p = c[i] + p * r;
    mix.vfp += 2;
  }
  // add e,k,#127; lsl e,e,#23; vmov s,e; vmul p,p,s
  const uint32_t bits = static_cast<uint32_t>(k + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  mix.alu += 2, mix.vfp += 2;
  return p * scale;
}

InstrMix exp_vfp_mix() {
  InstrMix m;
  exp_vfp(0.5f, m);
  return m;
}

namespace {
void check_softmax_args(unsigned n, unsigned nf, unsigned multiple) {
  if (n == 0 || n % multiple != 0)
    throw std::invalid_argument("softmax.n = " + std::to_string(n) +
                                ": must be a positive multiple of " + std::to_string(multiple));
  if (nf < 1 || nf > 15)
    throw std::invalid_argument("softmax.nf = " + std::to_string(nf) + ": accepted 1..15");
}
}  // namespace

void softmax_plain(const int8_t* in, unsigned n, unsigned nf, float* out, InstrMix& mix) {
  check_softmax_args(n, nf, 1);
  const float scale = 1.0f / static_cast<float>(1u << nf);  // exact power of two
  // vmov scale,#imm; vmov totsum,#0
  mix.vfp += 2;
  float totsum = 0.0f;
  for (unsigned i = 0; i < n; ++i) {
    // ldrsb; vmov s,r; vcvt.f32.s32; vmul (x / 2^nf)
    const float e = exp_vfp(static_cast<float>(in[i]) * scale, mix);
    mix.load += 1, mix.vfp += 3;
    // vstr e,[out]; vadd totsum; subs; bne
    out[i] = e;
    totsum += e;
    mix.store += 1, mix.vfp += 1, mix.alu += 1, mix.branch += 1;
  }
  // vdiv inv,#1,totsum
  const float inv = 1.0f / totsum;
  mix.vfp_div += 1, mix.vfp += 1;
  for (unsigned i = 0; i < n; ++i) {
    // vldr; vmul; vstr; subs; bne
    out[i] *= inv;
    mix.load += 1, mix.vfp += 1, mix.store += 1, mix.alu += 1, mix.branch += 1;
  }
}

void softmax_neon(const int8_t* in, unsigned n, unsigned nf, float* out, InstrMix& mix) {
  check_softmax_args(n, nf, 8);
  const float scale = 1.0f / static_cast<float>(1u << nf);
  mix.vfp += 2;
  float totsum = 0.0f;
  for (unsigned j = 0; j < n / 8; ++j) {
    neon::float32x4_t vexp, vexp2;
    for (int i = 0; i < 4; ++i) {
      // twice: ldrsb; vmov; vcvt; vmul; bl exp; vstr into vexp[j][i] / vexp2[j][i]
      vexp.v[i] = exp_vfp(static_cast<float>(in[8 * j + i]) * scale, mix);
      vexp2.v[i] = exp_vfp(static_cast<float>(in[8 * j + i + 4]) * scale, mix);
      // loop i: add; cmp; bne
      mix.load += 2, mix.vfp += 6, mix.store += 2, mix.alu += 2, mix.branch += 1;
    }
    std::memcpy(out + 8 * j, vexp.v, sizeof vexp.v);
    std::memcpy(out + 8 * j + 4, vexp2.v, sizeof vexp2.v);
    // vld1.32 {q0}; vld1.32 {q1}; vadd.f32 q2,q0,q1 (2); 4 x vadd.f32 totsum,totsum,s(lane)
    const neon::float32x4_t sumexp = neon::vaddq_f32(vexp, vexp2);
    totsum = totsum + sumexp.v[0] + sumexp.v[1] + sumexp.v[2] + sumexp.v[3];
    mix.load += 2, mix.neon += 2, mix.vfp += 4;
    // loop j: add; cmp; bne
    mix.alu += 2, mix.branch += 1;
  }
  const float inv = 1.0f / totsum;
  mix.vfp_div += 1, mix.vfp += 1;
  for (unsigned j = 0; j < n / 8; ++j) {
    neon::float32x4_t a, b;
    std::memcpy(a.v, out + 8 * j, sizeof a.v);
    std::memcpy(b.v, out + 8 * j + 4, sizeof b.v);
    a = neon::vmulq_n_f32(a, inv);
    b = neon::vmulq_n_f32(b, inv);
    std::memcpy(out + 8 * j, a.v, sizeof a.v);
    std::memcpy(out + 8 * j + 4, b.v, sizeof b.v);
    // vld1.32 x2; vmul.f32 q,q,d[0] x2 (2 each); vst1.32 x2; subs; bne
    mix.load += 2, mix.neon += 4, mix.store += 2, mix.alu += 1, mix.branch += 1;
  }
}

}  // namespace zvp
