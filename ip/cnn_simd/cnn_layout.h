// Memory and stream layouts of the SIMD CNN accelerator (thesis section 5.2, Figures 5.3, 5.4,
// equation 15, and the system of Figure 5.12).
//
// Feature maps are plain arrays map-major, row-major: maps[(j * H + h) * W + w].
// Kernels are plain arrays [n][m][s][t]: kern[((n * M + m) * K + s) * K + t].
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "platform/sim/axis.h"

namespace zvp {
namespace cnn_layout {

// ---- Figure 5.3: two adjacent values of two ifmaps per 32-bit word ----
// Byte 0 (lowest address) = ifp_j(h,w), 1 = ifp_j(h,w+1), 2 = ifp_j+1(h,w), 3 = ifp_j+1(h,w+1).
constexpr uint32_t pack_word(uint8_t j0, uint8_t j1, uint8_t k0, uint8_t k1) {
  return uint32_t{j0} | uint32_t{j1} << 8 | uint32_t{k0} << 16 | uint32_t{k1} << 24;
}
// H * W/2 words for the pair of maps (fm_j, fm_j1), raster order. W must be even.
std::vector<uint32_t> pack_ifmap_pair(const uint8_t* fm_j, const uint8_t* fm_j1, int h, int w);
void unpack_ifmap_pair(const std::vector<uint32_t>& words, int h, int w, uint8_t* fm_j,
                       uint8_t* fm_j1);
// All M maps: pair p = (2p, 2p+1) at word offset p * H * W/2 (BAddr_2p); an odd M gets a zero map.
std::vector<uint32_t> pack_fmaps(const std::vector<uint8_t>& maps, int m, int h, int w);
std::vector<uint8_t> unpack_fmaps(const std::vector<uint32_t>& words, int m, int h, int w);

// ---- Figure 5.4 / equation (15): kernels, T_M coefficients of homologous position per entry ----
// Equation (15) as printed, for T_M a multiple of 8: the byte address of entry (n, s, t).
constexpr uint64_t eq15_caddr(uint64_t bcaddr, int n, int s, int t, int k, int t_m) {
  return (bcaddr + 8ull * (s * k + t) + 8ull * n * k * k) * t_m / 8;
}
// Byte offset of C_m^n(s, t) inside one (ifmap group, ofmap group) block; with BCAddr = 0 it is
// eq15_caddr(0, n, s, t) + m.
constexpr size_t kernel_byte_offset(int n, int s, int t, int m, int k, int t_m) {
  return static_cast<size_t>(t_m) * ((static_cast<size_t>(n) * k + s) * k + t) + m;
}
// 64-bit words of the block for ifmap group mg and ofmap group ng (T_M*T_N*K*K bytes, little
// endian, the last word zero filled). Coefficients of ifmaps m >= M (padding) are zero.
std::vector<uint64_t> pack_kernel_block(const std::vector<int8_t>& kern, int m, int n, int k,
                                        int t_m, int t_n, int mg, int ng);
// Back to [n][m][s][t] for the block (T_N x T_M x K x K).
std::vector<int8_t> unpack_kernel_block(const std::vector<uint64_t>& words, int k, int t_m,
                                        int t_n);
size_t kernel_block_words(int k, int t_m, int t_n);

// ---- Streams (Figure 5.12) ----
// Input: one beat per pair position (h, 2c), T_M*2 bytes: 32-bit word p of the beat is the
// Figure 5.3 word of ifmaps (mg*T_M + 2p, +1), i.e. the four DMA streams after the AXIS
// combiner, side by side. Maps m >= M are sent as zeros. TLAST on the last beat of the frame.
std::vector<AxisBeat> ifmap_group_beats(const std::vector<uint8_t>& maps, int m, int h, int w,
                                        int t_m, int mg);
// The whole layer in step order: for ng, for mg, the group mg frame.
std::vector<AxisBeat> layer_input_beats(const std::vector<uint8_t>& maps, int m, int n, int h,
                                        int w, int t_m, int t_n);
// Kernel stream of the whole layer in step order, one 64-bit word per beat.
std::vector<AxisBeat> layer_kernel_beats(const std::vector<int8_t>& kern, int m, int n, int k,
                                         int t_m, int t_n);
// Output: beats of T_N*2 bytes, word q = Figure 5.3 word of ofmaps (ng*T_N + 2q, +1); the
// ofmap groups follow each other. Returns maps [N][ho][wo].
std::vector<uint8_t> decode_output_beats(const std::vector<AxisBeat>& beats, int n, int ho,
                                         int wo, int t_n);

inline uint8_t beat_byte(const AxisBeat& b, unsigned i) {
  return static_cast<uint8_t>(b.data[i / 8] >> (8 * (i % 8)));
}
inline void set_beat_byte(AxisBeat& b, unsigned i, uint8_t v) {
  b.data[i / 8] &= ~(0xFFull << (8 * (i % 8)));
  b.data[i / 8] |= uint64_t{v} << (8 * (i % 8));
}

}  // namespace cnn_layout
}  // namespace zvp
