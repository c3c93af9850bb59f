// IimConfig::validate: every rejected parameter is named with its value.
#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>

#include "ip/iim/iim_core.h"
#include "platform/sim/cycle_engine.h"

using namespace zvp;

namespace {
// The message of the std::invalid_argument thrown by validate(), or "" when none is thrown.
std::string reject(const IimConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
IimConfig sized(uint32_t m, uint32_t n) {
  IimConfig c;
  c.width = m;
  c.height = n;
  return c;
}
bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(IimConfig, DefaultsAndPaperSizesAccepted) {
  EXPECT_EQ(reject(IimConfig{}), "");
  EXPECT_EQ(reject(sized(320, 240)), "");
  EXPECT_EQ(reject(sized(1920, 1080)), "");
  EXPECT_EQ(reject(sized(4, 4)), "");   // Figure 3.18: one group, row buffer unused
  EXPECT_EQ(reject(sized(10, 8)), "");  // smallest width with a row buffer (depth 0)
}

TEST(IimConfig, OddWidthRejected) {
  const std::string e = reject(sized(641, 480));
  EXPECT_TRUE(has(e, "iim.width = 641")) << e;
  EXPECT_TRUE(has(e, "even")) << e;
}

TEST(IimConfig, ZeroSizesRejected) {
  EXPECT_TRUE(has(reject(sized(0, 480)), "iim.width = 0"));
  EXPECT_TRUE(has(reject(sized(640, 0)), "iim.height = 0"));
}

TEST(IimConfig, HeightNotMultipleOf4Rejected) {
  const std::string e = reject(sized(640, 482));
  EXPECT_TRUE(has(e, "iim.height = 482")) << e;
  EXPECT_TRUE(has(e, "multiples of 4")) << e;
}

TEST(IimConfig, TooLargeRejected) {
  EXPECT_TRUE(has(reject(sized(1922, 1080)), "iim.width = 1922"));
  EXPECT_TRUE(has(reject(sized(1920, 1084)), "iim.height = 1084"));
  IimConfig c = sized(640, 480);
  c.max_width = 65538;
  EXPECT_TRUE(has(reject(c), "iim.max_width = 65538"));
  c = sized(640, 480);
  c.max_height = 65540;
  EXPECT_TRUE(has(reject(c), "iim.max_height = 65540"));
}

TEST(IimConfig, NarrowWidthWithSeveralGroupsRejected) {
  const std::string e = reject(sized(8, 8));
  EXPECT_TRUE(has(e, "iim.width = 8")) << e;
  EXPECT_TRUE(has(e, ">= 10")) << e;
}

// Table 3.3 / eq. 13: 1920x1080 needs 29 bits; 28 is refused, 29 accepted.
TEST(IimConfig, OutputWidthTooNarrowRejected) {
  IimConfig c = sized(1920, 1080);
  c.out_bits = 28;
  const std::string e = reject(c);
  EXPECT_TRUE(has(e, "iim.out_bits = 28")) << e;
  EXPECT_TRUE(has(e, "1920x1080")) << e;
  EXPECT_TRUE(has(e, "needs 29")) << e;
  c.out_bits = 29;
  EXPECT_EQ(reject(c), "");
  c.out_bits = 33;
  EXPECT_TRUE(has(reject(c), "iim.out_bits = 33"));
  c.out_bits = 0;
  EXPECT_TRUE(has(reject(c), "iim.out_bits = 0"));
}

TEST(IimConfig, CoreRejectsBadConfigAndStreams) {
  AxisFifo in("in", 8, 2), narrow("narrow", 4, 2);
  AxisFifo o0("o0", 8, 2), o1("o1", 8, 2), o2("o2", 8, 2), o3("o3", 8, 2);
  const std::array<AxisFifo*, 4> out{&o0, &o1, &o2, &o3};
  EXPECT_THROW(IimCore(sized(641, 480), in, out), std::invalid_argument);
  EXPECT_THROW(IimCore(IimConfig{}, narrow, out), std::invalid_argument);
  EXPECT_THROW(IimCore(IimConfig{}, in, {&o0, &o1, &narrow, &o3}), std::invalid_argument);
  EXPECT_THROW(IimCore(IimConfig{}, in, {&o0, nullptr, &o2, &o3}), std::invalid_argument);
  EXPECT_NO_THROW(IimCore(IimConfig{}, in, out));
}
