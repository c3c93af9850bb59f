// Packed DSP multiply of Figures 5.6-5.7 against plain integer products.
#include <gtest/gtest.h>

#include <cstdint>

#include "ip/cnn_simd/cnn_dsp.h"

namespace cd = zvp::cnn_dsp;

namespace {
const cd::DspGeometry kDsp48{};  // b = 25, d = 18, u = 48
}

// Every A, B in 0..255 and C in -128..127: both fields of P equal the plain products, for the
// generic port-width emulation and for the folded hot-path version.
TEST(CnnDsp, ExhaustiveProductsExact) {
  uint64_t bad = 0, bad_fast = 0;
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b) {
      const uint32_t y = cd::pack_y(static_cast<uint8_t>(a), static_cast<uint8_t>(b));
      for (int c = -128; c < 128; ++c) {
        const int8_t c8 = static_cast<int8_t>(c);
        const uint64_t p = cd::mul_correct(y, c8, kDsp48);
        if (cd::field_hi(p) != a * c || cd::field_lo(p) != b * c) ++bad;
        const uint64_t g = cd::dsp48_guarded_product(y, c8);
        if (g != cd::insert_guard_bits(p) || cd::lane_hi(g) != a * c || cd::lane_lo(g) != b * c)
          ++bad_fast;
      }
    }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(bad_fast, 0u);
}

// Without X the high field reads A*C - 1 exactly when B*C < 0.
TEST(CnnDsp, WithoutCorrectionHighFieldBorrows) {
  uint64_t off_by_one = 0, other = 0;
  for (int a = 0; a < 256; a += 3)
    for (int b = 0; b < 256; ++b)
      for (int c = -128; c < 128; ++c) {
        const int64_t p = static_cast<int64_t>(cd::pack_y(a, b)) * c;
        const int hi = cd::field_hi(cd::wrap(p, 48));
        if (hi == a * c - 1 && b * c < 0) ++off_by_one;
        else if (hi != a * c) ++other;
      }
  EXPECT_EQ(off_by_one, 86u * 255u * 128u);  // a values x (b != 0) x (c < 0)
  EXPECT_EQ(other, 0u);
}

// The literal rule of the thesis (X = 2^16 whenever C < 0) fails exactly for B = 0, C < 0.
TEST(CnnDsp, ThesisCorrectionRuleFailsOnlyForZeroB) {
  uint64_t bad = 0, bad_outside = 0;
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b)
      for (int c = -128; c < 128; ++c) {
        const uint64_t p = cd::mul_correct(cd::pack_y(a, b), static_cast<int8_t>(c), kDsp48,
                                           cd::CorrectionRule::kThesis);
        const bool ok = cd::field_hi(p) == a * c && cd::field_lo(p) == b * c;
        if (!ok) {
          ++bad;
          if (!(b == 0 && c < 0) || cd::field_hi(p) != a * c + 1) ++bad_outside;
        }
      }
  EXPECT_EQ(bad, 256u * 128u);
  EXPECT_EQ(bad_outside, 0u);
}

// u = 48: 2^(u/2-16) = 256 accumulations of the most negative 16-bit field values fill a lane
// exactly (-2^23); one more wraps it to a positive value, and the other lane is untouched.
TEST(CnnDsp, GuardBitsHold256AndOneMoreOverflows) {
  EXPECT_EQ(kDsp48.guard_bits(), 8u);
  ASSERT_EQ(kDsp48.max_accumulations(), 256u);
  const uint64_t g = cd::guard_word(-32768, -32768);
  uint64_t acc = 0;
  for (int i = 0; i < 256; ++i) acc = cd::simd_add(acc, g);
  EXPECT_EQ(cd::lane_hi(acc), -256 * 32768);
  EXPECT_EQ(cd::lane_lo(acc), -256 * 32768);
  acc = cd::simd_add(acc, g);
  EXPECT_EQ(cd::lane_hi(acc), (1 << 23) - 32768);  // wrapped
  EXPECT_EQ(cd::lane_lo(acc), (1 << 23) - 32768);
  // A lane overflow never reaches the neighbour lane.
  uint64_t mixed = 0;
  for (int i = 0; i < 257; ++i) mixed = cd::simd_add(mixed, cd::guard_word(1, -32768));
  EXPECT_EQ(cd::lane_hi(mixed), 257);
}

// With real int8 x uint8 products the worst value is 255 * -128 = -32640, so a lane keeps 257
// accumulations and the 258th overflows: the thesis bound 2^(u/2-16) is the safe one.
TEST(CnnDsp, RealProductsHave257AccumulationsOfMargin) {
  const uint64_t g = cd::dsp48_guarded_product(cd::pack_y(255, 255), -128);
  uint64_t acc = 0;
  for (int i = 0; i < 257; ++i) acc = cd::simd_add(acc, g);
  EXPECT_EQ(cd::lane_lo(acc), -257 * 32640);
  EXPECT_EQ(cd::lane_hi(acc), -257 * 32640);
  acc = cd::simd_add(acc, g);
  EXPECT_NE(cd::lane_lo(acc), -258 * 32640);
  EXPECT_EQ(cd::lane_lo(acc), -258 * 32640 + (1 << 24));
}

// Fewer guard bits with a narrower accumulator: u = 34 leaves one guard bit (Figure 5.6).
TEST(CnnDsp, NarrowAccumulatorOneGuardBit) {
  const cd::DspGeometry g34{25, 8, 34};
  EXPECT_NO_THROW(g34.validate());
  EXPECT_EQ(g34.guard_bits(), 1u);
  const uint64_t w = cd::guard_word(-32768, 32767, 34);
  uint64_t acc = cd::simd_add(cd::simd_add(0, w, 34), w, 34);
  EXPECT_EQ(cd::lane_hi(acc, 34), -65536);
  EXPECT_EQ(cd::lane_lo(acc, 34), 65534);
  acc = cd::simd_add(acc, w, 34);
  EXPECT_EQ(cd::lane_hi(acc, 34), 32768);  // third one wraps the 17-bit lane
}

// b = 24 would make Y negative for A >= 128 on a signed port; validate() refuses it.
TEST(CnnDsp, RejectsTooNarrowPorts) {
  EXPECT_THROW((cd::DspGeometry{24, 18, 48}.validate()), std::invalid_argument);
  EXPECT_THROW((cd::DspGeometry{25, 7, 48}.validate()), std::invalid_argument);
  EXPECT_THROW((cd::DspGeometry{25, 8, 33}.validate()), std::invalid_argument);
  try {
    cd::DspGeometry{25, 18, 32}.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("u = 32"), std::string::npos);
  }
  // A b = 24 port misreads the packed operand.
  const cd::DspGeometry g24{24, 18, 48};
  const uint64_t p = cd::mul_correct(cd::pack_y(200, 1), 1, g24);
  EXPECT_NE(cd::field_hi(p), 200);
}
