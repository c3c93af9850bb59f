// The CEs' dot products (cnn_reconf_dots.h).
#include "ip/cnn_reconf/cnn_reconf_dots.h"

#include <cstring>

#include "platform/sim/simd_clones.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#endif

namespace zvp::cnn_reconf {

namespace {
// The portable kernel, written so that the compiler vectorises it (multiply-add of int16 pairs);
// on x86-64 GCC also cloned for x86-64-v3 and -v4 (the binary stays portable). len is a multiple
// of 16: no scalar tail.
ZVP_SIMD_CLONES void ce_dots_padded_generic(const int16_t* win, const int16_t* coef, size_t stride, size_t len,
                                          unsigned tn, int32_t* out) {
  if (len % 16 != 0) __builtin_unreachable();
  for (unsigned n = 0; n < tn; ++n) {
    const int16_t* c = coef + n * stride;
    int32_t acc = 0;
    for (size_t i = 0; i < len; ++i) acc += int32_t{win[i]} * c[i];
    out[n] = acc;
  }
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
// GCC 12's AVX-512 shuffle intrinsics start from an "undefined" vector it then reports.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
// The same sums with the T_N accumulators reduced together (a transposing add tree) instead of
// one horizontal sum per CE, which is most of the work at the RegArray's 80-112 values. Integer
// sums: any order gives the same totals.
// TN is a constant so that the accumulators stay in registers; CEs beyond T_N add zeros.
// AVX512-VNNI: the multiply-add of int16 pairs and the accumulation in one instruction (vpdpwssd).
template <unsigned TN>
__attribute__((target("avx512f,avx512bw,avx512vnni"), always_inline)) inline void avx512_tn(const int16_t* win,
                                                                                  const int16_t* coef, size_t stride,
                                                                                  size_t len, int32_t* out) {
  __m512i a0 = _mm512_setzero_si512(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;
// Accumulator k of the first TN gets term(k); a macro, since lambdas do not take the target.
#define ZVP_ACC_ALL(add, term) \
  if (TN > 0) a0 = add(a0, term(0)); \
  if (TN > 1) a1 = add(a1, term(1)); \
  if (TN > 2) a2 = add(a2, term(2)); \
  if (TN > 3) a3 = add(a3, term(3)); \
  if (TN > 4) a4 = add(a4, term(4)); \
  if (TN > 5) a5 = add(a5, term(5)); \
  if (TN > 6) a6 = add(a6, term(6)); \
  if (TN > 7) a7 = add(a7, term(7));
#define ZVP_MAC512(acc, c) _mm512_dpwssd_epi32(acc, w, c)
  size_t i = 0;
  for (; i + 32 <= len; i += 32) {
    const __m512i w = _mm512_loadu_si512(win + i);
#define ZVP_TERM(n) _mm512_loadu_si512(coef + (n) * stride + i)
    ZVP_ACC_ALL(ZVP_MAC512, ZVP_TERM)
#undef ZVP_TERM
  }
  if (i < len) {  // the last 16 values (len is a multiple of 16)
    const __m512i w = _mm512_maskz_loadu_epi16(0xFFFF, win + i);
#define ZVP_TERM(n) _mm512_maskz_loadu_epi16(0xFFFF, coef + (n) * stride + i)
    ZVP_ACC_ALL(ZVP_MAC512, ZVP_TERM)
#undef ZVP_TERM
  }
#undef ZVP_MAC512
  const __m512i acc[8] = {a0, a1, a2, a3, a4, a5, a6, a7};
  // 8 x 16 lanes -> 4 vectors of two CEs' 256-bit halves added -> 2 vectors of one 128-bit lane
  // per CE (CEs 0-3 and 4-7) -> per lane k: CE k in element 0, CE 4+k in element 1.
  __m512i s[4];
  for (unsigned p = 0; p < 4; ++p)
    s[p] = _mm512_add_epi32(_mm512_shuffle_i64x2(acc[2 * p], acc[2 * p + 1], 0x44),
                            _mm512_shuffle_i64x2(acc[2 * p], acc[2 * p + 1], 0xEE));
  const __m512i t = _mm512_add_epi32(_mm512_shuffle_i64x2(s[0], s[1], 0x88), _mm512_shuffle_i64x2(s[0], s[1], 0xDD));
  const __m512i u = _mm512_add_epi32(_mm512_shuffle_i64x2(s[2], s[3], 0x88), _mm512_shuffle_i64x2(s[2], s[3], 0xDD));
  const __m512i v = _mm512_add_epi32(_mm512_unpacklo_epi32(t, u), _mm512_unpackhi_epi32(t, u));
  const __m512i x = _mm512_add_epi32(v, _mm512_shuffle_epi32(v, _MM_PERM_BADC));
  const __m512i r = _mm512_permutexvar_epi32(_mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 0, 0, 0, 0, 0, 0, 0, 0), x);
  _mm512_mask_storeu_epi32(out, static_cast<__mmask16>((1u << TN) - 1), r);
}
template <unsigned TN>
__attribute__((target("avx2"), always_inline)) inline void avx2_tn(const int16_t* win, const int16_t* coef,
                                                                    size_t stride, size_t len, int32_t* out) {
  __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;
  for (size_t i = 0; i < len; i += 16) {
    const __m256i w = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(win + i));
#define ZVP_TERM(n) _mm256_madd_epi16(w, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(coef + (n) * stride + i)))
    ZVP_ACC_ALL(_mm256_add_epi32, ZVP_TERM)
#undef ZVP_TERM
  }
  const __m256i acc[8] = {a0, a1, a2, a3, a4, a5, a6, a7};
  const __m256i ab = _mm256_hadd_epi32(acc[0], acc[1]), cd = _mm256_hadd_epi32(acc[2], acc[3]);
  const __m256i ef = _mm256_hadd_epi32(acc[4], acc[5]), gh = _mm256_hadd_epi32(acc[6], acc[7]);
  const __m256i abcd = _mm256_hadd_epi32(ab, cd), efgh = _mm256_hadd_epi32(ef, gh);
  const __m256i r = _mm256_add_epi32(_mm256_permute2x128_si256(abcd, efgh, 0x20),
                                     _mm256_permute2x128_si256(abcd, efgh, 0x31));
  alignas(32) int32_t tmp[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(tmp), r);
  std::memcpy(out, tmp, sizeof(int32_t) * TN);
}
#define ZVP_TN_SWITCH(f)                      \
  switch (tn) {                               \
    case 8: return f<8>(win, coef, stride, len, out); \
    case 7: return f<7>(win, coef, stride, len, out); \
    case 6: return f<6>(win, coef, stride, len, out); \
    case 5: return f<5>(win, coef, stride, len, out); \
    case 4: return f<4>(win, coef, stride, len, out); \
    case 3: return f<3>(win, coef, stride, len, out); \
    case 2: return f<2>(win, coef, stride, len, out); \
    default: return f<1>(win, coef, stride, len, out); \
  }
__attribute__((target("avx512f,avx512bw,avx512vnni"))) void ce_dots_padded_avx512(
    const int16_t* win, const int16_t* coef, size_t stride, size_t len, unsigned tn, int32_t* out) {
  ZVP_TN_SWITCH(avx512_tn)
}
__attribute__((target("avx2"))) void ce_dots_padded_avx2(const int16_t* win, const int16_t* coef, size_t stride,
                                                          size_t len, unsigned tn, int32_t* out) {
  ZVP_TN_SWITCH(avx2_tn)
}
#undef ZVP_TN_SWITCH
#undef ZVP_ACC_ALL
// The quad layout (cnn_reconf_dots.h): B blocks of 16 values; the window's int16 bytes narrowed
// to bytes, broadcast to the four 128-bit lanes, and multiplied with four CEs' coefficients at
// once (vpdpbusd: unsigned window byte x signed coefficient, four products per lane, no
// saturation). Two sets of accumulators (even and odd blocks) halve the chains; with one CE per
// 128-bit lane, the reduction is the last two folds of the 16-bit kernels'.
template <unsigned B, unsigned TN>
__attribute__((target("avx512f,avx512bw,avx512vl,avx512vnni"))) void bytes_avx512(const int16_t* win,
                                                                                 const int8_t* coef,
                                                                                 int32_t* out) {
  constexpr unsigned Q = (TN + 3) / 4;
  __m512i a[2][2];
  for (unsigned h = 0; h < 2; ++h)
    for (unsigned g = 0; g < 2; ++g) a[h][g] = _mm512_setzero_si512();
#pragma GCC unroll 8
  for (unsigned b = 0; b < B; ++b) {
    const __m128i wb = _mm256_cvtepi16_epi8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(win + 16 * b)));
    const __m512i w = _mm512_broadcast_i32x4(wb);
#pragma GCC unroll 2
    for (unsigned g = 0; g < Q; ++g)
      a[b & 1][g] = _mm512_dpbusd_epi32(a[b & 1][g], w, _mm512_loadu_si512(coef + (b * Q + g) * 64));
  }
  // CE 4g+k in 128-bit lane k of quad g: per lane k, CE k in element 0 and CE 4+k in element 1.
  const __m512i s0 = B > 1 ? _mm512_add_epi32(a[0][0], a[1][0]) : a[0][0];
  const __m512i s1 = B > 1 ? _mm512_add_epi32(a[0][1], a[1][1]) : a[0][1];
  const __m512i t = _mm512_add_epi32(_mm512_unpacklo_epi32(s0, s1), _mm512_unpackhi_epi32(s0, s1));
  const __m512i u = _mm512_add_epi32(t, _mm512_shuffle_epi32(t, _MM_PERM_BADC));
  const __m512i r = _mm512_permutexvar_epi32(_mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 0, 0, 0, 0, 0, 0, 0, 0), u);
  if (TN == 8)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm512_castsi512_si256(r));
  else
    _mm512_mask_storeu_epi32(out, static_cast<__mmask16>((1u << TN) - 1), r);
}
// Kernels by blocks (1..7) and T_N (1..8).
template <unsigned B>
constexpr CeBytesFn bytes_row[8] = {bytes_avx512<B, 1>, bytes_avx512<B, 2>, bytes_avx512<B, 3>, bytes_avx512<B, 4>,
                                    bytes_avx512<B, 5>, bytes_avx512<B, 6>, bytes_avx512<B, 7>, bytes_avx512<B, 8>};
constexpr const CeBytesFn* bytes_table[7] = {bytes_row<1>, bytes_row<2>, bytes_row<3>, bytes_row<4>,
                                             bytes_row<5>, bytes_row<6>, bytes_row<7>};
#pragma GCC diagnostic pop
CeDotsFn pick_ce_dots_padded() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vnni")) return ce_dots_padded_avx512;
  if (__builtin_cpu_supports("avx2")) return ce_dots_padded_avx2;
  return ce_dots_padded_generic;
}
#else
CeDotsFn pick_ce_dots_padded() { return ce_dots_padded_generic; }
#endif
}  // namespace

const CeDotsFn ce_dots_padded = pick_ce_dots_padded();

CeBytesFn ce_dots_bytes_for(size_t len, unsigned tn) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  static const bool vnni = (__builtin_cpu_init(), __builtin_cpu_supports("avx512bw") &&
                                                      __builtin_cpu_supports("avx512vl") &&
                                                      __builtin_cpu_supports("avx512vnni"));
  if (!vnni || len == 0 || len % 16 || len > kBytesMaxLen || tn < 1 || tn > 8) return nullptr;
  return bytes_table[len / 16 - 1][tn - 1];
#else
  (void)len;
  (void)tn;
  return nullptr;
#endif
}

std::vector<CeDotsKernel> ce_dots_padded_kernels() {
  std::vector<CeDotsKernel> k{{"generic", ce_dots_padded_generic}};
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) k.push_back({"avx2", ce_dots_padded_avx2});
  if (__builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vnni"))
    k.push_back({"avx512-vnni", ce_dots_padded_avx512});
#endif
  return k;
}

}  // namespace zvp::cnn_reconf
