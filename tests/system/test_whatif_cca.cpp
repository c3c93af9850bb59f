// Architecture what-ifs of the two CCA systems from config alone (scenarios/configs/whatif/):
// cca2d with background AXI traffic on its free HP ports, and cca1s with the accelerator on a
// PL clock of its own. Each test derives the expected direction and size of the effect in
// closed form from the design's widths, clocks and the DDR limit, and checks the run against it.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "scenario_run.h"

namespace {

using zvp::test::ScenarioRunner;
const std::string& kCfg = zvp::test::kConfigDir;
const ScenarioRunner sc("whatif_cca_");
constexpr auto& m = zvp::test::metric;

#define NEED(bin)                             \
  if (!ScenarioRunner::built(bin))            \
    GTEST_SKIP() << bin << " not built (configure with the axi_dma and cca IPs)"

// Bytes the cca2d system moves per pixel: DMA0 reads 1 and writes 2, DMA1 reads 2 and writes 2.
constexpr double kCca2dBytesPerPixel = 7;
constexpr double kPixels = 640 * 480;

}  // namespace

// One generator asking 800 MB/s on HP1. The CCA needs 7 B/pixel x 307200 x 724 fps = 1.56 GB/s;
// with the generator's 0.8 GB/s the DDR is below its limit, so (1) the generator gets its rate,
// (2) the fps does not rise and falls by less than 0.5 % (the DMAs' outstanding bursts hide the
// longer DDR latency), (3) DMA0's bursts on HP0 (HP1 shares its DDR controller port) wait longer.
TEST(WhatIfCca2d, ABackgroundMasterOnHp1GetsItsRateAndLeavesTheFrameRate) {
  NEED("cca2d");
  auto base = sc.run_json("cca2d", "--config " + kCfg + "cca2d_z7045_225_nl64.ini", "c2");
  auto w = sc.run_json("cca2d", "--config " + kCfg + "whatif/cca2d_tg_hp1.ini", "tg_hp1");
  const double fps0 = m(base, "fps"), fps = m(w, "fps");
  const double cca_gbps = kCca2dBytesPerPixel * kPixels * fps0 / 1e9;
  ASSERT_LT(cca_gbps + 0.8, m(w, "ports.ddr.limit_gbps"));  // the premise: headroom in the DDR
  // The CCA's own traffic is exactly 7 bytes per pixel with or without the generator.
  const double frames = m(w, "frames");
  EXPECT_EQ(m(w, "ports.hp0.read_bytes") + m(w, "ports.hp0.write_bytes") + m(w, "ports.hp2.read_bytes") +
                m(w, "ports.hp2.write_bytes"),
            kCca2dBytesPerPixel * kPixels * frames);
  EXPECT_EQ(m(w, "verify_errors"), 0);
  EXPECT_EQ(m(w, "box_errors"), 0);
  EXPECT_NEAR(m(w, "ips.tg.bytes") / m(w, "sim.sim_time_s") / 1e6, 800, 800 * 0.02);
  EXPECT_LE(fps, fps0 * (1 + 1e-9));
  EXPECT_GT(fps, fps0 * 0.995);
  EXPECT_GT(m(w, "ports.hp0.avg_latency_cycles"), m(base, "ports.hp0.avg_latency_cycles"));
  EXPECT_GT(m(w, "ports.ddr.utilisation"), m(base, "ports.ddr.utilisation"));
}

// Two generators as fast as HP1 and HP3 take them. The DDR saturates, but round-robin over the
// controller ports gives each busy one (HP0+HP1, HP2+HP3) half of it, shared by its two HP
// ports: each HP port keeps about a quarter of the DDR limit (5.17 / 4 = 1.29 GB/s), more than DMA0 (3 B/pixel: 0.67 GB/s) or DMA1 (4 B/pixel: 0.89 GB/s) need: the fps
// stays within 0.5 % and the latencies grow. The generators get the DDR time the CCA leaves:
// their bytes = (busy fraction x t x peak - CCA reads / eff_seq_read - CCA writes /
// eff_seq_write) / (0.5 / eff_rand_read + 0.5 / eff_rand_write) (UG585 efficiencies of the
// config; the turnarounds make the rest, within 3 %).
TEST(WhatIfCca2d, TwoSaturatingMastersFillTheDdrButRoundRobinKeepsTheFrameRate) {
  NEED("cca2d");
  auto base = sc.run_json("cca2d", "--config " + kCfg + "cca2d_z7045_225_nl64.ini", "c2b");
  auto w = sc.run_json("cca2d", "--config " + kCfg + "whatif/cca2d_tg_hp1_hp3.ini", "tg_hp1_hp3");
  const double fps0 = m(base, "fps"), fps = m(w, "fps");
  const double limit = m(w, "ports.ddr.limit_gbps");
  ASSERT_GT(limit / 4, 4 * kPixels * fps0 / 1e9);  // the premise: a quarter covers DMA1's need
  EXPECT_GT(m(w, "ports.ddr.utilisation"), 0.9);
  EXPECT_LE(fps, fps0 * (1 + 1e-9));
  EXPECT_GT(fps, fps0 * 0.995);
  EXPECT_GT(m(w, "ports.hp0.avg_latency_cycles"), 2 * m(base, "ports.hp0.avg_latency_cycles"));
  EXPECT_GT(m(w, "ports.hp2.avg_latency_cycles"), 2 * m(base, "ports.hp2.avg_latency_cycles"));
  const auto eff = [&](const char* k) { return std::stod(w["config"][std::string("ddr.") + k].get<std::string>()); };
  const double t = m(w, "sim.sim_time_s"), peak = m(w, "ports.ddr.peak_gbps") * 1e9;
  const double cca_time = (m(w, "ports.hp0.read_bytes") + m(w, "ports.hp2.read_bytes")) / eff("eff_seq_read") +
                          (m(w, "ports.hp0.write_bytes") + m(w, "ports.hp2.write_bytes")) / eff("eff_seq_write");
  const double left = (m(w, "ports.ddr.utilisation") * t * peak - cca_time) /
                      (0.5 / eff("eff_rand_read") + 0.5 / eff("eff_rand_write"));
  EXPECT_NEAR(m(w, "ips.tg1.bytes") + m(w, "ips.tg3.bytes"), left, 0.03 * left);
  EXPECT_EQ(m(w, "verify_errors"), 0);
}

// The CCA on its own clock, the DMA at 100 MHz, clock converters on the two streams that cross.
// The CCA takes one pixel per cycle, the DMA's 8-bit stream gives one per DMA cycle: pixel rate
// = min(f_cca, f_dma). At 200 MHz the fps stays C6's and the CCA starves every other cycle
// (starve cycles = n x m per frame, within 1 %); at 50 MHz the period becomes n x m / 50 MHz plus
// the same PS time o = T_c6 - n x m / 100 MHz (fps within 1 % of 1 / that).
TEST(WhatIfCca1s, TheAcceleratorOnItsOwnClockRunsAtTheSlowerOfTheTwoClocks) {
  NEED("cca1s");
  auto base = sc.run_json("cca1s", "--config " + kCfg + "cca1s_z7020_100_nl256.ini", "c6");
  auto fast = sc.run_json("cca1s", "--config " + kCfg + "whatif/cca1s_cca_clock.ini", "clk200");
  auto slow = sc.run_json("cca1s", "--config " + kCfg + "whatif/cca1s_cca_clock.ini --set bd.clock.cca_clk.mhz=50",
                          "clk50");
  for (auto* j : {&fast, &slow}) EXPECT_EQ(m(*j, "model_mismatch_frames"), 0);
  const double T0 = m(base, "frame_period_us") * 1e-6, F = m(base, "frames");
  EXPECT_NEAR(m(fast, "fps"), m(base, "fps"), 0.002 * m(base, "fps"));
  EXPECT_NEAR(m(fast, "ips.cca.starve_cycles"), kPixels * F, 0.01 * kPixels * F);
  EXPECT_NEAR(m(fast, "cycles_per_pixel"), 2 * m(base, "cycles_per_pixel"), 0.01);  // in 200 MHz cycles
  const double o = T0 - kPixels / 100e6;
  ASSERT_GT(o, 0);
  const double expect = 1 / (kPixels / 50e6 + o);
  EXPECT_NEAR(m(slow, "fps"), expect, 0.01 * expect);
  EXPECT_LT(m(slow, "fps"), 0.51 * m(base, "fps"));
}

// The 2D-table CCA on its own clock, the DMAs at C2's 225 MHz, four clock converters. The
// labeling pass is bound by min(f_cca, f_dma) pixels per second: at 300 MHz the fps stays C2's
// (within 0.2 %) and Last-to-Completion takes the same (update + LUT) cycles at 300 MHz; at
// 150 MHz the period is n x m / 150 MHz plus the same PS time o = T_c2 - n x m / 225 MHz.
TEST(WhatIfCca2d, TheAcceleratorOnItsOwnClockRunsAtTheSlowerOfTheTwoClocks) {
  NEED("cca2d");
  auto base = sc.run_json("cca2d", "--config " + kCfg + "cca2d_z7045_225_nl64.ini", "c2c");
  auto fast = sc.run_json("cca2d", "--config " + kCfg + "whatif/cca2d_cca_clock.ini", "2d_clk300");
  auto slow = sc.run_json("cca2d", "--config " + kCfg + "whatif/cca2d_cca_clock.ini --set bd.clock.cca_clk.mhz=150",
                          "2d_clk150");
  for (auto* j : {&fast, &slow}) {
    EXPECT_EQ(m(*j, "verify_errors"), 0);
    EXPECT_EQ(m(*j, "box_errors"), 0);
  }
  EXPECT_NEAR(m(fast, "fps"), m(base, "fps"), 0.002 * m(base, "fps"));
  EXPECT_NEAR(m(fast, "t_lut_write_us"), (m(fast, "update_cycles") + m(fast, "lut_cycles")) / 300.0, 1e-6);
  EXPECT_LT(m(fast, "t_lut_write_us"), m(base, "t_lut_write_us"));
  const double o = m(base, "frame_period_us") * 1e-6 - kPixels / 225e6;
  ASSERT_GT(o, 0);
  const double expect = 1 / (kPixels / 150e6 + o);
  EXPECT_NEAR(m(slow, "fps"), expect, 0.01 * expect);
}

// The firmware finds the hardware through the design's parameter table: the CCA at another
// base address and interrupt line, or the DMA renamed (app.dma names it), runs the same cycles.
TEST(WhatIfCca1s, TheFirmwareFollowsTheDesignsAddressesLinesAndNames) {
  NEED("cca1s");
  const std::string small = "--config " + kCfg + "cca1s_z7020_100_nl256.ini --set cca1s.width=64 "
                            "--set cca1s.height=48 --set app.input=random --set app.frames=2 ";
  auto a = sc.run_json("cca1s", small, "fw_base");
  auto b = sc.run_json("cca1s", small + "--set bd.cca.base=0x43C40000 --set bd.cca.interrupt=9 "
                       "--set bd.dma.base=0x40000000 --set bd.dma.s2mm_introut=15", "fw_moved");
  auto c = sc.run_json("cca1s", small + "--set 'bd.instances=dma_0 cca dwc' --set app.dma=dma_0 "
                       "--set bd.dma_0.type=axi_dma --set bd.dma_0.params=dma --set bd.dma_0.base=0x40400000 "
                       "--set bd.dma_0.m_axi=hp0 --set bd.dma_0.m_axis_mm2s=dma_mm2s "
                       "--set bd.dma_0.s_axis_s2mm=dwc_m_axis", "fw_renamed");
  for (const char* k : {"frame_period_us", "ips.cca.busy_cycles", "t_irq_us", "components", "sim.sim_time_s"}) {
    EXPECT_EQ(m(a, k), m(b, k)) << k;
    EXPECT_EQ(m(a, k), m(c, k)) << k;
  }
  EXPECT_EQ(m(c, "ips.dma_0.mm2s.bytes"), 2 * 64 * 48);
  const auto r = sc.run("cca1s", small + "--set app.cca=dwc");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("app.cca"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cca_onescan"), std::string::npos) << r.out;
}
