// The ddr_bw scenario end to end: config handling (exit codes, messages), DDR bandwidth
// sharing, sweeps and VCD output, through the binary a user runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "scenario_run.h"

namespace {

using zvp::test::Result;
const std::string& kCfg = zvp::test::kConfigDir;
const zvp::test::ScenarioRunner sc("", "ddr_bw");
constexpr auto& m = zvp::test::metric;

// DDR3-1066 x32: 533.333 MHz x 2 x 4 B, sequential reads at 97 % (UG585).
const double kDdrSeqLimit = 533.333e6 * 2 * 4 * 0.97 / 1e9;

}  // namespace

TEST(Config, UnknownKeyExits2AndNamesIt) {
  Result r = sc.run("--config " + kCfg + "ddr_bw_single.ini --set ddr.clock_mhzz=400");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("ddr.clock_mhzz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("clock_mhz"), std::string::npos);
  EXPECT_EQ(r.out.find("== ddr_bw"), std::string::npos) << "nothing may be simulated";
}

TEST(Config, BadTypeExits2AndNamesKeyValueAndRange) {
  Result r = sc.run("--set ddr.clock_mhz=fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("ddr.clock_mhz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'fast'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[100, 2400]"), std::string::npos) << r.out;
}

TEST(Config, OutOfRangeExits2) {
  Result r = sc.run("--set tg.hp0.outstanding=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("tg.hp0.outstanding"), std::string::npos) << r.out;
}

TEST(Config, InconsistentValuesExit2) {
  Result r = sc.run("--set tg.hp0.burst_beats=256 --set tg.hp0.beat_bytes=32");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("tg.hp0.burst_beats"), std::string::npos) << r.out;
}

TEST(Config, MissingFileAndBadOptionExit2) {
  Result r = sc.run("--config /nonexistent/x.ini");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/x.ini"), std::string::npos);
  Result r2 = sc.run("--frobnicate");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("--frobnicate"), std::string::npos);
  Result r3 = sc.run("--set novalue");
  EXPECT_EQ(r3.code, 2);
}

TEST(Config, FileErrorNamesTheFile) {
  std::string path = sc.tmp("bad.ini");
  std::ofstream(path) << "[ddr]\nlatency_cycles = -5\n";
  Result r = sc.run("--config " + path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(path), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ddr.latency_cycles"), std::string::npos);
}

TEST(Config, OverridesWinAndAreEchoed) {
  auto j = sc.run_json("--config " + kCfg + "ddr_bw_single.ini --set tg.hp0.total_kb=512", "ovr");
  EXPECT_EQ(j["config"]["tg.hp0.total_kb"], "512");
  EXPECT_EQ(m(j, "ips.tg_hp0.bytes"), 512 * 1024);
  Result d = sc.run("--config " + kCfg + "ddr_bw_single.ini --set ddr.latency_cycles=33 --dump-config");
  EXPECT_EQ(d.code, 0);
  EXPECT_NE(d.out.find("latency_cycles = 33"), std::string::npos) << d.out;
}

// One master gets min(its demand, the limit of its path).
TEST(Ddr, OneMasterGetsItsDemandOrItsPortLimit) {
  auto j = sc.run_json("--config " + kCfg + "ddr_bw_single.ini --set tg.hp0.rate_mbps=500", "one_a");
  EXPECT_NEAR(m(j, "ips.tg_hp0.gbps"), 0.5, 0.005);
  auto k = sc.run_json("--config " + kCfg + "ddr_bw_single.ini", "one_b");
  EXPECT_NEAR(m(k, "ips.tg_hp0.gbps"), 1.2, 0.006);  // 64 bit x 150 MHz
  EXPECT_EQ(m(k, "ips.tg_hp0.stall_cycles") >= 0, true);
}

TEST(Ddr, FourSaturatingMastersShareTheLimitFairly) {
  auto j = sc.run_json("--config " + kCfg + "ddr_bw_4hp.ini", "four");
  double total = m(j, "total_gbps");
  EXPECT_NEAR(total, kDdrSeqLimit, 0.01 * kDdrSeqLimit);
  EXPECT_LE(total, kDdrSeqLimit * 1.0001);
  for (int i = 0; i < 4; ++i) {
    double g = m(j, "ips.tg_hp" + std::to_string(i) + ".gbps");
    EXPECT_NEAR(g, total / 4, 0.05 * total / 4) << "hp" << i;
    EXPECT_GT(m(j, "ips.tg_hp" + std::to_string(i) + ".stall_cycles"), 0) << "oversubscribed";
  }
  EXPECT_GT(m(j, "ports.ddr.port2_hp01.wait_cycles"), 0);
  EXPECT_GT(m(j, "ports.ddr.utilisation"), 0.99);
}

TEST(Ddr, SharedDdrPortSaturatesBeforeSeparatePorts) {
  auto a = sc.run_json("--config " + kCfg + "ddr_bw_hp0_hp1.ini", "hp01");
  auto b = sc.run_json("--config " + kCfg + "ddr_bw_hp0_hp2.ini", "hp02");
  double port_limit = 355e6 * 8 / 1e9;  // one controller port: 64 bit x DDR_2x
  EXPECT_NEAR(m(a, "total_gbps"), port_limit, 0.02 * port_limit);
  EXPECT_NEAR(m(b, "total_gbps"), 4.0, 0.04);  // both ports get their 2 GB/s
  EXPECT_LT(m(a, "total_gbps"), 0.8 * m(b, "total_gbps"));
}

TEST(Sweep, OneCsvRowPerPoint) {
  std::string csv = sc.tmp("sweep.csv");
  Result r = sc.run("--config " + kCfg + "ddr_bw_single.ini --set tg.hp0.total_kb=1024 --sweep "
                 "tg.hp0.rate_mbps=200,400 --sweep tg.hp0.outstanding=2,4 --jobs 2 --quiet --csv " + csv);
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].rfind("tg.hp0.rate_mbps,tg.hp0.outstanding,status,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("200,2,ok,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("200,4,ok,", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("400,2,ok,", 0), 0u) << lines[3];
}

// A bad value in any point is refused before any point runs (exit 2, the point named).
TEST(Sweep, ABadPointIsRefusedBeforeAnyPointRuns) {
  std::string csv = sc.tmp("sweep_bad.csv");
  std::remove(csv.c_str());
  Result r = sc.run("--config " + kCfg + "ddr_bw_single.ini --set tg.hp0.total_kb=1024 --sweep "
                    "tg.hp0.rate_mbps=200,400 --sweep tg.hp0.outstanding=2,0 --jobs 2 --quiet --csv " + csv);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("tg.hp0.outstanding=0"), std::string::npos) << r.out;
  EXPECT_FALSE(std::ifstream(csv).good());
}

TEST(Vcd, WrittenParsableAndTimingUnchanged) {
  std::string vcd = sc.tmp("trace.vcd");
  std::remove(vcd.c_str());
  std::string args = "--config " + kCfg + "ddr_bw_4hp.ini --set tg.hp0.total_kb=256 "
                     "--set tg.hp1.total_kb=256 --set tg.hp2.total_kb=256 --set tg.hp3.total_kb=256";
  auto plain = sc.run_json(args, "novcd");
  auto traced = sc.run_json(args + " --vcd " + vcd, "vcd");
  std::ifstream in(vcd);
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  EXPECT_NE(s.find("$enddefinitions"), std::string::npos);
  EXPECT_NE(s.find("busy"), std::string::npos);
  EXPECT_NE(s.find("rd_outstanding"), std::string::npos);
  // Value changes after the header: at least one timestamp line and one change.
  EXPECT_NE(s.find("\n#"), std::string::npos);
  for (int i = 0; i < 4; ++i) {
    std::string k = "ips.tg_hp" + std::to_string(i) + ".finish_us";
    EXPECT_EQ(m(plain, k), m(traced, k)) << k;
  }
  EXPECT_EQ(m(plain, "ports.ddr.busy_cycles"), m(traced, "ports.ddr.busy_cycles"));
}

// The masters of the DDR controller ahead of the kernel (tg.*.ahead, on by default) against the
// same runs with every master in its own process: seeded random designs (which ports have a
// master, patterns, read/write mixes, bursts, outstanding bursts, rate limits, port clocks,
// acceptance, path latencies, the controller's arbitration, turnaround and latency). Every
// metric of the report (latencies, busy shares, wait and stall cycles, turnarounds, bytes) and
// the time series must be the same to the last digit.
namespace {

// The report without what depends on the host: wall time, its rates, the kernel's delta count.
nlohmann::json simulated(nlohmann::json j) {
  nlohmann::json out;
  for (const char* k : {"sim.wall_s", "sim.mb_per_wall_s", "sim.sim_cycles_per_wall_s", "sim.events"})
    j["metrics"].erase(k);
  out["metrics"] = j["metrics"];
  out["time_series"] = j["time_series"];
  return out;
}

}  // namespace

TEST(Ahead, EqualsEveryMasterInItsOwnProcessOnRandomTraffic) {
  const char* ports[] = {"hp0", "hp1", "hp2", "hp3", "acp"};
  std::mt19937 g(2024);
  auto pick = [&g](std::initializer_list<const char*> v) { return std::string(v.begin()[g() % v.size()]); };
  int compared = 0;
  for (int run = 0; run < 16; ++run) {
    std::string args, off;
    unsigned masters = 0;
    for (unsigned i = 0; i < 5; ++i) {
      // Runs 0 and 1 have the four HP masters (0: saturating); the others draw their ports.
      const bool on = run <= 1 ? i < 4 : g() % 3 != 0;
      const std::string tg = std::string(" --set tg.") + ports[i] + ".";
      const std::string pt = std::string(" --set ") + ports[i] + ".";
      args += tg + "enable=" + (on ? "true" : "false");
      off += tg + "ahead=false";
      if (!on) continue;
      ++masters;
      args += tg + "total_kb=" + std::to_string(run == 0 ? 1024 : 32 + g() % 160);
      args += pt + "clock_mhz=" + (run <= 1 ? "250" : pick({"100", "150", "200", "250"}));
      if (run == 0) continue;
      args += tg + "pattern=" + pick({"sequential", "random"});
      args += tg + "read_fraction=" + pick({"1", "0", "0.5", "0.7"});
      args += tg + "burst_beats=" + pick({"16", "8", "4", "1"});
      args += tg + "outstanding=" + std::to_string(1 + g() % 12);
      // Run 1: equal rates on every port (their issues meet at one instant on shared ports).
      args += tg + "rate_mbps=" + (run == 1 ? std::string("700") : pick({"0", "0", "300", "700", "1500"}));
      args += tg + "seed=" + std::to_string(g() % 1000);
      args += pt + "rd_accept=" + std::to_string(2 + g() % 7);
      args += pt + "wr_accept=" + std::to_string(2 + g() % 7);
      args += pt + "latency_cycles=" + pick({"8", "8", "1", "3", "0"});
      args += pt + "resp_latency_cycles=" + pick({"4", "0", "2"});
    }
    if (masters == 0) continue;
    if (run > 0) {
      args += " --set ddr.arbitration=" + pick({"round_robin", "round_robin", "priority"});
      args += " --set ddr.priority_port2=" + pick({"0", "3"});
      args += " --set ddr.turnaround_cycles=" + pick({"2", "0", "7"});
      args += " --set ddr.latency_cycles=" + pick({"40", "40", "10"});
    }
    auto ahead = sc.run_json(args, "ahead_on");
    auto plain = sc.run_json(args + off, "ahead_off");
    ASSERT_FALSE(ahead.is_null() || plain.is_null()) << args;
    EXPECT_EQ(simulated(ahead), simulated(plain)) << "run " << run << ":" << args;
    if (run == 0)  // the saturating masters: the kernel sees a handful of their events
      EXPECT_LT(m(ahead, "sim.events"), m(plain, "sim.events") / 100) << args;
    ++compared;
  }
  EXPECT_GE(compared, 14);
}
