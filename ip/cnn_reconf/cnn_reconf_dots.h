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

}  // namespace zvp::cnn_reconf
