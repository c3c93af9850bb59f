// The CEs' dot products of the reconfigurable CNN core (dot-product evaluation, netlist_eval off):
// int16 windows against int16 coefficients, exact in 32 bits (at most 392 products of an 8-bit
// value and an 8-bit coefficient), so any summation order gives the same totals.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace zvp::cnn_reconf {

// out[n] = sum of win[i] * coef[n * stride + i], i < len, for the tn (1..8) CEs; len is a multiple
// of 16. The fastest kernel of the host, chosen at start-up.
using CeDotsFn = void (*)(const int16_t* win, const int16_t* coef, size_t stride, size_t len, unsigned tn,
                          int32_t* out);
extern const CeDotsFn ce_dots_padded;
// Every padded kernel this host can run, by name (the portable one first): for tests.
struct CeDotsKernel {
  std::string name;
  CeDotsFn fn;
};
std::vector<CeDotsKernel> ce_dots_padded_kernels();

// The paired coefficient layout of the fast kernel: the coefficients of CEs 2p and 2p+1 for the
// values 16b .. 16b+15 lie side by side in block (b, p), at (b * pairs + p) * 32 with
// pairs = ceil(tn/2) (CE tn of an odd tn reads zeros). Sixteen window values are then one
// broadcast against every CE pair, and each 32-bit lane of the sums belongs to one CE: the
// T_N totals come out of four accumulators instead of T_N.
inline size_t paired_pairs(unsigned tn) { return (tn + 1) / 2; }
inline size_t paired_index(unsigned n, size_t i, unsigned tn) {
  return ((i / 16) * paired_pairs(tn) + n / 2) * 32 + (n % 2) * 16 + i % 16;
}
inline size_t paired_size(size_t len, unsigned tn) { return len / 16 * paired_pairs(tn) * 32; }
// out[n] = sum of win[i] * c[n][i], i < len, with c in the paired layout; one kernel per (len, tn).
using CePairedFn = void (*)(const int16_t* win, const int16_t* coef, int32_t* out);
// The paired kernel of len (a multiple of 16, at most kPairedMaxLen) and an even tn (2..8), or
// nullptr when the host has no AVX-512 VNNI or for other shapes: then ce_dots_padded on the plain
// layout is the kernel.
constexpr size_t kPairedMaxLen = 112;
CePairedFn ce_dots_paired_for(size_t len, unsigned tn);

}  // namespace zvp::cnn_reconf
