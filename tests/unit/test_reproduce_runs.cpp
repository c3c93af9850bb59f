// reproduce's start order: the runs of the last reproduce's times file longest first, runs
// without a time before them in their given order; a malformed times file is read as far as
// its lines are well formed.
#include "scenarios/common/reproduce_runs.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using ScenarioRun = zvp::reproduce::Run;

namespace {
ScenarioRun run(const std::string& binary, const std::string& config) {
  ScenarioRun r;
  r.binary = binary;
  r.config = config;
  return r;
}
}  // namespace

TEST(ReproduceRuns, KnownRunsStartLongestFirstAfterTheUnknownOnes) {
  const std::vector<ScenarioRun> runs = {run("a", "1.ini"), run("b", "2.ini"), run("c", "3.ini"),
                                 run("d", "4.ini"), run("e", "5.ini")};
  const std::vector<std::string> sets;
  std::map<std::string, double> t;
  t[zvp::reproduce::run_key(runs[0], sets)] = 1.0;
  t[zvp::reproduce::run_key(runs[1], sets)] = 9.0;
  t[zvp::reproduce::run_key(runs[3], sets)] = 4.0;
  // c and e have no time: they start first, in their order; then b (9 s), d (4 s), a (1 s).
  EXPECT_EQ(zvp::reproduce::start_order(runs, sets, t), (std::vector<size_t>{2, 4, 1, 3, 0}));
  // Without times the given order holds.
  EXPECT_EQ(zvp::reproduce::start_order(runs, sets, {}), (std::vector<size_t>{0, 1, 2, 3, 4}));
}

TEST(ReproduceRuns, TheKeyHoldsTheGlobalSettingsARunTakes) {
  ScenarioRun r = run("iim", "iim.ini");
  r.args = "--set cpu.mode=iss";
  const std::vector<std::string> sets = {"ddr.model=device"};
  const std::string with = zvp::reproduce::run_key(r, sets);
  EXPECT_NE(with, zvp::reproduce::run_key(r, {}));
  r.sets = false;  // a binary that does not know the key runs without the settings
  EXPECT_EQ(zvp::reproduce::run_key(r, sets), zvp::reproduce::run_key(r, {}));
  EXPECT_NE(with.find("iim.ini"), std::string::npos);
  EXPECT_NE(with.find("cpu.mode=iss"), std::string::npos);
}

TEST(ReproduceRuns, MalformedLinesOfTheTimesFileAreSkipped) {
  const std::string path = ::testing::TempDir() + "reproduce_times_test.tsv";
  {
    std::ofstream f(path);
    f << "2.50\tstereo|a.ini|\n"
      << "not a number\tiim|b.ini|\n"
      << "-1\tcca1s|c.ini|\n"
      << "no tab at all\n"
      << "3.5x\tcca2d|d.ini|\n"
      << "0.75\tiim|e.ini| --set cpu.mode=iss\n";
  }
  const auto t = zvp::reproduce::read_times(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.at("stereo|a.ini|"), 2.5);
  EXPECT_DOUBLE_EQ(t.at("iim|e.ini| --set cpu.mode=iss"), 0.75);
  EXPECT_TRUE(zvp::reproduce::read_times(path + ".absent").empty());
  std::remove(path.c_str());
}
