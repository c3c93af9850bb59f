// The DSP48E1 TWO24 SIMD arithmetic of Figure 3.19 and the input packing of Figure 3.21(b).
#include <gtest/gtest.h>

#include "ip/iim/simd_acc48.h"

using namespace zvp;

// LSB lane 0xFFFFFF + 1: a plain 48-bit adder carries into bit 24; the SIMD adder wraps the LSB
// lane to 0, reports its carry-out and leaves the MSB lane untouched.
TEST(SimdAcc48, NoCarryCrossesTheLaneBoundary) {
  const uint64_t x = simd_pack(5, 0xFFFFFF), y = simd_pack(0, 1);
  EXPECT_EQ(one48_add(x, y), simd_pack(6, 0));  // what a plain adder would give
  bool clo = false, chi = true;
  const uint64_t s = simd_two24_add(x, y, 0, &clo, &chi);
  EXPECT_EQ(s, simd_pack(5, 0));
  EXPECT_TRUE(clo);
  EXPECT_FALSE(chi);
}

// The MSB lane wraps modulo 2^24 and nothing leaves the 48-bit word.
TEST(SimdAcc48, MsbLaneWrapsAlone) {
  bool clo = true, chi = false;
  const uint64_t s =
      simd_two24_add(simd_pack(0xFFFFFE, 7), simd_pack(1, 1), simd_pack(2, 0), &clo, &chi);
  EXPECT_EQ(s, simd_pack(1, 8));
  EXPECT_FALSE(clo);
  EXPECT_TRUE(chi);
  EXPECT_EQ(s >> 48, 0u);
}

// Three operands with both lanes near the boundary: each lane is its own sum modulo 2^24.
TEST(SimdAcc48, ThreeOperandLanesIndependent) {
  const uint64_t a = simd_pack(0x800000, 0x800000), b = simd_pack(0x7FFFFF, 0x7FFFFF),
                 c = simd_pack(0x000002, 0x000001);
  EXPECT_EQ(simd_two24_add(a, b, c), simd_pack(0x000001, 0x000000));
}

// The Z-multiplexer reset starts a new accumulation; otherwise P accumulates.
TEST(SimdAcc48, ResetSelectsZero) {
  SimdAcc48 acc;
  acc.step(simd_pack(1, 2), simd_pack(3, 4), true);
  EXPECT_EQ(acc.p(), simd_pack(4, 6));
  acc.step(simd_pack(1, 1), 0, false);
  EXPECT_EQ(acc.p(), simd_pack(5, 7));
  acc.step(simd_pack(9, 9), 0, true);
  EXPECT_EQ(acc.p(), simd_pack(9, 9));
}

// Figure 3.21: the row 1..8 in pairs. With Ia = {A(x,y) | A(x,y)} and Ib = {A(x,y+1) | AD(x,y+1)}
// the fourth pair gives RS(x,y) = 7 + 6 + 15 = 28 and RS(x,y+1) = 7 + 8 + 21 = 36.
TEST(SimdAcc48, Figure321PackingGivesRowSums) {
  SimdAcc48 acc;
  const uint64_t row[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  uint64_t ad = 0;
  const uint64_t expect_lo[4] = {1, 6, 15, 28}, expect_hi[4] = {3, 10, 21, 36};
  for (int j = 0; j < 4; ++j) {
    const uint64_t lo = row[2 * j], hi = row[2 * j + 1];
    acc.step(simd_pack(lo, lo), simd_pack(hi, j == 0 ? 0 : ad), j == 0);
    ad = hi;
    EXPECT_EQ(simd_lsb(acc.p()), expect_lo[j]) << j;
    EXPECT_EQ(simd_msb(acc.p()), expect_hi[j]) << j;
  }
}
