// software_integral_image: result against cv::integral, counts against the documented model.
#include <gtest/gtest.h>

#include <vector>

#include "ip/iim/iim_sw.h"
#include "ip/iim/tests/iim_test_util.h"

using namespace zvp;
using namespace zvp::iim_test;

TEST(IimSoftware, MatchesCvIntegral) {
  for (auto [m, n] : {std::make_pair(640, 480), std::make_pair(1920, 1080), std::make_pair(3, 5)}) {
    const cv::Mat img = random_image(m, n, 21);
    cv::Mat out(n, m, CV_32S);
    software_integral_image(img.ptr<uint8_t>(), img.step1(),
                            reinterpret_cast<uint32_t*>(out.ptr<int32_t>()), out.step1(), m, n);
    EXPECT_EQ(count_mismatches(out, reference_iim(img)), 0u) << m << "x" << n;
  }
}

TEST(IimSoftware, All255At1920x1080) {
  const cv::Mat img(1080, 1920, CV_8U, cv::Scalar(255));
  cv::Mat out(1080, 1920, CV_32S);
  software_integral_image(img.ptr<uint8_t>(), img.step1(),
                          reinterpret_cast<uint32_t*>(out.ptr<int32_t>()), out.step1(), 1920, 1080);
  EXPECT_EQ(static_cast<uint32_t>(out.at<int32_t>(1079, 1919)), 1920u * 1080u * 255u);
}

// 640x480: row 0 costs 1 L / 3 ALU / 1 S / 1 B per pixel, the other rows 2 L / 4 ALU / 1 S / 1 B,
// each row 4 ALU + 1 B more, the call 4 ALU + 1 B.
TEST(IimSoftware, InstructionCountsOfTheModel) {
  const uint64_t m = 640, n = 480;
  const cv::Mat img = random_image(640, 480, 22);
  std::vector<uint32_t> out(m * n);
  const SwIimCounts c = software_integral_image(img.ptr<uint8_t>(), m, out.data(), m, 640, 480);
  EXPECT_EQ(c.loads, m + 2 * m * (n - 1));
  EXPECT_EQ(c.int_alu, 3 * m + 4 * m * (n - 1) + 4 * n + 4);
  EXPECT_EQ(c.stores, m * n);
  EXPECT_EQ(c.branches, m * n + n + 1);
  EXPECT_EQ(c.bytes_loaded, m * n + 4 * m * (n - 1));
  EXPECT_EQ(c.bytes_stored, 4 * m * n);
  EXPECT_EQ(c.total(), c.loads + c.int_alu + c.stores + c.branches);
}
