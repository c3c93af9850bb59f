// The plain reference on hand-checked cases.
#include <gtest/gtest.h>

#include <cmath>

#include "ip/cnn_simd/cnn_ref.h"

using namespace zvp;
namespace cr = zvp::cnn_ref;

// 3x3 all-ones kernel on a 3x3 ramp: corners see 4 values, edges 6, the centre 9 (zero padding).
TEST(CnnRef, ConvZeroPadding) {
  const std::vector<uint8_t> in = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::vector<int8_t> k(9, 1);
  const auto out = cr::conv(in, k, 1, 1, 3, 3, 3);
  const std::vector<int32_t> want = {12, 21, 16, 27, 45, 33, 24, 39, 28};
  EXPECT_EQ(out, want);
}

// Two ifmaps with kernels +1 and -2 centred: out = a - 2b, pixel-wise.
TEST(CnnRef, ConvSumsOverIfmaps) {
  const std::vector<uint8_t> in = {10, 20, 30, 40, 1, 2, 3, 4};
  std::vector<int8_t> k(2 * 9, 0);
  k[4] = 1;
  k[9 + 4] = -2;
  EXPECT_EQ(cr::conv(in, k, 2, 1, 2, 2, 3), (std::vector<int32_t>{8, 16, 24, 32}));
}

TEST(CnnRef, ReluQuantShiftAndSaturate) {
  EXPECT_EQ(cr::relu_quant(-5, 2), 0);
  EXPECT_EQ(cr::relu_quant(0, 0), 0);
  EXPECT_EQ(cr::relu_quant(1023, 2), 255);
  EXPECT_EQ(cr::relu_quant(1024, 2), 255);  // saturates
  EXPECT_EQ(cr::relu_quant(1019, 2), 254);
  EXPECT_EQ(cr::relu_quant(70000, 8), 255);
}

TEST(CnnRef, PoolMaxAverage) {
  const std::vector<uint8_t> x = {1, 2, 9, 9, 3, 4, 9, 8};  // 2x4
  EXPECT_EQ(cr::pool2x2(x, 1, 2, 4, cr::Pool::kMax), (std::vector<uint8_t>{4, 9}));
  EXPECT_EQ(cr::pool2x2(x, 1, 2, 4, cr::Pool::kAvg), (std::vector<uint8_t>{2, 8}));  // 10/4, 35/4
  EXPECT_THROW(cr::pool2x2(x, 1, 2, 4, cr::Pool::kStochastic), std::invalid_argument);
}

TEST(CnnRef, FcAndSoftmax) {
  const std::vector<uint8_t> in = {1, 2, 3};
  const std::vector<int8_t> w = {1, 1, 1, -1, 0, 2};
  EXPECT_EQ(cr::fc(in, w, 3, 2), (std::vector<int32_t>{6, 5}));
  const auto l = cr::softmax({0, 16}, 4);  // exp(0), exp(1)
  EXPECT_NEAR(l[0], 1.0 / (1.0 + std::exp(1.0)), 1e-12);
  EXPECT_NEAR(l[0] + l[1], 1.0, 1e-12);
}
