// What-ifs of the integral-image system (Figure 3.22) from config alone, each against a
// closed-form expectation of the direction and size of its effect:
//  - a 1 GB/s video master on HP3 (scenarios/configs/whatif/iim_video_master_hp3.ini);
//  - the accelerator on its own PL clock, apart from its VDMAs (whatif/iim_accel_clock.ini);
//  - the VDMAs' HP ports as design data: the shipped two-port design is the four-port one with
//    two m_axi keys changed.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "scenario_run.h"

namespace {

using zvp::test::Result;
const std::string& kCfg = zvp::test::kConfigDir;
const zvp::test::ScenarioRunner sc("whatif_iim_", "iim");
constexpr auto& m = zvp::test::metric;
const std::string kBase = "--config " + kCfg + "iim_z7020_65.ini";
constexpr double kM = 640, kN = 480, kPl = 65e6;
constexpr double kFrameCycles = kM * kN / 8 + 7;  // the accelerator at full rate

}  // namespace

// The master (traffic_gen, 1000 MB/s, half reads and half writes, 8 bursts of 16 x 8 bytes in
// flight) shares S_AXI_HP3 with vdma3. The port runs on the masters' 65 MHz FCLK and moves at
// most 8 bytes per cycle per direction: its write channel carries 520 MB/s, and vdma3's S2MM
// alone needs all of it at full rate (channel 3 writes 8 bytes per accelerator cycle: m*n bytes
// per frame). The master asks for 500 MB/s of writes, so both writers stay backlogged and share
// the channel: per-burst arbitration gives vdma3 at most half (260 MB/s), and at least the share
// of its 4 outstanding bursts against the master's 8 (1/3: 173 MB/s). The accelerator runs at
// vdma3's pace: fps = vdma3's write rate / (m*n) in [564, 846] (1675 without the master), and
// every lost cycle is an output stall: stall per frame = clock / fps - (m*n/8 + 7). The DDR is
// not the bottleneck: with less traffic in total its utilisation falls. At 250 MB/s the master
// gets all it asks (125 MB/s of writes) and vdma3 the rest: fps = (520 - 125) MB/s / (m*n) = 1286.
TEST(WhatIfIim, VideoMasterOnHp3HalvesTheFrameRate) {
  const nlohmann::json a = sc.run_json(kBase, "base");
  const nlohmann::json b = sc.run_json("--config " + kCfg + "whatif/iim_video_master_hp3.ini", "video");
  const double fps0 = m(a, "fps"), fps1 = m(b, "fps");
  const double share_hi = 0.5 * 8 * kPl / (kM * kN), share_lo = 8 * kPl / 3 / (kM * kN);
  EXPECT_GT(fps0, 1600);
  EXPECT_LT(fps1, share_hi * 1.02) << "above the fair share of HP3's write channel";
  EXPECT_GT(fps1, share_lo * 0.98) << "below vdma3's share by outstanding bursts";
  EXPECT_NEAR(m(b, "stall_cycles_per_frame"), kPl / fps1 - kFrameCycles, 0.01 * kPl / fps1);
  EXPECT_GT(m(b, "stall_cycles_per_frame"), 100 * m(a, "stall_cycles_per_frame"));
  EXPECT_GT(m(b, "ips.video_tg.bytes"), 0);
  EXPECT_LT(m(b, "ddr_utilisation"), m(a, "ddr_utilisation"));
  EXPECT_EQ(m(b, "verify_errors"), 0);
  const nlohmann::json c =
      sc.run_json("--config " + kCfg + "whatif/iim_video_master_hp3.ini --set video_tg.rate_mbps=250", "video250");
  const double fps_rest = (8 * kPl - 125e6) / (kM * kN);
  EXPECT_NEAR(m(c, "fps"), fps_rest, 0.02 * fps_rest);
}

// The accelerator on clock `acc` (150 MHz, its Fmax) while the VDMAs and the combiner stay on
// the 65 MHz FCLK; its five streams cross through AXI4-Stream clock converters. The VDMAs move
// one 64-bit input beat and four 64-bit output beats per 65 MHz cycle at most, so the frame rate
// stays at the VDMAs' 65e6 / (m*n/8 + 7) = 1692 fps, and the accelerator waits the other
// (150/65 - 1) * m*n/8 = 50215 of its cycles per frame (output stalls and input starvation).
// Slower than the VDMAs (50 MHz), the accelerator sets the pace: fps = 50e6 / (m*n/8 + 7), no
// stall. Without the converters the design is refused.
TEST(WhatIfIim, AcceleratorOnItsOwnClock) {
  const std::string cfg = "--config " + kCfg + "whatif/iim_accel_clock.ini";
  const nlohmann::json f = sc.run_json(cfg, "acc150");
  EXPECT_EQ(m(f, "clock_mhz"), 150);
  EXPECT_NEAR(m(f, "fps"), kPl / kFrameCycles, 0.02 * kPl / kFrameCycles);
  const double wait = (150e6 / kPl - 1) * kM * kN / 8;
  EXPECT_NEAR(m(f, "stall_cycles_per_frame") + m(f, "starve_cycles_per_frame"), wait, 0.05 * wait);
  EXPECT_EQ(m(f, "verify_errors"), 0);

  const nlohmann::json s = sc.run_json(cfg + " --set bd.clock.acc.mhz=50", "acc50");
  EXPECT_NEAR(m(s, "fps"), 50e6 / kFrameCycles, 0.01 * 50e6 / kFrameCycles);
  EXPECT_EQ(m(s, "stall_cycles_per_frame"), 0);
  EXPECT_EQ(m(s, "verify_errors"), 0);

  const Result r = sc.run(cfg + " --set bd.stream.iim_s_axis.cdc=false");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bd.stream.iim_s_axis.cdc"), std::string::npos) << r.out;
}

// system.hp_ports picks a shipped design; the same hardware from the four-port design by its
// m_axi keys gives the same run, to the last digit.
TEST(WhatIfIim, HpPortsAreDesignKeys) {
  const nlohmann::json a = sc.run_json(kBase + " --set system.hp_ports=2 --set run.frames=2", "hp2");
  const nlohmann::json b =
      sc.run_json(kBase + " --set bd.vdma2.m_axi=hp0 --set bd.vdma3.m_axi=hp2 --set run.frames=2", "keys");
  for (const char* k : {"fps", "stall_cycles_per_frame", "bw.hp0.gbps", "bw.hp2.gbps", "ddr_utilisation"})
    EXPECT_EQ(m(a, k), m(b, k)) << k;
  EXPECT_FALSE(b["metrics"].contains("bw.hp1.gbps"));
}
