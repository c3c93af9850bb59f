// The CEs' dot products of the reconfigurable CNN core (dot-product evaluation, netlist_eval off):
// int16 windows against int16 coefficients, exact in 32 bits (at most 392 products of an 8-bit
// value and an 8-bit coefficient), so any summation order gives the same totals.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace zvp::cnn_reconf {

// Sum of a[i] * b[i], i < n.
int32_t dot(const int16_t* a, const int16_t* b, size_t n);
// out[n] = dot(win, coef + n * stride, len) for the tn (1..8) CEs.
void ce_dots(const int16_t* win, const int16_t* coef, size_t stride, size_t len, unsigned tn, int32_t* out);
// The same for len a multiple of 16, with the fastest kernel of the host (chosen at start-up).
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
