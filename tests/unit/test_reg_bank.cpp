#include <gtest/gtest.h>

#include "platform/sim/reg_bank.h"

using namespace zvp;

TEST(RegBank, ResetReadOnlyW1cAndUnknownOffsets) {
  RegBank rb;
  int hooks = 0;
  rb.add(0x0, {"CR", 0x00010000u, 0x0001FFFFu, 0, [&](uint32_t, uint32_t) { ++hooks; }, nullptr});
  rb.add(0x4, {"SR", 0x00000001u, 0x00000000u, 0x00007000u, nullptr, nullptr});
  uint32_t v = 0;
  ASSERT_EQ(rb.read(0x0, v), RegStatus::Ok);
  EXPECT_EQ(v, 0x00010000u);
  rb.write(0x0, 0xFFFFFFFFu);
  rb.read(0x0, v);
  EXPECT_EQ(v, 0x0001FFFFu);
  EXPECT_EQ(hooks, 1);
  rb.set_bits(0x4, 0x3000);
  rb.write(0x4, 0x1000 | 0x1);  // clears bit 12 only; bit 0 is read-only
  rb.read(0x4, v);
  EXPECT_EQ(v, 0x2001u);
  EXPECT_EQ(rb.read(0x8, v), RegStatus::AddressError);
  EXPECT_EQ(rb.write(0x2, 1), RegStatus::AddressError);
  EXPECT_EQ(rb.errors, 2u);
  rb.write(0x0, 0x0, 0x1);  // byte lane 0 only
  rb.read(0x0, v);
  EXPECT_EQ(v, 0x0001FF00u);
}
