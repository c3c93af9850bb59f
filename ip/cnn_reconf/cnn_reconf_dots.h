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

// The byte kernel (AVX-512 VNNI, four byte products per 32-bit lane): the window's values are
// bytes (0..255, one per int16 as the RegArray holds the ifmap bytes), the coefficients int8 in
// the quad layout: the coefficients of CEs 4g .. 4g+3 for the values 16b .. 16b+15 lie side by
// side in block (b, g), at (b * quads + g) * 64 with quads = ceil(tn/4) (CEs beyond tn read
// zeros). Sixteen window bytes are one broadcast against four CEs, and each 128-bit lane of the
// sums belongs to one CE.
inline size_t quad_quads(unsigned tn) { return (tn + 3) / 4; }
inline size_t quad_index(unsigned n, size_t i, unsigned tn) {
  return ((i / 16) * quad_quads(tn) + n / 4) * 64 + (n % 4) * 16 + i % 16;
}
inline size_t quad_size(size_t len, unsigned tn) { return len / 16 * quad_quads(tn) * 64; }
// out[n] = sum of win[i] * c[n][i], i < len, with win[i] in 0..255 and c in the quad layout; one
// kernel per (len, tn).
using CeBytesFn = void (*)(const int16_t* win, const int8_t* coef, int32_t* out);
// The byte kernel of len (a multiple of 16, at most kBytesMaxLen) and tn (1..8), or nullptr when
// the host has no AVX-512 VNNI or the shape is larger: then ce_dots_padded on the plain layout is
// the kernel.
constexpr size_t kBytesMaxLen = 112;
CeBytesFn ce_dots_bytes_for(size_t len, unsigned tn);

}  // namespace zvp::cnn_reconf
