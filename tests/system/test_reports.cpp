// What a run reports beyond its numbers: the JSON says what each metric counts; a run logged to
// a file still shows its progress; a sweep with --vcd gives each point its own waveform.
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <string>

#include "scenario_run.h"

using namespace zvp::test;

namespace {

const ScenarioRunner sc("reports_", "dma_loopback");
const std::string kSmall = "--set loopback.bytes=65536 --set loopback.transfers=2";

bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

TEST(Reports, EveryMetricOfTheJsonHasItsDescription) {
  const auto j = sc.run_json(kSmall, "desc");
  ASSERT_TRUE(j.contains("descriptions"));
  for (const auto& kv : j["metrics"].items()) {
    ASSERT_TRUE(j["descriptions"].contains(kv.key())) << kv.key();
    EXPECT_FALSE(j["descriptions"][kv.key()].get<std::string>().empty()) << kv.key();
  }
  EXPECT_NE(j["descriptions"]["gbps"].get<std::string>().find("S2MM"), std::string::npos);
}

TEST(Reports, ARunLoggedToAFileShowsItsProgress) {
  const std::string log = sc.tmp("progress.log");
  const Result r =
      run_command("(" + ScenarioRunner::path("dma_loopback") + " " + kSmall + " 2> " + log + " >/dev/null)");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("ms] transfer 1/2\n"), std::string::npos) << ss.str();
  EXPECT_EQ(ss.str().find('\r'), std::string::npos) << "terminal control characters in a log";
}

TEST(Reports, ASweepWithVcdWritesOneWaveformPerPoint) {
  const std::string base = sc.tmp("sweep");
  for (int k = 0; k < 2; ++k) std::remove((base + "_p" + std::to_string(k) + ".vcd").c_str());
  std::remove((base + ".vcd").c_str());
  const Result r = sc.run(kSmall + " --quiet --sweep loopback.fifo_depth=16,64 --jobs 1 --vcd " + base +
                          ".vcd --csv " + sc.tmp("sweep.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(exists(base + "_p0.vcd"));
  EXPECT_TRUE(exists(base + "_p1.vcd"));
  EXPECT_FALSE(exists(base + ".vcd"));
}

}  // namespace
