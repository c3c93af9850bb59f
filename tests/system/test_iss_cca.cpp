// The two CCA systems with their firmware as Cortex-A9 programs (cpu.mode = iss: cca1s_app and
// cca2d_app compiled for the A9, firmware/apps/cca/*_arm.cpp) against the same scenarios with
// the native firmware:
// - the results are bit-identical: each run checks its records (cca1s) or its provisional and
//   final label frames and the Features Table's boxes (cca2d) bit for bit against the golden
//   model, so two runs without a mismatch hold the same bits; the counts they report agree;
// - the frame rate is the PL's and the DDR's: within 0.5 % of native mode (the CPU's time
//   between the register accesses differs: the executed program against the cost model).
#include <sys/stat.h>

#include "scenario_run.h"

namespace zvp::test {
namespace {

const ScenarioRunner kRun("iss_cca_");

TEST(IssCca, OneScanRecordsEqualNativeModeAndTheRateMatches) {
  if (!iss_program_ready(kRun, "cca1s")) GTEST_SKIP() << "no ARM firmware or ISS in this build (gcc-arm-none-eabi, libunicorn-dev)";
  const std::string args = "--config " + kConfigDir + "cca1s_z7020_100_nl256.ini";
  const NativeAndIss p = run_native_and_iss(kRun, "cca1s", args, "cca1s");
  ASSERT_TRUE(p.ok());
  expect_zero_in_both(p, {"model_mismatch_frames", "opencv_mismatch_frames", "dma_errors"});
  expect_equal_in_both(p, {"frames", "components", "labels_used_last"});
  EXPECT_GT(metric(p.iss, "iss.irqs_taken"), 0);
  expect_close_in_both(p, {"fps", "frame_period_us"}, 0.005);
}

TEST(IssCca, TwoDTableLabelFramesEqualNativeModeAndTheRateMatches) {
  if (!iss_program_ready(kRun, "cca2d")) GTEST_SKIP() << "no ARM firmware or ISS in this build";
  const std::string args = "--config " + kConfigDir + "cca2d_z7045_225_nl64.ini";
  const NativeAndIss p = run_native_and_iss(kRun, "cca2d", args, "cca2d");
  ASSERT_TRUE(p.ok());
  expect_zero_in_both(p, {"verify_errors", "box_errors", "dma_errors"});
  expect_equal_in_both(p, {"frames", "verified_frames", "boxes_checked", "labels_used", "overflow_frames"});
  EXPECT_GT(metric(p.iss, "verified_frames"), 0);
  expect_close_in_both(p, {"fps", "frame_period_us"}, 0.005);
}

}  // namespace
}  // namespace zvp::test
