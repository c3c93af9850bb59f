// Fully connected layers and softmax on the PS, thesis section 5.2.4 (Figure 5.11, eq. 18).
//
// Every kernel computes the real int8 / float result and counts, per instruction class, what
// the Cortex-A9 executes for the code as written (the loop bodies in fc_layers.cpp carry the
// instruction each count stands for). Instruction classes are those of zvp::InstrMix.
//
// NEON counting convention: `neon` counts D-register operations, so an instruction on Q
// registers (128 bit: vmull.s8 q, vaddw.s16 q, vpadal.s16 q, vadd.f32 q, vmov.i32 q) counts 2,
// one on D registers or a lane move (vmov.32 r, d[x]) counts 1. vget_high/vget_low and
// vreinterpret are register views and cost nothing. NEON loads (vld1) count as `load`.
//
// Memory: the weights (123.6 MB for the three VGG-16 layers) do not fit the 512 KB L2 and
// stream from DDR: every weight byte counts in dram_read_bytes. The ifmap of a layer counts
// once when it comes from DDR (first FC layer: written by the PL); outputs stay in the caches.
#pragma once
#include <cstdint>
#include <vector>

#include "platform/sim/cost_model.h"

namespace zvp {

struct FcLayerShape {
  unsigned inputs = 0;        // Mc*Kc*Kc of Figure 5.11; a multiple of 8 (one 64-bit packet)
  unsigned outputs = 0;       // Nc
  unsigned quant_shift = 24;  // ReLU, then acc >> quant_shift saturated to 0..127 (Figure 5.11)
  bool input_in_dram = false;
  // Throws std::invalid_argument naming the parameter, its value and what is accepted.
  void validate() const;
};

// The VGG-16 FC layers: 25088->4096, 4096->4096, 4096->1000 (the first reads its ifmap from DDR).
std::vector<FcLayerShape> vgg16_fc_layers();

// weights: outputs x inputs, row-major (the coefficients of output j are contiguous, read in
// 64-bit packets); in: inputs; acc: outputs raw int32 accumulators (wrapping modulo 2^32, as the
// 32-bit NEON lanes do); out: outputs, ReLU + quantisation to 8 bits.
// Plain scalar code (ldrsb, ldrsb, mla per MAC): the golden model of the NEON versions.
void fc_layer_plain(const FcLayerShape& s, const int8_t* weights, const int8_t* in, int32_t* acc,
                    int8_t* out, InstrMix& mix);
// Figure 5.11: vmull_s8, then vaddw_s16 of the high and of the low half into two int32x4
// accumulators, lane-by-lane reduction.
void fc_layer_neon(const FcLayerShape& s, const int8_t* weights, const int8_t* in, int32_t* acc,
                   int8_t* out, InstrMix& mix);
// Variant with one vpadal.s16 per packet instead of two vaddw.s16, vpadd reduction (host only).
void fc_layer_neon_pairwise(const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                            int32_t* acc, int8_t* out, InstrMix& mix);

// The FC layer as a tuned int8 NEON GEMV is written: kFcGemvRows output rows at a time share
// every input load; per 16 inputs and row one vld1.8 {d,d} of weights, vmull.s8 + vmlal.s8 (two
// products per 16-bit lane) and one vpadal.s16 into the row's int32x4 accumulator; one pld per
// row and 32-byte line of weights (the weights stream from DDR). Two products share a 16-bit
// lane, which is exact only if no weight is -128 (|w*x| <= 127*128, two of them <= 32512): the
// weights must be quantised to [-127, 127] (symmetric int8, as int8 GEMM libraries require);
// a weight of -128 throws std::invalid_argument. Bit-exact with fc_layer_plain otherwise.
constexpr unsigned kFcGemvRows = 4;
// std::invalid_argument naming the first weight of -128 (the check fc_layer_neon_gemv makes).
void fc_gemv_check_weights(const FcLayerShape& s, const int8_t* weights);
void fc_layer_neon_gemv(const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                        int32_t* acc, int8_t* out, InstrMix& mix);

// Which NEON FC kernel a system runs (config value in parentheses).
enum class FcKernel {
  kFigure511,  // "figure_5_11": the kernel of Figure 5.11 as printed (fc_layer_neon)
  kGemv,       // "gemv": fc_layer_neon_gemv
};
void fc_layer_run(FcKernel k, const FcLayerShape& s, const int8_t* weights, const int8_t* in,
                  int32_t* acc, int8_t* out, InstrMix& mix);

// exp(x) in single precision as a VFPv3 sequence: Cody-Waite range reduction x = k*ln2 + r,
// |r| <= ln2/2, degree-7 Horner polynomial for exp(r), scaling by 2^k through the exponent field.
// Accurate to a few ulp for -87 <= x <= 88; below it returns 0, above it +inf.
// Counted per call as executed (the in-range path is 28 vfp, 2 alu, 4 branch: call, return and
// two range checks; see fc_layers.cpp for the instruction of each count).
float exp_vfp(float x, InstrMix& mix);
InstrMix exp_vfp_mix();  // the mix of one exp_vfp call on the in-range path

// Softmax of eq. (18) over n int8 values with nf fractional bits: L[i] = exp(in[i]/2^nf) / sum.
// Plain VFP code, sequential sum. nf in 1..15 (nf = 0 would overflow float for in = 127).
void softmax_plain(const int8_t* in, unsigned n, unsigned nf, float* out, InstrMix& mix);
// Figure 5.11: exps into two float32x4 vectors per 8 values, vaddq_f32, lane sums into totsum,
// vmulq_n_f32 by 1/totsum. n must be a multiple of 8.
void softmax_neon(const int8_t* in, unsigned n, unsigned nf, float* out, InstrMix& mix);

}  // namespace zvp
