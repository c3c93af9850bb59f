// --timeline FILE: a Chrome trace-event JSON of the run (Perfetto, chrome://tracing): every
// burst through a PS slave port with its address and length, the firmware's MMIO, waits,
// handlers and named phases; bounded by --trace-window / --trace-filter; the simulated numbers
// are the same with and without it.
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "scenario_run.h"

using namespace zvp::test;

namespace {

const ScenarioRunner sc("timeline_", "dma_loopback");
const std::string kSmall = "--set loopback.bytes=65536 --set loopback.transfers=2";

nlohmann::json load(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  if (in) in >> j;
  return j;
}
// Track names by (pid, tid).
std::map<std::pair<int, int>, std::string> tracks(const nlohmann::json& t) {
  std::map<std::pair<int, int>, std::string> m;
  for (const auto& e : t["traceEvents"])
    if (e["ph"] == "M" && e["name"] == "thread_name") m[{e["pid"], e["tid"]}] = e["args"]["name"];
  return m;
}

TEST(Timeline, EveryBurstOfThePortIsASliceAndTheRunIsTheSame) {
  const std::string file = sc.tmp("all.json");
  const auto with = sc.run_json(kSmall + " --timeline " + file, "with");
  const auto without = sc.run_json(kSmall, "without");
  for (const auto& kv : without["metrics"].items())
    if (kv.key().rfind("sim.", 0) != 0) EXPECT_EQ(kv.value(), with["metrics"][kv.key()]) << kv.key();
  const auto t = load(file);
  ASSERT_TRUE(t.contains("traceEvents"));
  const auto names = tracks(t);
  size_t reads = 0, writes = 0, phases = 0, waits = 0;
  std::set<std::string> seen;
  for (const auto& e : t["traceEvents"]) {
    if (e["ph"] == "M") continue;
    const std::string track = names.at({e["pid"], e["tid"]});
    seen.insert(track);
    if (e["ph"] == "b" && e["name"] == "read burst") {
      ++reads;
      EXPECT_EQ(e["args"]["bytes"], 128);  // 16 beats x 8 bytes
      EXPECT_EQ(e["args"]["addr"].get<std::string>().substr(0, 4), "0x10");
    }
    if (e["ph"] == "b" && e["name"] == "write burst") ++writes;
    if (e["ph"] == "X" && track == "firmware phases") ++phases;
    if (e["ph"] == "X" && e["name"].get<std::string>().find("wait interrupt") == 0) ++waits;
  }
  EXPECT_EQ(reads, static_cast<size_t>(metric(with, "ports.hp0.read_bursts")));
  EXPECT_EQ(writes, static_cast<size_t>(metric(with, "ports.hp0.write_bursts")));
  EXPECT_EQ(phases, 2u);  // "transfer 1", "transfer 2"
  EXPECT_EQ(waits, 2u);
  EXPECT_TRUE(seen.count("ps.s_axi_hp_0 reads") && seen.count("MMIO (M_AXI_GP0)")) << seen.size();
}

TEST(Timeline, WindowAndFilterBoundTheTrace) {
  const std::string file = sc.tmp("window.json");
  const Result r = sc.run(kSmall + " --quiet --timeline " + file + " --trace-window 0.02:0.04 --trace-filter writes");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto t = load(file);
  const auto names = tracks(t);
  size_t n = 0;
  for (const auto& e : t["traceEvents"]) {
    if (e["ph"] == "M") continue;
    EXPECT_NE(names.at({e["pid"], e["tid"]}).find("writes"), std::string::npos);
    if (e["ph"] == "b") {
      ++n;
      EXPECT_LE(e["ts"].get<double>(), 40.0);  // µs
    }
    if (e["ph"] == "e") EXPECT_GE(e["ts"].get<double>(), 20.0);
  }
  EXPECT_GT(n, 10u);
  EXPECT_LT(n, 512u);  // of the 1024 write bursts
}

TEST(Timeline, BadTraceOptionsAreRefused) {
  Result r = sc.run(kSmall + " --timeline " + sc.tmp("x.json") + " --trace-window 5:2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--trace-window '5:2'"), std::string::npos) << r.out;
  r = sc.run(kSmall + " --trace-filter hp0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("only with --timeline"), std::string::npos) << r.out;
  r = sc.run(kSmall + " --timeline /proc/x.json");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/proc/x.json"), std::string::npos) << r.out;
}

}  // namespace
