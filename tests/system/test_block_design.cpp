// Systems as block designs: the hardware of a scenario comes from its design
// (scenarios/designs/*.ini under the config's own [bd...] keys). A description that cannot be
// elaborated is refused before anything is simulated (exit 2, one message naming the instance
// and key); the firmware finds the hardware wherever the design puts it (the parameter table);
// architecture what-ifs run from config alone.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_run.h"

using namespace zvp::test;

namespace {

const ScenarioRunner sc("block_design_", "dma_loopback");
const std::string kSmall = "--set loopback.bytes=65536 --set loopback.transfers=2";
// dma_loopback's design plus an AXI Timer.
const std::string kWithTimer =
    kSmall + " --set 'bd.instances=dma0 timer0' --set bd.timer0.type=axi_timer";

size_t lines(const std::string& s) {
  size_t n = 0;
  for (char ch : s) n += ch == '\n';
  return n;
}
void expect_refused(const Result& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(lines(r.out), 1u) << r.out;
  for (const auto& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << p << " in: " << r.out;
}

TEST(BlockDesign, AnUnknownIpTypeIsRefusedListingTheTypes) {
  expect_refused(sc.run(kSmall + " --set bd.dma0.type=axi_dmx"),
                 {"bd.dma0.type", "'axi_dmx'", "axi_dma", "axi_timer", "traffic_gen"});
}

TEST(BlockDesign, APortTheDeviceLacksIsRefused) {
  expect_refused(sc.run(kSmall + " --set bd.dma0.m_axi=hp4"), {"bd.dma0.m_axi", "'hp4'", "hp3", "acp"});
  expect_refused(sc.run(kSmall + " --set bd.dma0.m_axi_s2mm=hpc0"), {"bd.dma0.m_axi_s2mm", "'hpc0'"});
}

TEST(BlockDesign, OverlappingAddressWindowsAreRefusedNamingBoth) {
  expect_refused(sc.run(kWithTimer + " --set bd.timer0.base=0x40400000"),
                 {"bd.timer0.base", "overlaps", "dma0"});
  expect_refused(sc.run(kWithTimer + " --set bd.timer0.base=0x30000000"), {"bd.timer0.base", "0x40000000"});
  expect_refused(sc.run(kWithTimer + " --set bd.timer0.base=0x42800100"),
                 {"bd.timer0.base", "multiple of its window"});
  expect_refused(sc.run(kWithTimer), {"bd.timer0.base", "missing"});
}

TEST(BlockDesign, AnIrqLineDrivenTwiceIsRefused) {
  expect_refused(sc.run(kWithTimer + " --set bd.timer0.base=0x42800000 --set bd.timer0.interrupt=1"),
                 {"bd.timer0.interrupt", "IRQ_F2P[1]", "dma0.s2mm_introut"});
  expect_refused(sc.run(kSmall + " --set bd.dma0.s2mm_introut=16"), {"bd.dma0.s2mm_introut", "[-1, 15]"});
}

TEST(BlockDesign, StreamsWithAnOpenEndOrTwoWidthsAreRefused) {
  expect_refused(sc.run(kSmall + " --set bd.dma0.s_axis_s2mm="), {"bd.dma0.s_axis_s2mm", "left unconnected"});
  expect_refused(sc.run(kSmall + " --set bd.dma0.s_axis_s2mm=other"), {"bd.dma0.s_axis_s2mm", "'other'", "loop"});
  expect_refused(sc.run(kSmall + " --set 'bd.streams=loop spare'"), {"stream 'spare' has no producer"});
  expect_refused(sc.run(kSmall + " --set dma.mm2s_stream_bits=32"),
                 {"bd.dma0.s_axis_s2mm", "32 bits wide", "64 bits", "width"});
}

TEST(BlockDesign, MissingOrMalformedDesignPartsAreRefused) {
  expect_refused(sc.run(kSmall + " --set bd.instances="), {"bd.instances", "at least one"});
  expect_refused(sc.run(kSmall + " --set 'bd.instances=dma0 dma0'"), {"bd.instances", "twice"});
  expect_refused(sc.run(kSmall + " --set 'bd.instances=dma0 dma1'"), {"bd.dma1.type", "missing"});
  expect_refused(sc.run(kSmall + " --set bd.dma0.clock=fclk9"), {"bd.dma0.clock", "'fclk9'", "pl"});
  expect_refused(sc.run(kSmall + " --set bd.file=/nonexistent.ini"), {"bd.file", "/nonexistent.ini"});
  // Two clocks on one port need an AXI clock converter.
  expect_refused(sc.run(kSmall + " --set 'bd.clocks=pl pl2' --set bd.clock.pl2.mhz=100 "
                                 "--set 'bd.instances=dma0 tg' --set bd.tg.type=traffic_gen "
                                 "--set bd.tg.clock=pl2 --set bd.tg.m_axi=hp0"),
                 {"bd.tg.m_axi", "S_AXI_HP0", "'pl'", "'pl2'"});
  // The port clock is its masters' clock.
  expect_refused(sc.run(kSmall + " --set bd.clock.pl.mhz=100 --set hp0.clock_mhz=150"),
                 {"hp0.clock_mhz", "bd.clock.pl"});
}

TEST(BlockDesign, FirmwareFindsTheDmaWhereverTheDesignPutsIt) {
  const auto a = sc.run_json(kSmall, "default");
  const std::string hdr = sc.tmp("xparameters.h");
  const auto b = sc.run_json(kSmall + " --set bd.dma0.base=0x40A00000 --set bd.dma0.mm2s_introut=9 "
                             "--set bd.dma0.s2mm_introut=12 --set bd.xparameters_file=" + hdr,
                             "moved");
  EXPECT_EQ(metric(b, "verify_errors"), 0);
  EXPECT_EQ(metric(b, "transfers_done"), 2);
  // Same hardware, same timing: only the addresses moved.
  EXPECT_EQ(metric(a, "latency_us_mean"), metric(b, "latency_us_mean"));
  std::ifstream in(hdr);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("#define XPAR_DMA0_BASEADDR 0x40A00000"), std::string::npos) << ss.str();
  // IRQ_F2P[12] is GIC id 88, [9] 85.
  EXPECT_NE(ss.str().find("#define XPAR_FABRIC_DMA0_S2MM_INTROUT_INTR 88"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("#define XPAR_FABRIC_DMA0_MM2S_INTROUT_INTR 85"), std::string::npos) << ss.str();
}

TEST(BlockDesign, TheDumpedDesignGivesTheSameRun) {
  const std::string dump = sc.tmp("dump.ini");
  const Result d = sc.run(kSmall + " --set bd.dma0.m_axi=hp2 --dump-config > " + dump);
  ASSERT_EQ(d.code, 0) << d.out;
  std::ifstream in(dump);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("[bd.dma0]"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("m_axi = hp2"), std::string::npos);
  EXPECT_NE(ss.str().find("[bd.stream.loop]"), std::string::npos);
  const auto a = sc.run_json(kSmall + " --set bd.dma0.m_axi=hp2", "direct");
  const auto b = sc.run_json("--config " + dump + " --set bd.file=", "fed_back");
  ASSERT_TRUE(a.contains("metrics") && b.contains("metrics"));
  for (const auto& kv : a["metrics"].items()) {
    if (kv.key().rfind("sim.", 0) == 0) continue;  // wall-clock figures
    EXPECT_EQ(kv.value(), b["metrics"][kv.key()]) << kv.key();
  }
  EXPECT_GT(metric(a, "ports.hp2.read_bytes"), 0);
  EXPECT_EQ(metric(a, "ports.hp0.read_bytes"), 0);
}

// What-if: a second master on the DMA's port. Two AXI masters share S_AXI_HP0's 64 bits at
// 150 MHz: the loopback's two directions already use 1.2 GB/s each of the port's read and write
// channels, so a read-only traffic generator on the same port takes read bandwidth from MM2S
// and the copy slows down; on its own port (HP2, through the other DDR port) it costs less.
TEST(BlockDesign, WhatIfATrafficGeneratorSharesTheDmaPort) {
  const std::string tg = kSmall + " --set 'bd.instances=dma0 tg' --set bd.tg.type=traffic_gen "
                                  "--set tg.enable=true --set tg.total_kb=256 --set tg.base=0x08000000 ";
  const auto alone = sc.run_json(kSmall, "alone");
  const auto shared = sc.run_json(tg + "--set bd.tg.m_axi=hp0", "shared");
  const auto other = sc.run_json(tg + "--set bd.tg.m_axi=hp2", "other");
  EXPECT_EQ(metric(shared, "verify_errors"), 0);
  EXPECT_GT(metric(shared, "ports.hp0.read_bytes"), metric(alone, "ports.hp0.read_bytes"));
  EXPECT_GT(metric(other, "ports.hp2.read_bytes"), 0);
  const double t0 = metric(alone, "latency_us_mean"), t1 = metric(shared, "latency_us_mean"),
               t2 = metric(other, "latency_us_mean");
  // Sharing the read channel: the copy's first transfer waits for the generator's bursts.
  EXPECT_GT(t1, t0 * 1.05) << t0 << " " << t1;
  EXPECT_LT(t2, t1) << t2 << " " << t1;
}

}  // namespace
