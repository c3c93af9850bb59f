// Eq. 13 and Table 3.3.
#include <gtest/gtest.h>

#include "ip/iim/iim_width.h"

using namespace zvp;

TEST(IimWidth, Table33IimBits) {
  EXPECT_EQ(iim_value_bits(320, 240), 25u);
  EXPECT_EQ(iim_value_bits(640, 480), 27u);
  EXPECT_EQ(iim_value_bits(1280, 720), 28u);
  EXPECT_EQ(iim_value_bits(1920, 1080), 29u);
}

// Table 3.3 lists 17/18/19/20; the largest row sum of a 1920-pixel row, 489600, needs 19 bits
// (the table rounds log2(489600) + 1 = 19.9 up).
TEST(IimWidth, Table33RsBits) {
  EXPECT_EQ(iim_rs_bits(320), 17u);
  EXPECT_EQ(iim_rs_bits(640), 18u);
  EXPECT_EQ(iim_rs_bits(1280), 19u);
  EXPECT_EQ(iim_rs_bits(1920), 19u);
  EXPECT_LT(1920u * 255u, 1u << 19);
}

// Every RS of Table 3.3 fits one 24-bit lane of a 48-bit DSP (k >= 40 suffices, section 3.5.2).
TEST(IimWidth, RsFitsSimdLane) {
  EXPECT_LE(iim_rs_bits(65536), 24u);
  EXPECT_GT(iim_rs_bits(65794), 24u);
}

TEST(IimWidth, BoundaryOfBitLength) {
  EXPECT_EQ(bit_length(0), 0u);
  EXPECT_EQ(bit_length(1), 1u);
  EXPECT_EQ(bit_length(255), 8u);
  EXPECT_EQ(bit_length(256), 9u);
}
