// FC layers and softmax of thesis section 5.2.4 (Figure 5.11, eq. 18) with instruction counting.
// The comment at each count names the Cortex-A9 instructions the statement compiles to; loop
// invariants (pointers, constants) are in registers, loops count down with subs/bne. The plain,
// Figure 5.11 and GEMV layers, exp_vfp and the softmax are the loops of fc_layers_core.h. In the
// Cortex-A9 build (ZVP_BAREMETAL: the firmware of cnn_vgg16 in cpu.mode = iss) this file is
// compiled too, with the counts compiled away (NoCounts): the code itself runs and is timed.
#include "firmware/kernels/fc_layers.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "firmware/kernels/fc_layers_core.h"
#if !defined(ZVP_BAREMETAL)
#include "firmware/kernels/neon_emu.h"
#endif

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

#if defined(ZVP_BAREMETAL)
using Counter = kernel_counts::NoCounts;
void add_to(const Counter&, InstrMix&) {}
void add_layer_traffic(const FcLayerShape&, InstrMix&) {}
#else
using Counter = kernel_counts::Counts;
using fc_core::relu_quant;

// The counts of a core loop into the mix.
void add_to(const Counter& n, InstrMix& m) {
  m.alu += n.alu, m.mul += n.mul, m.load += n.load, m.store += n.store, m.branch += n.branch;
  m.neon += n.neon, m.vfp += n.vfp, m.vfp_div += n.vfp_div;
}

void add_layer_traffic(const FcLayerShape& s, InstrMix& mix) {
  mix.dram_read_bytes += static_cast<uint64_t>(s.inputs) * s.outputs;
  if (s.input_in_dram) mix.dram_read_bytes += s.inputs;
}
#endif

}  // namespace

void fc_layer_plain(const FcLayerShape& s, const int8_t* weights, const int8_t* in, int32_t* acc,
                    int8_t* out, InstrMix& mix) {
  s.validate();
  Counter n;
  fc_core::layer_plain(weights, in, s.inputs, s.outputs, s.quant_shift, acc, out, n);
  add_to(n, mix);
  add_layer_traffic(s, mix);
}

void fc_layer_neon(const FcLayerShape& s, const int8_t* weights, const int8_t* in, int32_t* acc,
                   int8_t* out, InstrMix& mix) {
  s.validate();
  Counter n;
  fc_core::layer_neon(weights, in, s.inputs, s.outputs, s.quant_shift, acc, out, n);
  add_to(n, mix);
  add_layer_traffic(s, mix);
}

#if !defined(ZVP_BAREMETAL)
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

#endif

void fc_gemv_check_weights(const FcLayerShape& s, const int8_t* weights) {
  const size_t nw = static_cast<size_t>(s.inputs) * s.outputs;
  for (size_t i = 0; i < nw; ++i)
    if (weights[i] == -128)
      throw std::invalid_argument("fc_layer_neon_gemv: weight " + std::to_string(i) +
                                  " (output " + std::to_string(i / s.inputs) + ", input " +
                                  std::to_string(i % s.inputs) +
                                  ") = -128: the kernel sums two products per 16-bit lane and "
                                  "needs weights in [-127, 127]");
}

void fc_layer_neon_gemv(const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                        int32_t* acc, int8_t* out, InstrMix& mix) {
  s.validate();
#if !defined(ZVP_BAREMETAL)  // the ARM program's weights are checked where they are made
  fc_gemv_check_weights(s, weights);
#endif
  Counter n;
  fc_core::layer_gemv<kFcGemvRows>(weights, in, s.inputs, s.outputs, s.quant_shift, acc, out, n);
  add_to(n, mix);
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
  Counter n;
  const float e = fc_core::exp_vfp(x, n);
  add_to(n, mix);
  return e;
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
  Counter c;
  fc_core::softmax_plain(in, n, nf, out, c);
  add_to(c, mix);
}

void softmax_neon(const int8_t* in, unsigned n, unsigned nf, float* out, InstrMix& mix) {
  check_softmax_args(n, nf, 8);
  Counter c;
  fc_core::softmax_neon(in, n, nf, out, c);
  add_to(c, mix);
}

}  // namespace zvp
