// The CNN system and vdma_frames with their firmware as Cortex-A9 programs (cpu.mode = iss: cnn_vgg16_app
// compiled for the A9, firmware/apps/cnn_vgg16/cnn_vgg16_arm.cpp) against the same scenario
// with the native firmware, on a reduced network (two CONV layers, two FC layers):
// - the results are bit-identical: every layer's ofmaps equal cnn_ref (net.verify), the last
//   ofmaps' and the FC outputs' checksums and the class are the same, and each mode's NEON FC
//   code equals its plain code;
// - the accelerator's cycles are the PL's and the DDR's: within 0.5 % of native mode (the CPU's
//   time between the register accesses and around the interrupts differs: the executed
//   program against the cost model);
// - the FC layers' times are the executed code's (not compared: the cost model's are not);
// - vdma_frames replaying frames from DDR: the same frames in the stores, the frame rate,
//   the timer's frame period and the bandwidth within 0.5 %.
#include <sys/stat.h>

#include "scenario_run.h"

namespace zvp::test {
namespace {

const ScenarioRunner kRun("iss_cnn_", "cnn_vgg16");
const std::string kVggArgs = "--config " + kConfigDir +
                             "cnn_vgg16_z7020_tm8_tn2.ini --set net.network=custom "
                             "--set net.layers=224x224x16-4p,112x112x4-2p --set net.fc=6272-16,16-8 --set net.verify=true";

TEST(IssCnn, Vgg16FeatureMapsAndFcOutputsEqualNativeModeAndTheCyclesMatch) {
  if (!iss_program_ready(kRun, "cnn_vgg16")) GTEST_SKIP() << "no ARM firmware or ISS in this build (gcc-arm-none-eabi, libunicorn-dev)";
  const NativeAndIss p = run_native_and_iss(kRun, "cnn_vgg16", kVggArgs, "vgg");
  ASSERT_TRUE(p.ok());
  expect_zero_in_both(p, {"verify_errors", "fc_mismatch"});
  expect_equal_in_both(p, {"ofmaps_checksum", "fc_output_checksum", "fc_class", "conv_macs", "ips.cnn.layers"});
  expect_close_in_both(p, {"conv_cycles", "layers.conv1.cycles"}, 0.005);
  EXPECT_GT(metric(p.iss, "iss.irqs_taken"), 0);
  // The FC layers ran as code: NEON faster than plain, every variant timed.
  EXPECT_GT(metric(p.iss, "t_fc_softmax_plain_ms"), metric(p.iss, "t_fc_softmax_ms"));
  EXPECT_GT(metric(p.iss, "t_fc_softmax_gemv_ms"), 0);
}

TEST(IssCnn, Vgg16ModeIssNamesTheMissingProgram) {
  if (!iss_program_ready(kRun, "cnn_vgg16")) GTEST_SKIP() << "no ARM firmware or ISS in this build";
  Result r = kRun.run("cnn_vgg16", kVggArgs + " --set cpu.mode=iss --set cpu.elf=/nonexistent/fw.elf --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cpu.elf"), std::string::npos) << r.out;
  // Another system's program is not this one's.
  r = kRun.run("cnn_vgg16", kVggArgs + " --set cpu.mode=iss --set cpu.elf=" + std::string(ZVP_BUILD_DIR) +
                                "/firmware/arm/cca1s.elf --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("zvp_cnn_vgg16_params"), std::string::npos) << r.out;
}

TEST(IssVdmaFrames, StoresEqualNativeModeAndTheFrameRateMatches) {
  if (!iss_program_ready(kRun, "vdma_frames")) GTEST_SKIP() << "no ARM firmware or ISS in this build";
  const std::string args = "--config " + kConfigDir + "vdma_frames_ddr.ini --set frames.count=4";
  const NativeAndIss p = run_native_and_iss(kRun, "vdma_frames", args, "vdma");
  ASSERT_TRUE(p.ok());
  expect_zero_in_both(p, {"store_verify_errors", "vdma_error_status", "capture_frame_drops"});
  expect_equal_in_both(p, {"frames_captured", "store_frame"});
  expect_close_in_both(p, {"capture_fps", "frame_period_timer_counts", "bw_vdma_in_mbps"}, 0.005);
  EXPECT_GT(metric(p.iss, "iss.irqs_taken"), 0);
  const Result r = kRun.run("vdma_frames", args + " --set cpu.mode=iss --set cpu.elf=/nonexistent/fw.elf --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cpu.elf"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace zvp::test
