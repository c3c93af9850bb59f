// Reference model of the stereo algorithm of thesis section 3.2 (equations 4-6) with the
// arithmetic of Figures 3.9, 3.12 and 3.13. It is the golden model: its own code, not the core's.
// The host build streams the images once and runs the loops over the disparity levels on the
// vector unit (integer sums: the same results on every variant);
// StereoAlgo.StreamedModelEqualsTheDirectFormulas holds it to the formulas evaluated one pixel
// and one disparity at a time.
#include "ip/stereo/stereo_algo.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#if !defined(__arm__)
#include <cstring>

#include "platform/sim/simd_clones.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#endif

namespace zvp {

namespace {

void check_window(const char* name, unsigned v) {
  if (v < 3 || v > 15 || v % 2 == 0)
    throw std::invalid_argument(std::string("stereo: ") + name + " = " + std::to_string(v) +
                                ", accepted odd values 3..15");
}

// Region index of the additional vector, in the order of the example of Figure 3.4:
// NW, NE, CC (central column), CR (central row), SW, SE. dy < 0 is north (rows above).
int region_of(int dy, int dx) {
  if (dx == 0) return 2;
  if (dy == 0) return 3;
  if (dy < 0) return dx < 0 ? 0 : 1;
  return dx < 0 ? 4 : 5;
}

}  // namespace

void StereoParams::validate() const {
  check_window("wt", wt);
  check_window("w", w);
  if (dmax > 255)
    throw std::invalid_argument("stereo: dmax = " + std::to_string(dmax) +
                                ", accepted 0..255 (8-bit disparity output)");
  if (dmin > dmax)
    throw std::invalid_argument("stereo: dmin = " + std::to_string(dmin) +
                                ", accepted 0..dmax (dmax = " + std::to_string(dmax) + ")");
  if (diss_int_bits > 40)
    throw std::invalid_argument("stereo: diss_int_bits = " + std::to_string(diss_int_bits) +
                                ", accepted 0 (worst case) or 1..40");
  if (diss_frac_bits > 11)
    throw std::invalid_argument("stereo: diss_frac_bits = " + std::to_string(diss_frac_bits) +
                                ", accepted 0..11");
}

unsigned StereoParams::int_bits() const {
  if (diss_int_bits != 0) return diss_int_bits;
  // num = sum over W*W positions of w(P,R) * w(Q,C) * MC with both weights <= 16.
  const uint64_t max_num = 256ull * w * w * max_mc();
  unsigned bits = 0;
  while ((max_num >> bits) != 0) ++bits;
  return bits;
}

unsigned stereo_weight(unsigned abs_diff) {
  const unsigned q = (abs_diff & 0xFFu) >> 2;  // diff_n = deltac >> 2, 6 bits
  if (q >= 16) return 0;
  if (q >= 12) return 1;
  if (q >= 8) return 2;
  if (q >= 4) return 4;
  if (q >= 2) return 8;
  if (q == 1) return 12;
  return 16;
}

// The C model of ap_fixed (ap_fixed_base.h) converts both integers to ap_ufixed<I+F, I>
// (raw value x << F, wrapped to I integer bits), divides the dividend shifted by the divisor's F
// fractional bits by the divisor with a truncating integer division, and types the quotient with
// the dividend's F fractional bits. Assigning it to ap_ufixed<I+F, I, AP_RND> therefore needs
// no quantisation: the quotient is floor(num * 2^F / den) and AP_RND has nothing to round.
uint64_t stereo_ufixed_div(uint64_t num, uint64_t den, unsigned int_bits, unsigned frac_bits) {
  const unsigned width = int_bits + frac_bits;
  const uint64_t mask = width >= 64 ? ~0ull : (1ull << width) - 1;
  const uint64_t v_num = (num << frac_bits) & mask;
  const uint64_t v_den = (den << frac_bits) & mask;
  if (v_den == 0) return mask;  // cannot happen: the central weights make den >= 256
  const uint64_t quotient = (v_num << frac_bits) / v_den;
  return quotient & mask;
}

#if defined(__arm__)
// The 32-bit ARM build (the stereo program of the ISS, firmware/arm) keeps the plain loops: its
// code, and with it the simulated timing of that program, stays as it is.
std::vector<uint8_t> stereo_disparity(const uint8_t* left, const uint8_t* right, unsigned width,
                                      unsigned height, const StereoParams& p,
                                      std::vector<uint32_t>* score) {
  p.validate();
  const long m = width;
  const long n_pix = static_cast<long>(width) * height;
  const int st = static_cast<int>(p.st());
  const int s = static_cast<int>(p.s());
  const int wt = static_cast<int>(p.wt);
  const int dmin = static_cast<int>(p.dmin);
  const int dr = static_cast<int>(p.dr());
  const int n_elem = wt * wt + 6;
  // Vectors are stored as bytes, padded with zeros to a multiple of 16: the WCV elements
  // (-16..16) biased by +16, the region counts (< 64) as they are. A bias common to both
  // operands leaves every |a - b| of (5) unchanged, and the padding adds nothing.
  const int vec_len = (n_elem + 15) / 16 * 16;
  constexpr int kBias = 16;
  const long c_w = s * m + s;  // stream distance from a window's centre to its corners

  // Zero-padded copies of both streams (positions outside the frame read pixel 0) keep the loops
  // free of range checks: the pad covers a support window, an aggregation window and dmax.
  const long c_t = st * m + st;  // the same for a support window
  const long pad = std::max(c_w, c_t) + p.dmax + 1;
  std::vector<uint8_t> pad_l(n_pix + 2 * pad, 0), pad_r(n_pix + 2 * pad, 0);
  std::copy(left, left + n_pix, pad_l.begin() + pad);
  std::copy(right, right + n_pix, pad_r.begin() + pad);

  // The all-zero vector of a position outside the frame, in the stored form.
  std::vector<uint8_t> zero_vec(vec_len, 0);
  std::fill(zero_vec.begin(), zero_vec.begin() + wt * wt, static_cast<uint8_t>(kBias));

  unsigned weight[256];
  for (unsigned a = 0; a < 256; ++a) weight[a] = stereo_weight(a);
  // The stored WCV element by q - centre + 255.
  uint8_t census[511];
  for (int diff = -255; diff <= 255; ++diff)
    census[diff + 255] = static_cast<uint8_t>(
        kBias + (diff >= 0 ? 1 : -1) * static_cast<int>(weight[std::abs(diff)]));
  // Stream offset and region element of each support-window position (-1: the centre, in no
  // region), in element order.
  std::vector<long> t_off(static_cast<size_t>(wt) * wt);
  std::vector<int> region(static_cast<size_t>(wt) * wt);
  for (int dy = -st; dy <= st; ++dy)
    for (int dx = -st; dx <= st; ++dx) {
      const int at = wt * (st - dy) + (st - dx);
      t_off[at] = dy * m + dx;
      region[at] = (dy != 0 || dx != 0) ? wt * wt + region_of(dy, dx) : -1;
    }

  // Transformation (4a)/(4b) and the additional vector of stream position k of img, into e.
  auto transform = [&](const std::vector<uint8_t>& img, long k, uint8_t* e) {
    std::copy(zero_vec.begin(), zero_vec.end(), e);
    if (k < 0 || k >= n_pix) return;
    const uint8_t* at_k = &img[pad + k];
    const int centre = *at_k;
    for (int at = 0; at < wt * wt; ++at) {
      const int q = at_k[t_off[at]];
      e[at] = census[q - centre + 255];
      if (region[at] >= 0 && q >= centre) ++e[region[at]];
    }
  };
  // Every vector is transformed once, in stream order: the reference one of the position whose
  // costs are computed, the candidate ones into a ring that holds the dr candidates of it.
  std::vector<uint8_t> vec_l(vec_len);
  long ring_r = 1;
  while (ring_r < dr) ring_r <<= 1;
  std::vector<uint8_t> vec_r(static_cast<size_t>(ring_r) * vec_len);
  auto vec_r_at = [&](long k) { return &vec_r[static_cast<size_t>(k & (ring_r - 1)) * vec_len]; };
  // First candidate position not in the ring yet (the first position with costs is -c_w).
  long vr_next = -c_w - (dmin + dr - 1);

  // Matching cost (5) of position q for every disparity, into `out` (below 2^16: at most
  // 32 * 225 + 224 for WT = 15).
  auto matching_costs = [&](long q, uint16_t* out) {
    for (; vr_next <= q - dmin; ++vr_next) transform(pad_r, vr_next, vec_r_at(vr_next));
    transform(pad_l, q, vec_l.data());
    const uint8_t* a = vec_l.data();
    for (int dd = 0; dd < dr; ++dd) {
      const uint8_t* b = vec_r_at(q - (dmin + dd));
      unsigned sum = 0;
      for (int i = 0; i < vec_len; ++i) sum += static_cast<unsigned>(std::abs(a[i] - b[i]));
      out[dd] = static_cast<uint16_t>(sum);
    }
  };

  // The costs of the positions an aggregation window can touch are computed once each, in
  // stream order, into a ring that holds the 2*c_w + 1 positions of the window at j.
  long ring = 1;
  while (ring < 2 * c_w + 1) ring <<= 1;
  std::vector<uint16_t> mc(static_cast<size_t>(ring) * dr);
  auto mc_at = [&](long q) -> uint16_t* { return &mc[static_cast<size_t>(q & (ring - 1)) * dr]; };
  long mc_next = -c_w;  // first position whose costs are not in the ring yet

  // Weighted aggregation (the dissimilarity of Figure 3.12) and winner-take-all (Figure 3.13).
  const unsigned int_bits = p.int_bits();
  const unsigned frac = p.diss_frac_bits;
  // stereo_ufixed_div, with the quotient of the usual operands (dividend below 2^53) taken in
  // double precision and corrected to the exact floor.
  const unsigned fx_width = int_bits + frac;
  const uint64_t fx_mask = fx_width >= 64 ? ~0ull : (1ull << fx_width) - 1;
  auto ufixed_div = [&](uint64_t n, uint64_t d) -> uint64_t {
    const uint64_t x = ((n << frac) & fx_mask) << frac;
    const uint64_t y = (d << frac) & fx_mask;
    if (y == 0 || x >= (1ull << 53) || y >= (1ull << 53))
      return stereo_ufixed_div(n, d, int_bits, frac);
    uint64_t q = static_cast<uint64_t>(static_cast<double>(x) / static_cast<double>(y));
    if (q * y > x) --q;
    else if ((q + 1) * y <= x) ++q;
    return q & fx_mask;
  };
  std::vector<uint8_t> disp(n_pix);
  if (score) score->assign(n_pix, 0);
  const int wn = 2 * s + 1;
  const size_t n_off = static_cast<size_t>(wn) * wn;
  std::vector<long> off(n_off);  // window position i = (dy + s) * wn + (dx + s)
  for (int dy = -s, i = 0; dy <= s; ++dy)
    for (int dx = -s; dx <= s; ++dx, ++i) off[i] = dy * m + dx;
  // w(Q, C) of the candidate window centred at padded index u, position i: a function of u and
  // i only (pad_r[u + off[i]] against pad_r[u]), so it is computed once per u, kept for the dr
  // centres that use it in a ring per position i, in falling u (slot -u), each slot stored
  // twice (slot and slot + ring_w) so that the candidates of rising disparity are adjacent.
  long ring_w = 1;
  while (ring_w < dr) ring_w <<= 1;
  std::vector<uint8_t> w_cand(n_off * 2 * ring_w, 0);
  long wc_next = pad - (dmin + dr - 1);  // first candidate centre not in the ring yet
  // Both sums fit 32 bits: num <= 256 * W^2 * max_mc < 2^29 for W = WT = 15.
  std::vector<unsigned> w_ref(n_off);
  std::vector<uint32_t> num(dr), den(dr);
  for (long j = 0; j < n_pix; ++j) {
    for (; mc_next <= j + c_w; ++mc_next) matching_costs(mc_next, mc_at(mc_next));
    for (; wc_next <= pad + j - dmin; ++wc_next) {
      const long slot = -wc_next & (ring_w - 1);
      for (size_t i = 0; i < n_off; ++i) {
        const auto wq =
            static_cast<uint8_t>(weight[std::abs(pad_r[wc_next + off[i]] - pad_r[wc_next])]);
        w_cand[i * 2 * ring_w + slot] = wq;
        w_cand[i * 2 * ring_w + slot + ring_w] = wq;
      }
    }
    // The reference window's weights do not depend on the disparity.
    const int centre_ref = pad_l[pad + j];
    for (size_t i = 0; i < n_off; ++i)
      w_ref[i] = weight[std::abs(pad_l[pad + j + off[i]] - centre_ref)];
    // Sums over the window for every disparity at once (the costs of one position are adjacent;
    // the candidate of disparity dmin + dd is centred at j - dmin - dd).
    std::fill(num.begin(), num.end(), 0u);
    std::fill(den.begin(), den.end(), 0u);
    for (size_t i = 0; i < n_off; ++i) {
      if (w_ref[i] == 0) continue;  // adds nothing
      const uint16_t* mc_q = mc_at(j + off[i]);
      const uint8_t* wc = &w_cand[i * 2 * ring_w + (-(pad + j - dmin) & (ring_w - 1))];
      const uint16_t wr = static_cast<uint16_t>(w_ref[i]);
      for (int dd = 0; dd < dr; ++dd) {
        const uint16_t ww = static_cast<uint16_t>(wr * wc[dd]);  // <= 256
        num[dd] += static_cast<uint32_t>(ww) * mc_q[dd];
        den[dd] += ww;
      }
    }
    uint64_t best = 0;
    int best_dd = 0;
    for (int dd = 0; dd < dr; ++dd) {
      const uint64_t diss = ufixed_div(num[dd], den[dd]);
      if (dd == 0 || diss < best) {
        best = diss;
        best_dd = dd;
      }
    }
    disp[j] = static_cast<uint8_t>(dmin + best_dd);
    if (score) (*score)[j] = static_cast<uint32_t>(std::min<uint64_t>(best, stereo_stream::kScoreMax));
  }
  return disp;
}

#else
namespace {
// kLanes = 16 values as one vector (GCC's vector extension: the operations are those of the
// elements, the compiler maps them to the vector unit of the target).
using U8s = uint8_t __attribute__((vector_size(16)));
using I16s = int16_t __attribute__((vector_size(32)));
using U16s = uint16_t __attribute__((vector_size(32)));
using U32s = uint32_t __attribute__((vector_size(64)));

// w = stereo_weight(|d|) of each lane (d = pixel - centre), as conditional assignments (by
// reference: no vector is passed in registers across the compiled variants).
inline void weight_lanes(const I16s& d, I16s& w) {
  const I16s q = (d < 0 ? -d : d) >> 2;  // diff_n = deltac >> 2
  const I16s zero = {};
  w = zero + 16;
  w = q >= 1 ? zero + 12 : w;
  w = q >= 2 ? zero + 8 : w;
  w = q >= 4 ? zero + 4 : w;
  w = q >= 8 ? zero + 2 : w;
  w = q >= 12 ? zero + 1 : w;
  w = q >= 16 ? zero : w;
}

// Sum of |a[i] - b[i]| over n bytes, n a multiple of 16 (SSE2's sum of absolute differences on
// x86-64).
inline unsigned sum_abs_diff(const uint8_t* a, const uint8_t* b, int n) {
#if defined(__SSE2__)
  __m128i acc = _mm_setzero_si128();
  for (int i = 0; i < n; i += 16)
    acc = _mm_add_epi64(acc, _mm_sad_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a + i)),
                                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + i))));
  return static_cast<unsigned>(_mm_cvtsi128_si32(acc) + _mm_extract_epi16(acc, 4));
#else
  unsigned sum = 0;
  for (int i = 0; i < n; ++i) sum += static_cast<unsigned>(std::abs(a[i] - b[i]));
  return sum;
#endif
}

// The lambdas of disparity_map are inlined into each of its compiled variants.
#if defined(__GNUC__)
#define ZVP_INLINE __attribute__((always_inline))
#else
#define ZVP_INLINE
#endif

// The map of stereo_disparity into disp (and score when not null), p validated. Compiled for
// the vector units of the machine (the loops over the levels vectorise); the same integer
// results on every variant.
ZVP_SIMD_CLONES void disparity_map(const uint8_t* left, const uint8_t* right, unsigned width, unsigned height,
                                   const StereoParams& p, uint8_t* disp, uint32_t* score) {
  const long m = width, n_pix = m * static_cast<long>(height);
  const int st = static_cast<int>(p.st()), s = static_cast<int>(p.s()), wt = static_cast<int>(p.wt);
  const int dmin = static_cast<int>(p.dmin), dr = static_cast<int>(p.dr());
  // The level loops run over dr_pad = dr rounded up to kLanes: the sums of the padding levels
  // are computed and ignored.
  constexpr int kLanes = 16;
  const int dr_pad = (dr + kLanes - 1) / kLanes * kLanes;
  // A vector is vec_len bytes: the WT^2 WCV elements (-16..16) plus kBias (common to both
  // operands, it leaves every |a - b| of (5) unchanged), the 6 region counts (< 64), zeros up to
  // a multiple of 16 (they add nothing).
  constexpr int kBias = 16;
  const int vec_len = (wt * wt + 6 + 15) / 16 * 16;
  // Stream distances from a window's centre to its corners: aggregation and support window.
  const long c_w = s * m + s, c_t = st * m + st;

  // Both streams with pad zeros on each side (positions outside the frame read pixel 0): the
  // loops need no range checks.
  // The pad covers a support window, an aggregation window, dmax and a 16-byte load.
  const long pad = std::max(c_w, c_t) + p.dmax + 1 + 16;
  auto padded = [&](const uint8_t* img) {
    std::vector<uint8_t> v(static_cast<size_t>(n_pix + 2 * pad), 0);
    std::copy(img, img + n_pix, v.begin() + pad);
    return v;
  };
  const std::vector<uint8_t> pad_l = padded(left), pad_r = padded(right);

  // The all-zero vector of a position outside the frame, stored.
  std::vector<uint8_t> zero_vec(vec_len, 0);
  std::fill_n(zero_vec.begin(), wt * wt, uint8_t{kBias});

  // Transformation (4a)/(4b) and the additional vector of stream position k of img, into e:
  // the window's pixels gathered in element order (element WT * (sT - dy) + (sT - dx) is the
  // pixel dy rows and dx columns away), the elements computed 16 at a time, the region counts
  // row by row: a row's first sT elements lie right of the central column, its last sT left.
  const int wt2 = wt * wt;
  auto transform = [&](const std::vector<uint8_t>& img, long k, uint8_t* e) ZVP_INLINE {
    std::copy(zero_vec.begin(), zero_vec.end(), e);
    if (k < 0 || k >= n_pix) return;
    const uint8_t* at_k = &img[pad + k];
    const int centre = *at_k;
    uint8_t px[15 * 15 + 16];
    for (int dy = -st; dy <= st; ++dy)
      for (int dx = -st; dx <= st; ++dx) px[wt * (st - dy) + (st - dx)] = at_k[dy * m + dx];
    std::fill_n(px + wt2, 16, uint8_t{0});
    // 16 elements at a time, up to wt2 rounded up to 16 (<= vec_len): the lanes past wt2 are
    // rewritten below.
    for (int at = 0; at < wt2; at += 16) {
      U8s v;
      std::memcpy(&v, px + at, sizeof v);
      const I16s d = __builtin_convertvector(v, I16s) - static_cast<int16_t>(centre);
      I16s w;
      weight_lanes(d, w);
      const U8s code = __builtin_convertvector((d >= 0 ? w : -w) + kBias, U8s);
      std::memcpy(e + at, &code, sizeof code);
    }
    int count[6] = {};  // at most 56 each (WT = 15)
    for (int r = 0; r < wt; ++r) {
      const uint8_t* row = px + r * wt;
      int right = 0, left = 0;
      for (int x = 0; x < st; ++x) right += row[x] >= centre, left += row[st + 1 + x] >= centre;
      const int dy = st - r;
      count[region_of(dy, 1)] += right;
      count[region_of(dy, -1)] += left;
      if (dy != 0) count[region_of(dy, 0)] += row[st] >= centre;
    }
    std::copy(count, count + 6, e + wt2);
    std::fill(e + wt2 + 6, e + vec_len, uint8_t{0});
  };
  // Every vector is transformed once, in stream order: the reference one of the position whose
  // costs are computed, the candidate ones into a ring that holds the dr candidates of it.
  std::vector<uint8_t> vec_l(vec_len);
  long ring_r = 1;
  while (ring_r < dr) ring_r <<= 1;
  std::vector<uint8_t> vec_r(static_cast<size_t>(ring_r) * vec_len);
  auto vec_r_at = [&](long k) ZVP_INLINE { return &vec_r[static_cast<size_t>(k & (ring_r - 1)) * vec_len]; };
  // First candidate position not in the ring yet (the first position with costs is -c_w).
  long vr_next = -c_w - (dmin + dr - 1);

  // Matching cost (5) of position q for every disparity, into `out` (below 2^16: at most
  // 32 * 225 + 224 for WT = 15).
  auto matching_costs = [&](long q, uint16_t* out) ZVP_INLINE {
    for (; vr_next <= q - dmin; ++vr_next) transform(pad_r, vr_next, vec_r_at(vr_next));
    transform(pad_l, q, vec_l.data());
    const uint8_t* a = vec_l.data();
    for (int dd = 0; dd < dr; ++dd) out[dd] = static_cast<uint16_t>(sum_abs_diff(a, vec_r_at(q - (dmin + dd)), vec_len));
  };

  // The costs of the positions an aggregation window can touch are computed once each, in
  // stream order, into a ring that holds the 2*c_w + 1 positions of the window at j.
  long ring = 1;
  while (ring < 2 * c_w + 1) ring <<= 1;
  std::vector<uint16_t> mc(static_cast<size_t>(ring) * dr_pad, 0);
  auto mc_at = [&](long q) ZVP_INLINE -> uint16_t* { return &mc[static_cast<size_t>(q & (ring - 1)) * dr_pad]; };
  long mc_next = -c_w;  // first position whose costs are not in the ring yet

  // Weighted aggregation (the dissimilarity of Figure 3.12) and winner-take-all (Figure 3.13).
  const unsigned int_bits = p.int_bits();
  const unsigned frac = p.diss_frac_bits;
  // stereo_ufixed_div of every level. When its dividend and divisor stay below 2^53 (int_bits +
  // 2 * frac <= 53: every format but the widest), the quotient is taken in double precision
  // (exact operands) and corrected to the exact floor, without branches, for all levels at once.
  const unsigned fx_width = int_bits + frac;
  const uint64_t fx_mask = fx_width >= 64 ? ~0ull : (1ull << fx_width) - 1;
  const bool fast_div = int_bits + 2 * frac <= 53;
  std::vector<uint64_t> diss(dr_pad);
  auto ufixed_divs = [&](const uint32_t* n, const uint32_t* d) ZVP_INLINE {
    if (!fast_div) {
      for (int dd = 0; dd < dr; ++dd) diss[dd] = stereo_ufixed_div(n[dd], d[dd], int_bits, frac);
      return;
    }
    uint64_t* out = diss.data();
    for (int dd = 0; dd < dr_pad; ++dd) {
      const int64_t x = static_cast<int64_t>(((uint64_t{n[dd]} << frac) & fx_mask) << frac);
      const int64_t y = static_cast<int64_t>((uint64_t{d[dd]} << frac) & fx_mask);
      const int64_t y_zero = y == 0;  // the quotient is then all ones
      int64_t q = static_cast<int64_t>(static_cast<double>(x) / static_cast<double>(y | y_zero));
      q -= q * y > x;
      q += (q + 1) * y <= x;
      out[dd] = (static_cast<uint64_t>(q) | (0 - static_cast<uint64_t>(y_zero))) & fx_mask;
    }
  };
  // Aggregation-window position i = (dy + s) * wn + (dx + s), at stream offset off[i].
  const int wn = 2 * s + 1;
  const size_t n_off = static_cast<size_t>(wn) * wn;
  std::vector<long> off;
  for (int dy = -s; dy <= s; ++dy)
    for (int dx = -s; dx <= s; ++dx) off.push_back(dy * m + dx);
  // The support weights of the window centred at padded index u of img, in position order,
  // a row of 16 lanes at a time: out holds n_off + 16 values, the lanes past a row's wn are
  // rewritten by the next row.
  auto window_weights = [&](const std::vector<uint8_t>& img, long u, uint16_t* out) ZVP_INLINE {
    const auto c = static_cast<int16_t>(img[u]);
    for (int r = 0; r < wn; ++r) {
      U8s row;
      std::memcpy(&row, &img[u + (r - s) * m - s], sizeof row);
      const I16s d = __builtin_convertvector(row, I16s) - c;
      I16s w;
      weight_lanes(d, w);
      std::memcpy(out + r * wn, &w, sizeof w);
    }
  };
  // w(Q, C) of the candidate window centred at u depends on u and the position only: computed
  // once per centre and kept, for the dr pixels that use it, in a ring per position in falling
  // u (slot -u), each slot twice (slot and slot + ring_w) so that the candidates of rising
  // disparity are adjacent (dr_pad of them: ring_w >= dr_pad).
  long ring_w = 16;
  while (ring_w < dr_pad) ring_w *= 2;
  std::vector<uint16_t> w_cand(n_off * 2 * ring_w, 0), w_new(n_off + 16), w_ref(n_off + 16);
  // Both sums fit 32 bits: num <= 256 * W^2 * max_mc < 2^29 for W = WT = 15.
  std::vector<uint32_t> num(dr_pad), den(dr_pad);
  for (long j = 0, u_next = pad - (dmin + dr - 1); j < n_pix; ++j) {
    for (; mc_next <= j + c_w; ++mc_next) matching_costs(mc_next, mc_at(mc_next));
    for (; u_next <= pad + j - dmin; ++u_next) {  // the candidate centres not in the ring yet
      window_weights(pad_r, u_next, w_new.data());
      uint16_t* slot = &w_cand[-u_next & (ring_w - 1)];
      for (size_t i = 0; i < n_off; ++i) slot[i * 2 * ring_w] = slot[i * 2 * ring_w + ring_w] = w_new[i];
    }
    // The reference window's weights do not depend on the disparity.
    window_weights(pad_l, pad + j, w_ref.data());
    // Sums over the window for kLanes disparities at a time (the costs of one position are
    // adjacent; the candidate of disparity dmin + dd is centred at j - dmin - dd).
    const long wc_slot = -(pad + j - dmin) & (ring_w - 1);
    for (int b = 0; b < dr_pad; b += kLanes) {
      U32s nb = {};
      U16s db = {};  // at most 15 x 15 x 256
      for (size_t i = 0; i < n_off; ++i) {
        if (w_ref[i] == 0) continue;  // adds nothing
        U16s wc, mc_q;
        std::memcpy(&wc, &w_cand[i * 2 * ring_w + wc_slot + b], sizeof wc);
        std::memcpy(&mc_q, mc_at(j + off[i]) + b, sizeof mc_q);
        const U16s ww = static_cast<uint16_t>(w_ref[i]) * wc;  // <= 256
        nb += __builtin_convertvector(ww, U32s) * __builtin_convertvector(mc_q, U32s);
        db += ww;
      }
      std::memcpy(&num[b], &nb, sizeof nb);
      const U32s db32 = __builtin_convertvector(db, U32s);
      std::memcpy(&den[b], &db32, sizeof db32);
    }
    ufixed_divs(num.data(), den.data());
    uint64_t best = diss[0];
    int best_dd = 0;
    for (int dd = 1; dd < dr; ++dd)
      if (diss[dd] < best) {
        best = diss[dd];
        best_dd = dd;
      }
    disp[j] = static_cast<uint8_t>(dmin + best_dd);
    if (score) score[j] = static_cast<uint32_t>(std::min<uint64_t>(best, stereo_stream::kScoreMax));
  }
}

}  // namespace

std::vector<uint8_t> stereo_disparity(const uint8_t* left, const uint8_t* right, unsigned width,
                                      unsigned height, const StereoParams& p,
                                      std::vector<uint32_t>* score) {
  p.validate();
  const size_t n_pix = static_cast<size_t>(width) * height;
  std::vector<uint8_t> disp(n_pix);
  if (score) score->assign(n_pix, 0);
  disparity_map(left, right, width, height, p, disp.data(), score ? score->data() : nullptr);
  return disp;
}

#endif

void stereo_uniqueness_check(std::vector<uint8_t>& disp, unsigned width, unsigned height,
                             uint8_t invalid) {
  std::vector<unsigned> hits(width);
  for (unsigned r = 0; r < height; ++r) {
    uint8_t* row = &disp[static_cast<size_t>(r) * width];
    std::fill(hits.begin(), hits.end(), 0u);
    for (unsigned c = 0; c < width; ++c)
      if (row[c] != invalid && row[c] <= c) ++hits[c - row[c]];
    for (unsigned c = 0; c < width; ++c)
      if (row[c] != invalid && row[c] <= c && hits[c - row[c]] > 1) row[c] = invalid;
  }
}

// Written as the sequential rule of [78]: each candidate column remembers the reference pixel
// currently matched to it and its score; a new claimant with a strictly lower score takes the
// candidate and the previous owner is discarded, otherwise the new claimant is discarded.
void stereo_uniqueness_keep_best(std::vector<uint8_t>& disp, const std::vector<uint32_t>& score,
                                 unsigned width, unsigned height, uint8_t invalid) {
  if (score.size() != disp.size())
    throw std::invalid_argument("stereo_uniqueness_keep_best: " + std::to_string(score.size()) +
                                " scores for " + std::to_string(disp.size()) + " disparities");
  std::vector<int> owner(width);
  for (unsigned r = 0; r < height; ++r) {
    uint8_t* row = &disp[static_cast<size_t>(r) * width];
    const uint32_t* sc = &score[static_cast<size_t>(r) * width];
    std::fill(owner.begin(), owner.end(), -1);
    for (unsigned c = 0; c < width; ++c) {
      if (row[c] == invalid || row[c] > c) continue;
      int& o = owner[c - row[c]];
      if (o < 0) {
        o = static_cast<int>(c);
      } else if (sc[c] < sc[o]) {
        row[o] = invalid;
        o = static_cast<int>(c);
      } else {
        row[c] = invalid;
      }
    }
  }
}

void stereo_fill_holes(std::vector<uint8_t>& disp, unsigned width, unsigned height,
                       uint8_t invalid) {
  for (unsigned r = 0; r < height; ++r) {
    uint8_t* row = &disp[static_cast<size_t>(r) * width];
    const std::vector<uint8_t> src(row, row + width);
    for (unsigned c = 0; c < width; ++c) {
      if (src[c] != invalid) continue;
      int before = -1, after = -1;
      for (int k = static_cast<int>(c) - 1; k >= 0; --k)
        if (src[k] != invalid) {
          before = src[k];
          break;
        }
      for (unsigned k = c + 1; k < width; ++k)
        if (src[k] != invalid) {
          after = src[k];
          break;
        }
      const int v = std::max(before, after);
      row[c] = static_cast<uint8_t>(v < 0 ? 0 : v);
    }
  }
}

// A histogram of the 25 window values per row, slid one column at a time (the column that
// leaves out, the one that enters in), and the median kept as the value with fewer than 13
// values below it and at least 13 at or below it.
std::vector<uint8_t> stereo_median5x5(const std::vector<uint8_t>& img, unsigned width,
                                      unsigned height) {
  std::vector<uint8_t> out(img.size());
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  auto col = [&](int c) { return static_cast<size_t>(std::clamp(c, 0, w - 1)); };
  for (int r = 0; r < h; ++r) {
    const uint8_t* rows[5];
    for (int dy = -2; dy <= 2; ++dy)
      rows[dy + 2] = &img[static_cast<size_t>(std::clamp(r + dy, 0, h - 1)) * width];
    unsigned hist[256] = {};
    for (int dx = -2; dx <= 2; ++dx)
      for (const uint8_t* row : rows) ++hist[row[col(dx)]];
    unsigned med = 0, below = 0;  // below: window values < med
    while (below + hist[med] < 13) below += hist[med++];
    uint8_t* o = &out[static_cast<size_t>(r) * width];
    o[0] = static_cast<uint8_t>(med);
    for (int c = 1; c < w; ++c) {
      const size_t gone = col(c - 3), come = col(c + 2);
      for (const uint8_t* row : rows) {
        --hist[row[gone]];
        below -= row[gone] < med;
        ++hist[row[come]];
        below += row[come] < med;
      }
      while (below > 12) below -= hist[--med];
      while (below + hist[med] < 13) below += hist[med++];
      o[c] = static_cast<uint8_t>(med);
    }
  }
  return out;
}

std::vector<uint8_t> stereo_refine(const std::vector<uint8_t>& disp, unsigned width,
                                   unsigned height) {
  std::vector<uint8_t> d = disp;
  stereo_uniqueness_check(d, width, height);
  stereo_fill_holes(d, width, height);
  return stereo_median5x5(d, width, height);
}

std::vector<uint8_t> stereo_refine(const std::vector<uint8_t>& disp,
                                   const std::vector<uint32_t>* score, unsigned width,
                                   unsigned height, const StereoRefineOptions& opt) {
  std::vector<uint8_t> d = disp;
  if (opt.uniqueness == StereoUniqueness::kKeepBest) {
    if (!score) throw std::invalid_argument("stereo_refine: keep_best needs the scores");
    stereo_uniqueness_keep_best(d, *score, width, height);
  } else {
    stereo_uniqueness_check(d, width, height);
  }
  stereo_fill_holes(d, width, height);
  return opt.median ? stereo_median5x5(d, width, height) : d;
}

double stereo_bad_pixel_percent(const std::vector<uint8_t>& disp, const std::vector<uint8_t>& gt,
                                const std::vector<uint8_t>& mask, double gt_scale,
                                double threshold) {
  size_t total = 0, bad = 0;
  for (size_t i = 0; i < disp.size(); ++i) {
    if (mask[i] != 255 || gt[i] == 0) continue;
    ++total;
    if (std::fabs(disp[i] - gt[i] / gt_scale) > threshold) ++bad;
  }
  return total ? 100.0 * static_cast<double>(bad) / static_cast<double>(total) : 0.0;
}

}  // namespace zvp
