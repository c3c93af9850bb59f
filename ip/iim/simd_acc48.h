// DSP48E1-style 48-bit adder/accumulator with the SIMD modes used by the integral-image
// accelerator (thesis section 3.5.2, Figure 3.19).
//
// ONE48: P = X + Y + Z modulo 2^48.
// TWO24: the 48-bit word is two independent 24-bit lanes (bits 23..0 = LSB part, bits 47..24 =
//        MSB part); each lane adds its own sub-words modulo 2^24 and no carry crosses from the
//        LSB lane into the MSB lane, exactly as the DSP48E1 ALU in SIMD mode. The carry-out of
//        each lane is kept (CARRYOUT[1] / CARRYOUT[3] of the DSP) so that a lane overflow can be
//        reported instead of vanishing.
#pragma once
#include <cstdint>

namespace zvp {

constexpr uint64_t kMask48 = (1ull << 48) - 1;
constexpr uint64_t kMask24 = (1ull << 24) - 1;

// One TWO24 addition of three operands; carry_lo / carry_hi receive the lane carry-outs.
inline uint64_t simd_two24_add(uint64_t x, uint64_t y, uint64_t z, bool* carry_lo = nullptr,
                               bool* carry_hi = nullptr) {
  const uint64_t lo = (x & kMask24) + (y & kMask24) + (z & kMask24);
  const uint64_t hi = ((x >> 24) & kMask24) + ((y >> 24) & kMask24) + ((z >> 24) & kMask24);
  if (carry_lo) *carry_lo = lo > kMask24;
  if (carry_hi) *carry_hi = hi > kMask24;
  return ((hi & kMask24) << 24) | (lo & kMask24);
}

inline uint64_t one48_add(uint64_t x, uint64_t y, uint64_t z = 0) { return (x + y + z) & kMask48; }

// Packs two 24-bit sub-words into one 48-bit DSP operand.
constexpr uint64_t simd_pack(uint64_t msb, uint64_t lsb) {
  return ((msb & kMask24) << 24) | (lsb & kMask24);
}
constexpr uint64_t simd_lsb(uint64_t w) { return w & kMask24; }
constexpr uint64_t simd_msb(uint64_t w) { return (w >> 24) & kMask24; }

// The accumulator of Figure 3.19: P <= (reset ? 0 : P) + Ia + Ib in TWO24 mode. The reset
// models the Z multiplexer (OPMODE Z = 0 instead of P) used at the start of a row.
class SimdAcc48 {
 public:
  uint64_t step(uint64_t ia, uint64_t ib, bool reset) {
    bool clo = false, chi = false;
    p_ = simd_two24_add(reset ? 0 : p_, ia, ib, &clo, &chi);
    carry_lo_ = clo;
    carry_hi_ = chi;
    return p_;
  }
  uint64_t p() const { return p_; }
  bool carry_lo() const { return carry_lo_; }
  bool carry_hi() const { return carry_hi_; }
  void clear() {
    p_ = 0;
    carry_lo_ = carry_hi_ = false;
  }

 private:
  uint64_t p_ = 0;
  bool carry_lo_ = false;
  bool carry_hi_ = false;
};

}  // namespace zvp
