// Packed double multiply of the SIMD CE (thesis section 5.2.2, Figures 5.6 and 5.7).
//
// One DSP slice computes two products of a common signed 8-bit coefficient C with two unsigned
// 8-bit ifmap values A (column w) and B (column w+1):
//   Y = A << 16 | B          (b-bit port, eight zero bits between A and B, MSBs zero: b >= 25)
//   Z = sign_extend_d(C)     (d-bit port, d >= 8)
//   P = Y * Z + X            (u-bit ALU, wraps modulo 2^u; u > 33, 48 in the DSP48E1)
// The multiplier forms the two's complement of the whole packed product, so when B*C < 0 the
// field above bit 16 reads A*C - 1. X = 2^16 adds the borrow back, after which P[31:16] = A*C and
// P[15:0] = B*C are two independent 16-bit fields.
//
// The thesis asserts X whenever C < 0. That is exact only when B != 0: with B = 0 the low product
// is zero, nothing is borrowed and the rule gives A*C + 1. The model therefore drives bit 16 of X
// with C[7] & (B != 0) (one LUT more); CorrectionRule::kThesis keeps the literal rule so that the
// tests can show exactly where it differs.
//
// INSERT GUARD BITS spreads the fields over u bits: the low u/2 bits hold B*C sign-extended, the
// high u/2 bits hold A*C (shifted left by u/2-16), leaving u/2-16 guard bits above each product.
// The words are then summed by DSP slices in SIMD mode (DSP48E1 USE_SIMD = TWO24): two u/2-bit
// adders without carry between them, so each lane wraps on its own. 2^(u/2-16) accumulations of
// any 16-bit field values cannot overflow a lane.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace zvp {
namespace cnn_dsp {

enum class CorrectionRule { kExact, kThesis };

struct DspGeometry {
  unsigned b = 25;  // multiplier port Y (DSP48E1: 25)
  unsigned d = 18;  // multiplier port Z (DSP48E1: 18)
  unsigned u = 48;  // ALU / accumulator width (DSP48E1: 48)

  void validate() const {
    if (b < 25 || b > 30)
      throw std::invalid_argument("cnn_dsp: b = " + std::to_string(b) +
                                  ", accepted 25..30 (A, 8 zero bits, B and a zero sign bit)");
    if (d < 8 || d > 27)
      throw std::invalid_argument("cnn_dsp: d = " + std::to_string(d) + ", accepted 8..27");
    if (u <= 33 || u > 64 || (u & 1))
      throw std::invalid_argument("cnn_dsp: u = " + std::to_string(u) +
                                  ", accepted even values 34..64 (u > 33)");
    if (b + d > u)
      throw std::invalid_argument("cnn_dsp: b + d = " + std::to_string(b + d) +
                                  " exceeds u = " + std::to_string(u));
  }
  unsigned lane_bits() const { return u / 2; }
  unsigned guard_bits() const { return u / 2 - 16; }
  // Accumulations a lane holds for any 16-bit field values.
  uint64_t max_accumulations() const { return 1ull << guard_bits(); }
};

constexpr uint64_t mask(unsigned bits) { return bits >= 64 ? ~0ull : (1ull << bits) - 1; }

// Two's complement value of the low `bits` bits of v.
constexpr int64_t sext(uint64_t v, unsigned bits) {
  v &= mask(bits);
  const uint64_t sign = 1ull << (bits - 1);
  return static_cast<int64_t>(v ^ sign) - static_cast<int64_t>(sign);
}

constexpr uint64_t wrap(int64_t v, unsigned bits) { return static_cast<uint64_t>(v) & mask(bits); }

// Figure 5.6: A and B with eight zero bits between them.
constexpr uint32_t pack_y(uint8_t a, uint8_t b) { return (uint32_t{a} << 16) | b; }

// The auxiliary ALU operand X.
constexpr uint64_t correction(uint32_t y, int8_t c, CorrectionRule rule = CorrectionRule::kExact) {
  if (c >= 0) return 0;
  if (rule == CorrectionRule::kExact && (y & 0xFFu) == 0) return 0;
  return 1ull << 16;
}

// One DSP slice in ONE48 mode: P = Y * Z + X, every port at its width, the result modulo 2^u.
inline uint64_t mul_correct(uint32_t y, int8_t c, const DspGeometry& g = DspGeometry{},
                            CorrectionRule rule = CorrectionRule::kExact) {
  const int64_t yy = sext(y, g.b);  // the port is signed; b >= 25 keeps Y positive
  const int64_t zz = sext(static_cast<uint64_t>(static_cast<int64_t>(c)), g.d);
  const int64_t m = sext(wrap(yy * zz, g.b + g.d), g.b + g.d);  // multiplier output
  return wrap(m + static_cast<int64_t>(correction(y, c, rule)), g.u);
}

// The two 16-bit fields of a corrected P.
constexpr int16_t field_hi(uint64_t p) { return static_cast<int16_t>(sext(p >> 16, 16)); }
constexpr int16_t field_lo(uint64_t p) { return static_cast<int16_t>(sext(p, 16)); }

// INSERT GUARD BITS: {sext_{u/2}(hi), sext_{u/2}(lo)} from two 16-bit fields.
constexpr uint64_t guard_word(int16_t hi, int16_t lo, unsigned u = 48) {
  const unsigned l = u / 2;
  return (wrap(hi, l) << l) | wrap(lo, l);
}
constexpr uint64_t insert_guard_bits(uint64_t p, unsigned u = 48) {
  return guard_word(field_hi(p), field_lo(p), u);
}

// DSP slice in SIMD mode: two u/2-bit adders, no carry between the lanes.
constexpr uint64_t simd_add(uint64_t x, uint64_t y, unsigned u = 48) {
  const unsigned l = u / 2;
  const uint64_t lo = (x + y) & mask(l);
  const uint64_t hi = ((x >> l) + (y >> l)) & mask(l);
  return (hi << l) | lo;
}

constexpr int32_t lane_hi(uint64_t g, unsigned u = 48) {
  return static_cast<int32_t>(sext(g >> (u / 2), u / 2));
}
constexpr int32_t lane_lo(uint64_t g, unsigned u = 48) {
  return static_cast<int32_t>(sext(g, u / 2));
}

// The fixed DSP48E1 geometry (b = 25, d = 18, u = 48) as used in the hot path of the core: the
// same arithmetic as mul_correct + insert_guard_bits, with the constant widths folded.
inline uint64_t dsp48_guarded_product(uint32_t y, int8_t c) {
  const int64_t m = static_cast<int64_t>(y) * c;  // |m| < 2^31: no 43-bit wrap possible
  const uint64_t p = static_cast<uint64_t>(m + static_cast<int64_t>(correction(y, c)));
  return insert_guard_bits(p, 48);
}

}  // namespace cnn_dsp
}  // namespace zvp
