// The standard-IP scenarios end to end through the binaries a user runs: vdma_frames (camera
// -> VDMA -> triple-buffered frame stores -> VDMA -> video out, or replay from DRAM) and
// dma_loopback with its 1 MB config: data, frame rates, bandwidth and cycle counts that do
// not depend on --vcd.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "scenario_run.h"

namespace {

using zvp::test::Result;
const std::string& kCfg = zvp::test::kConfigDir;
const zvp::test::ScenarioRunner sc("");
constexpr auto& m = zvp::test::metric;

// A 64x48 frame with short blanking on both sides, so that a run is a few ms simulated.
const std::string kSmall =
    "--config " + kCfg +
    "vdma_frames.ini --set frames.width=64 --set frames.height=48 "
    "--set frames.stride=256 --set camera.h_blank=16 --set camera.v_blank=4 "
    "--set camera.pclk_mhz=3 --set video_out.pclk_mhz=6 --set video_out.h_fp=4 "
    "--set video_out.h_sync=8 --set video_out.h_bp=4 --set video_out.v_fp=2 "
    "--set video_out.v_sync=1 --set video_out.v_bp=2 ";

}  // namespace

TEST(VdmaFrames, CameraFramesReachTheStoresAndTheDisplayIntact) {
  nlohmann::json j = sc.run_json("vdma_frames", kSmall + "--set frames.count=5", "vf_cam");
  EXPECT_EQ(m(j, "frames_captured"), 5);
  EXPECT_EQ(m(j, "store_verify_errors"), 0);
  EXPECT_EQ(m(j, "display_verify_errors"), 0);
  EXPECT_EQ(m(j, "capture_frame_drops"), 0);
  EXPECT_EQ(m(j, "vdma_error_status"), 0);
  EXPECT_GT(j["ips"]["video_out"]["frames_shown"].get<double>(), 2);
  EXPECT_EQ(j["ips"]["video_out"]["late_lines"].get<double>(), 0);
  // Once locked the display shows every frame of its timing: 6 MHz / (80 x 53 clocks).
  EXPECT_NEAR(m(j, "display_fps"), 6e6 / (80.0 * 53.0), 0.01);
}

TEST(VdmaFrames, CaptureRateIsTheCameraFrameRate) {
  nlohmann::json j = sc.run_json("vdma_frames", kSmall + "--set frames.count=5", "vf_rate");
  // (64 + 16) x (48 + 4) pixel clocks at 3 MHz.
  const double fps = 3e6 / (80.0 * 52.0);
  EXPECT_NEAR(m(j, "capture_fps"), fps, fps * 1e-4);
  // AXI Timer at 150 MHz: one frame is 4160 camera clocks = 208000 timer counts; the
  // interrupt entry of each frame may land one PL cycle later than the last.
  EXPECT_NEAR(m(j, "frame_period_timer_counts"), 208000, 16);
  // From the camera's first pixel to the interrupt: the frame itself (47 lines of 80 clocks
  // and 64 pixels = 3824 clocks = 1274.67 us) plus the last burst and the interrupt entry.
  EXPECT_GT(m(j, "frame_latency_ms_mean"), 1.27467);
  EXPECT_LT(m(j, "frame_latency_ms_mean"), 1.27467 + 0.005);
}

TEST(VdmaFrames, ReplayFromDdrIsLimitedByTheSixteenBitStream) {
  nlohmann::json j =
      sc.run_json("vdma_frames",
                  "--config " + kCfg +
                      "vdma_frames_ddr.ini --set frames.width=128 "
                      "--set frames.height=64 --set frames.stride=512 --set frames.count=4 "
                      "--set frames.display=false",
                  "vf_ddr");
  EXPECT_EQ(m(j, "store_verify_errors"), 0);
  // One 16-bit beat per PL cycle: 128 x 64 cycles per frame at 150 MHz, plus the first
  // line's read round trip (frames do not overlap), well within one line.
  const double ideal_ms = 128.0 * 64 / 150e6 * 1e3;
  EXPECT_GE(m(j, "frame_latency_ms_mean"), ideal_ms);
  EXPECT_LT(m(j, "frame_latency_ms_mean"), ideal_ms + 128.0 / 150e6 * 1e3);
  EXPECT_NEAR(m(j, "bw_vdma_in_s2mm_mbps"), m(j, "bw_vdma_in_mm2s_mbps"),
              m(j, "bw_vdma_in_mm2s_mbps") * 0.05);
}

TEST(VdmaFrames, CycleCountsDoNotDependOnVcd) {
  const std::string args = kSmall + "--set frames.count=3";
  nlohmann::json a = sc.run_json("vdma_frames", args, "vf_novcd");
  nlohmann::json b = sc.run_json("vdma_frames", args + " --vcd " + sc.tmp("vf.vcd"), "vf_vcd");
  EXPECT_EQ(m(a, "frame_period_timer_counts"), m(b, "frame_period_timer_counts"));
  EXPECT_EQ(m(a, "frame_latency_ms_mean"), m(b, "frame_latency_ms_mean"));
  EXPECT_EQ(a["ips"]["vdma_out"]["mm2s"]["bytes"], b["ips"]["vdma_out"]["mm2s"]["bytes"]);
  std::ifstream vcd(sc.tmp("vf.vcd"));
  EXPECT_TRUE(vcd.good());
}

TEST(VdmaFrames, BadStrideExits2AndNamesTheKey) {
  Result r = sc.run("vdma_frames", "--set frames.stride=100");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("frames.stride"), std::string::npos) << r.out;
}

TEST(DmaLoopback, OneMegabyteIsBusLimitedOnHp0) {
  nlohmann::json j =
      sc.run_json("dma_loopback", "--config " + kCfg + "dma_loopback_1mb.ini", "dma1mb");
  EXPECT_EQ(m(j, "verify_errors"), 0);
  EXPECT_EQ(m(j, "transfers_done"), 4);
  // 1 MB at 8 B per 150 MHz cycle each way: 873.81 us, plus the pipeline fill and the
  // interrupt (a few us).
  const double ideal_us = 1048576.0 / 8 / 150.0;
  EXPECT_GT(m(j, "latency_us_mean"), ideal_us);
  EXPECT_LT(m(j, "latency_us_mean"), ideal_us + 3.0);
}

TEST(DmaLoopback, CycleCountsDoNotDependOnVcd) {
  const std::string args = "--set loopback.bytes=65536 --set loopback.transfers=2";
  nlohmann::json a = sc.run_json("dma_loopback", args, "dma_novcd");
  nlohmann::json b = sc.run_json("dma_loopback", args + " --vcd " + sc.tmp("dma.vcd"), "dma_vcd");
  EXPECT_EQ(m(a, "latency_us_mean"), m(b, "latency_us_mean"));
  EXPECT_EQ(m(a, "latency_us_first"), m(b, "latency_us_first"));
}
