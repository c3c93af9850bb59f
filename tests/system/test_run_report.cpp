// The report explains itself: every metric of every scenario has a unit and a description
// (--list-metrics prints them), bandwidth units follow one naming rule, the time series add up
// to the totals, the bottleneck summary names the resource the counters show, and --plot draws
// PNGs.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_run.h"

using namespace zvp::test;

namespace {

const ScenarioRunner sc("run_report_");
const std::string& kCfg = kConfigDir;
const std::string kIim = "--config " + kCfg + "iim_z7020_65.ini";
const std::string kLoop = "--set loopback.bytes=65536 --set loopback.transfers=2";

bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && st.st_size > 0;
}

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

struct Run {
  const char* bin;
  std::string args;
};

// A short run of every scenario binary.
std::vector<Run> every_scenario() {
  const std::string dse = sc.tmp("dse");
  return {
      {"ddr_bw", "--config " + kCfg + "ddr_bw_4hp.ini --set tg.hp0.total_kb=256 --set tg.hp1.total_kb=256 "
                 "--set tg.hp2.total_kb=256 --set tg.hp3.total_kb=256"},
      {"dma_loopback", kLoop},
      {"vdma_frames", "--config " + kCfg + "vdma_frames.ini --set frames.width=64 --set frames.height=48 "
                      "--set frames.stride=256 --set camera.h_blank=16 --set camera.v_blank=4 "
                      "--set camera.pclk_mhz=3 --set video_out.pclk_mhz=6 --set video_out.h_fp=4 "
                      "--set video_out.h_sync=8 --set video_out.h_bp=4 --set video_out.v_fp=2 "
                      "--set video_out.v_sync=1 --set video_out.v_bp=2 --set frames.count=3"},
      {"stereo", "--set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity "
                 "--set stereo.frames=3"},
      {"stereo", "--set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity "
                 "--set stereo.frames=3 --set stereo.variant=hw --set accel.pl=8"},
      {"stereo_accuracy", "--set accuracy.sets=tsukuba"},
      {"iim", kIim + " --set iim.width=64 --set iim.height=48"},
      {"iim", "--config " + kCfg + "iim_sw.ini --set iim.width=64 --set iim.height=48"},
      {"cca2d", "--config " + kCfg + "cca2d_z7045_225_nl64.ini --set cca2d.width=64 --set cca2d.height=48 "
                "--set cca2d.num_labels=32 --set app.input=chain --set app.frames=1"},
      {"cca1s", "--config " + kCfg + "cca1s_z7020_100_nl256.ini --set cca1s.width=64 --set cca1s.height=48 "
                "--set app.input=random --set app.density=0.1 --set app.frames=1"},
      {"cnn_vgg16", "--config " + kCfg + "cnn_vgg16_z7020_tm8_tn2.ini --set net.network=custom "
                    "--set net.layers=16x16x16-8p,8x8x8-16 --set net.fc=none"},
      {"cnn_reconf", "--config " + kCfg + "cnn_reconf_vgg16_zu9eg.ini --set net.network=custom "
                     "--set net.layers=16x16x8-8k3"},
      {"cnn_reconf_dse", "--config " + kCfg + "cnn_reconf_dse.ini --set dse.h=16 --set dse.w=16 --set dse.m=64 "
                         "--set dse.n=64 --set dse.csv_file=" + dse + ".csv --set dse.png_file=" + dse + ".png"},
  };
}

TEST(RunReport, EveryMetricOfEveryScenarioHasAUnitAndADescription) {
  int k = 0;
  for (const auto& r : every_scenario()) {
    SCOPED_TRACE(std::string(r.bin) + " " + r.args);
    if (!ScenarioRunner::built(r.bin)) continue;
    const auto j = sc.run_json(r.bin, r.args, "all" + std::to_string(k++));
    ASSERT_TRUE(j.contains("metrics"));
    ASSERT_GT(j["metrics"].size(), 5u);
    for (const auto& kv : j["metrics"].items()) {
      const std::string& n = kv.key();
      ASSERT_TRUE(j["units"].contains(n)) << n;
      ASSERT_TRUE(j["descriptions"].contains(n)) << n;
      const std::string unit = j["units"][n].get<std::string>();
      EXPECT_FALSE(unit.empty()) << n;
      EXPECT_FALSE(j["descriptions"][n].get<std::string>().empty()) << n;
      // One naming rule for bandwidth: *_gbps in GB/s (bytes), *_gbit_s in Gb/s (bits).
      EXPECT_EQ(unit == "Gb/s", ends_with(n, "_gbit_s")) << n << " [" << unit << "]";
      EXPECT_EQ(unit == "GB/s", ends_with(n, "gbps")) << n << " [" << unit << "]";
    }
    ASSERT_TRUE(j.contains("bottleneck")) << r.bin;
    EXPECT_TRUE(j["bottleneck"].contains("kind")) << r.bin;
  }
}

TEST(RunReport, ListMetricsPrintsEachMetricWithItsUnitAndDescription) {
  const Result r = sc.run("dma_loopback", kLoop + " --quiet --list-metrics");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream in(r.out);
  bool found = false;
  int lines = 0;
  for (std::string line; std::getline(in, line);) {
    ++lines;
    std::istringstream ls(line);
    std::string name, unit;
    ls >> name >> unit;
    EXPECT_FALSE(unit.empty()) << line;
    if (name == "ports.hp0.read_bytes") {
      found = unit == "B" && line.find("bytes read by PL masters") != std::string::npos;
    }
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_GT(lines, 20);
  EXPECT_EQ(r.out.find("== dma_loopback"), std::string::npos) << "the values table is not printed";
}

// The intervals of every series add up to the run's totals, and the rates to the averages.
TEST(RunReport, TimeSeriesSumToTheTotals) {
  const auto j = sc.run_json("iim", kIim, "series");
  ASSERT_TRUE(j.contains("time_series"));
  const auto& ts = j["time_series"];
  const auto& t = ts["t_end_us"];
  ASSERT_GT(t.size(), 10u);
  EXPECT_LE(t.size(), 500u);
  const double end_us = metric(j, "sim.sim_time_s") * 1e6;
  EXPECT_NEAR(t.back().get<double>(), end_us, 1e-6 * end_us);
  int checked = 0;
  for (const auto& s : ts["series"].items()) {
    const std::string& n = s.key();
    double sum = 0, weighted = 0, prev = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      sum += s.value()["per_interval"][i].get<double>();
      const double dt = t[i].get<double>() - prev;
      prev = t[i].get<double>();
      const double rate = s.value().contains("gbps") ? s.value()["gbps"][i].get<double>() * 1e3  // B/us
                                                     : s.value()["utilisation"][i].get<double>();
      weighted += rate * dt;
    }
    EXPECT_NEAR(sum, metric(j, n), 1e-9 * std::max(1.0, metric(j, n))) << n;
    EXPECT_NEAR(weighted, sum, 1e-6 * std::max(1.0, sum)) << n;
    if (n == "ports.ddr.busy_time_us") {
      EXPECT_NEAR(sum / end_us, metric(j, "ports.ddr.utilisation"), 1e-9) << n;
    }
    ++checked;
  }
  EXPECT_TRUE(ts["series"].contains("ports.hp3.write_bytes"));
  EXPECT_TRUE(ts["series"].contains("ports.ddr.busy_time_us"));
  EXPECT_GE(checked, 9);  // 4 HP ports x 2 directions, 2 DDR ports x 2, the DRAM
  // Latency percentiles are ordered.
  for (const char* p : {"hp0", "hp3"}) {
    const std::string q = std::string("ports.") + p + ".latency_";
    EXPECT_LE(metric(j, q + "min_cycles"), metric(j, q + "p50_cycles"));
    EXPECT_LE(metric(j, q + "p50_cycles"), metric(j, q + "p99_cycles"));
    EXPECT_LE(metric(j, q + "p99_cycles"), metric(j, q + "max_cycles"));
    EXPECT_GT(metric(j, q + "min_cycles"), 0);
  }
}

// Every stream FIFO whose occupancy moved has a series of its highest occupancy per interval,
// within [0, depth], whose largest value is the stream's max_occupancy.
TEST(RunReport, FifoOccupancySeriesStayWithinTheDepth) {
  const auto j = sc.run_json("iim", kIim, "fifo");
  const auto& ts = j["time_series"];
  ASSERT_TRUE(ts.contains("fifo_occupancy")) << ts.dump().substr(0, 400);
  const auto& f = ts["fifo_occupancy"];
  ASSERT_GE(f.size(), 4u) << f.dump().substr(0, 400);
  int compared = 0;
  for (const auto& s : f.items()) {
    const std::string& n = s.key();
    SCOPED_TRACE(n);
    ASSERT_TRUE(n.rfind("streams.", 0) == 0 && ends_with(n, ".occupancy"));
    const double depth = s.value()["depth"].get<double>();
    ASSERT_GE(depth, 1);
    const auto& v = s.value()["max_per_interval"];
    ASSERT_EQ(v.size(), ts["t_end_us"].size());
    double top = 0;
    for (const auto& x : v) {
      EXPECT_GE(x.get<double>(), 0);
      EXPECT_LE(x.get<double>(), depth);
      top = std::max(top, x.get<double>());
    }
    EXPECT_GT(top, 0);
    const std::string m = n.substr(0, n.size() - std::string("occupancy").size()) + "max_occupancy";
    if (j["metrics"].contains(m)) {
      EXPECT_EQ(top, metric(j, m));
      ++compared;
    }
  }
  EXPECT_GE(compared, 1);
  // Streams through clock converters too (the camera and display clocks of vdma_frames).
  const auto v = sc.run_json("vdma_frames", every_scenario()[2].args, "fifo_cdc");
  int cdc = 0;
  for (const auto& s : v["time_series"]["fifo_occupancy"].items()) {
    for (const auto& x : s.value()["max_per_interval"]) {
      EXPECT_GE(x.get<double>(), 0) << s.key();
      EXPECT_LE(x.get<double>(), s.value()["depth"].get<double>()) << s.key();
    }
    ++cdc;
  }
  EXPECT_GE(cdc, 2);
}

TEST(RunReport, ASmallerSampleIntervalGivesMoreSamplesAndTheSameNumbers) {
  const auto a = sc.run_json("dma_loopback", kLoop, "s_a");
  const auto b = sc.run_json("dma_loopback", kLoop + " --set report.sample_us=0.2", "s_b");
  EXPECT_GT(b["time_series"]["t_end_us"].size(), a["time_series"]["t_end_us"].size());
  EXPECT_EQ(metric(a, "sim.sim_time_s"), metric(b, "sim.sim_time_s"));
  EXPECT_EQ(metric(a, "ports.hp0.read_bytes"), metric(b, "ports.hp0.read_bytes"));
}

// The bottleneck follows the counters: the default integral-image system is bounded by the
// accelerator; a saturating video master on HP3 moves it to HP3's write channel.
TEST(RunReport, TheBottleneckMovesWithAWhatIf) {
  const auto base = sc.run_json("iim", kIim, "bn_base");
  ASSERT_TRUE(base.contains("bottleneck"));
  EXPECT_EQ(base["bottleneck"]["kind"], "IP compute") << base["bottleneck"].dump(1);
  EXPECT_EQ(base["bottleneck"]["resource"], "ips.iim0") << base["bottleneck"].dump(1);
  const auto w = sc.run_json("iim", kIim + " --config " + kCfg + "whatif/iim_video_master_hp3.ini", "bn_hp3");
  ASSERT_TRUE(w.contains("bottleneck"));
  EXPECT_EQ(w["bottleneck"]["kind"], "HP port") << w["bottleneck"].dump(1);
  EXPECT_EQ(w["bottleneck"]["resource"], "ports.hp3 write channel") << w["bottleneck"].dump(1);
  EXPECT_GT(w["bottleneck"]["busy_share"].get<double>(), 0.9);
  EXPECT_GT(w["bottleneck"]["stall_cycles_by_cause"]["PS port acceptance / FIFO full"]["cycles"].get<double>(),
            base["bottleneck"]["stall_cycles_by_cause"]["PS port acceptance / FIFO full"]["cycles"].get<double>());
  // The summary is printed at the end of the run too.
  const Result r = sc.run("iim", kIim + " --quiet");
  EXPECT_NE(r.out.find("bottleneck: IP compute ips.iim0"), std::string::npos) << r.out;
}

// A DRAM clocked at 100 MHz instead of 533 MHz bounds the same integral-image system: the
// summary names the DDR, and DDR arbitration is the largest wait.
TEST(RunReport, AThrottledDdrIsTheBottleneck) {
  const auto j = sc.run_json("iim", kIim + " --set ddr.clock_mhz=100", "bn_ddr");
  const auto& b = j["bottleneck"];
  EXPECT_EQ(b["kind"], "DDR") << b.dump(1);
  EXPECT_EQ(b["resource"], "ports.ddr") << b.dump(1);
  EXPECT_EQ(b["busy_share"].get<double>(), metric(j, "ports.ddr.utilisation"));
  EXPECT_GT(b["busy_share"].get<double>(), 0.9);
  EXPECT_LT(metric(j, "ips.iim0.busy_share"), 0.5);
  const auto& c = b["stall_cycles_by_cause"];
  EXPECT_GT(c["DDR arbitration wait"]["cycles"].get<double>(), 0);
  EXPECT_GT(b["evidence"]["ports.ddr.port2_hp01.wait_cycles"].get<double>(), 0) << b.dump(1);
}

// ---- the DRAM's clocks (ddr.model = device) ---------------------------------------------

namespace {
// One of UG585's patterns (ddr_bw_eff_<name>.ini): four HP masters saturating the DRAM, 1 MB
// each, sampled every 20 us.
nlohmann::json ug585_pattern(const std::string& name) {
  std::string args = "--config " + kCfg + "ddr_bw_eff_" + name + ".ini --set report.sample_us=20";
  for (int i = 0; i < 4; ++i) args += " --set tg.hp" + std::to_string(i) + ".total_kb=1024";
  return sc.run_json("ddr_bw", args, "dram_" + name);
}
double share(const nlohmann::json& j, const std::string& cause) {
  return metric(j, "ports.ddr.cycles." + cause) / metric(j, "ports.ddr.cycles.elapsed");
}
}  // namespace

// The causes add up to the elapsed DRAM clocks; each cause's intervals add up to its total and
// the shares of an interval to one; the stores' series stay within their depth, their highest
// value is the store's highest occupancy and their time-weighted mean the store's mean (the
// areas are read when a burst is handled, a little after each interval's end: 1 %).
TEST(RunReport, DramCycleAndStoreSeriesSumToTheTotals) {
  const auto j = ug585_pattern("rand_mix");
  const char* causes[] = {"data", "row", "turnaround", "refresh", "no_request", "store_full", "other"};
  double sum = 0;
  for (const char* c : causes) sum += metric(j, std::string("ports.ddr.cycles.") + c);
  EXPECT_EQ(sum, metric(j, "ports.ddr.cycles.elapsed"));
  EXPECT_EQ(metric(j, "ports.ddr.cycles.data"), metric(j, "ports.ddr.data_cycles"));
  const auto& ts = j["time_series"];
  const size_t n = ts["t_end_us"].size();
  ASSERT_GT(n, 10u);
  std::vector<double> shares(n, 0.0);
  int seen = 0;
  for (const char* c : causes) {
    const std::string name = std::string("ports.ddr.cycles.") + c;
    if (!ts["series"].contains(name)) {
      EXPECT_EQ(metric(j, name), 0) << name;
      continue;
    }
    const auto& s = ts["series"][name];
    double total = 0;
    for (size_t i = 0; i < n; ++i) {
      total += s["per_interval"][i].get<double>();
      shares[i] += s["share"][i].get<double>();
    }
    EXPECT_NEAR(total, metric(j, name), 1e-9 * metric(j, name)) << name;
    ++seen;
  }
  EXPECT_GE(seen, 4);  // data, row, turnaround, refresh
  for (size_t i = 0; i < n; ++i) EXPECT_NEAR(shares[i], 1.0, 1e-9) << i;
  ASSERT_TRUE(ts.contains("store_occupancy"));
  for (const char* st : {"lpr", "wr"}) {
    const std::string name = std::string("ports.ddr.") + st + "_queue";
    SCOPED_TRACE(name);
    ASSERT_TRUE(ts["store_occupancy"].contains(name));
    const auto& s = ts["store_occupancy"][name];
    const double depth = s["depth"].get<double>();
    EXPECT_EQ(depth, 32);
    double top = 0, weighted = 0, prev = 0;
    for (size_t i = 0; i < n; ++i) {
      const double mean = s["mean_per_interval"][i].get<double>(), mx = s["max_per_interval"][i].get<double>();
      EXPECT_LE(mean, depth + 1e-9);
      EXPECT_LE(mx, depth);
      top = std::max(top, mx);
      const double t = ts["t_end_us"][i].get<double>();
      weighted += mean * (t - prev);
      prev = t;
    }
    EXPECT_EQ(top, metric(j, name + "_max"));
    EXPECT_NEAR(weighted / prev, metric(j, name + "_mean"), 0.01 * metric(j, name + "_mean"));
  }
}

// Random reads: nearly every 128-byte burst (16 data clocks) opens a row in a random bank, and
// with eight banks one bank's next ACT comes tRC (27 clocks) after its last one: row misses
// and conflicts are the largest loss, more than refresh (tRFC / tREFI = 3.3 %).
TEST(RunReport, RandomReadsNameRowMisses) {
  const auto j = ug585_pattern("rand_rd");
  const auto& b = j["bottleneck"];
  EXPECT_EQ(b["resource"], "ports.ddr") << b.dump(1);
  EXPECT_EQ(b["dram"]["largest_loss"], "DRAM row misses/conflicts") << b.dump(1);
  EXPECT_NE(b["summary"].get<std::string>().find(": DRAM row misses/conflicts"), std::string::npos) << b["summary"];
  EXPECT_GT(share(j, "row"), share(j, "refresh"));
}

// Sequential reads stay in their rows (a miss every 4 KB page, hidden behind the data of the
// other banks) and never turn the bus around: the largest loss is refresh, and all losses
// together are a few percent (refresh alone 3.3 % plus its precharge).
TEST(RunReport, SequentialReadsLoseLittleMostlyToRefresh) {
  const auto j = ug585_pattern("seq_rd");
  const auto& b = j["bottleneck"];
  EXPECT_EQ(b["dram"]["largest_loss"], "refresh") << b.dump(1);
  EXPECT_GT(share(j, "refresh"), 139.0 / 4160.0);
  EXPECT_LT(1.0 - share(j, "data"), 0.05);
  EXPECT_EQ(share(j, "turnaround"), 0);
}

// Half reads, half writes on sequential addresses: rows stay open, but every change of
// direction costs tWTR (4 clocks after the write data, then CL) or tRTW: turnarounds are the
// largest loss.
TEST(RunReport, AFiftyFiftyMixNamesTurnarounds) {
  const auto j = ug585_pattern("seq_mix");
  const auto& b = j["bottleneck"];
  EXPECT_EQ(b["dram"]["largest_loss"], "read/write turnarounds") << b.dump(1);
  EXPECT_NE(b["summary"].get<std::string>().find("read/write turnarounds"), std::string::npos);
  EXPECT_GT(share(j, "turnaround"), share(j, "row"));
}

// Four masters writing faster than the DRAM drains: the 32-entry write store is full nearly
// all the time, and the summary says so.
TEST(RunReport, SaturatingWritesReportTheWriteStoreFull) {
  const auto j = ug585_pattern("rand_wr");
  const auto& b = j["bottleneck"];
  EXPECT_EQ(b["resource"], "ports.ddr") << b.dump(1);
  EXPECT_GT(b["dram"]["wr_full_share"].get<double>(), 0.5);
  EXPECT_NE(b["summary"].get<std::string>().find("write store full"), std::string::npos) << b["summary"];
  EXPECT_EQ(metric(j, "ports.ddr.wr_queue_max"), 32);
}

// Stereo with software rectification is bounded by the PS; with hardware rectification and
// refinement by the disparity core.
TEST(RunReport, StereoSwIsPsBoundAndHwIsCoreBound) {
  const std::string small = " --set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity "
                            "--set stereo.frames=3";
  const auto sw = sc.run_json("stereo", small, "bn_sw");
  EXPECT_EQ(sw["bottleneck"]["kind"], "PS (CPU compute)") << sw["bottleneck"].dump(1);
  EXPECT_GT(metric(sw, "ips.cpu.busy_share"), metric(sw, "ips.stereo.busy_share"));
  const auto hw = sc.run_json("stereo", small + " --set stereo.variant=hw --set accel.pl=8", "bn_hw");
  EXPECT_EQ(hw["bottleneck"]["resource"], "ips.stereo") << hw["bottleneck"].dump(1);
  EXPECT_LT(metric(hw, "ips.cpu.busy_share"), 0.5);
}

// The labeling systems report their core's busy share: the 2D-table CCA at full frame rate is
// bounded by its core; with the DRAM clocked at 100 MHz by the DDR.
TEST(RunReport, Cca2dIsCoreBoundAndDdrBoundWhenTheDramIsSlow) {
  const std::string cfg = "--config " + kCfg + "cca2d_z7045_225_nl64.ini --set app.frames=2";
  const auto j = sc.run_json("cca2d", cfg, "bn_cca");
  EXPECT_EQ(j["bottleneck"]["kind"], "IP compute") << j["bottleneck"].dump(1);
  EXPECT_EQ(j["bottleneck"]["resource"], "ips.cca") << j["bottleneck"].dump(1);
  EXPECT_GT(metric(j, "ips.cca.busy_share"), 0.5);
  EXPECT_LE(metric(j, "ips.cca.busy_share"), 1.0);
  const auto d = sc.run_json("cca2d", cfg + " --set ddr.clock_mhz=100", "bn_cca_ddr");
  EXPECT_NE(d["bottleneck"]["kind"], "IP compute") << d["bottleneck"].dump(1);
  EXPECT_LT(metric(d, "ips.cca.busy_share"), metric(j, "ips.cca.busy_share"));
}

// Per-frame and per-layer records agree with the flat metrics.
TEST(RunReport, FrameAndLayerRecords) {
  const auto i = sc.run_json("iim", kIim + " --set run.frames=3", "rec_iim");
  const auto& f = i["records"]["frames"];
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.size(), metric(i, "frames_done"));
  double cycles = 0;
  for (size_t k = 0; k < f.size(); ++k) {
    EXPECT_GT(f[k]["end_ms"].get<double>(), f[k]["start_ms"].get<double>());
    if (k) {
      EXPECT_EQ(f[k]["start_ms"].get<double>(), f[k - 1]["end_ms"].get<double>());
    }
    cycles += f[k]["cycles"].get<double>();
  }
  EXPECT_NEAR(cycles, 3 * metric(i, "cycles_per_frame"), 1e-6);
  const auto c = sc.run_json("cnn_vgg16", "--config " + kCfg + "cnn_vgg16_z7020_tm8_tn2.ini --set net.network=custom "
                             "--set net.layers=16x16x16-8p,8x8x8-16 --set net.fc=none", "rec_cnn");
  const auto& l = c["records"]["layers"];
  ASSERT_EQ(l.size(), 2u);
  for (const auto& x : l) {
    const std::string p = "layers." + x["layer"].get<std::string>();
    EXPECT_NEAR(x["time_ms"].get<double>(), metric(c, p + ".time_ms"), 1e-9);
    EXPECT_EQ(x["cycles"].get<double>(), metric(c, p + ".cycles"));
    EXPECT_EQ(x["ddr_bytes"].get<double>(), metric(c, p + ".ddr_bytes"));
  }
}

bool have_matplotlib() { return run_command(std::string(ZVP_PYTHON3) + " -c 'import matplotlib'").code == 0; }

TEST(RunReport, PlotDrawsTheTimeSeriesAndASweep) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed";
  const std::string dir = sc.tmp("plots");
  run_command("rm -rf '" + dir + "'");
  Result r = sc.run("dma_loopback", kLoop + " --quiet --plot " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(exists(dir + "/dma_loopback_series.csv"));
  EXPECT_TRUE(exists(dir + "/dma_loopback_series.png")) << r.out;
  r = sc.run("dma_loopback", kLoop + " --quiet --jobs 2 --sweep loopback.fifo_depth=16,64 --sweep "
             "loopback.bytes=16384,65536 --plot " + dir + " --csv " + dir + "/fifo.csv");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(exists(dir + "/fifo_gbps.png")) << r.out;
  // A metric the CSV does not have is bad input.
  r = run_command(std::string(ZVP_PYTHON3) + " " + ZVP_SOURCE_DIR + "/tools/plot.py sweep " + dir +
                  "/fifo.csv --metric nosuch --out " + dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nosuch"), std::string::npos) << r.out;
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char m[8] = {};
  in.read(m, 8);
  return in && std::string(m, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

// reproduce names what bounded each run (table, --json, --md) and draws the paper against the
// simulated values of each system into its --out folder.
TEST(RunReport, ReproduceNamesEachRunsBottleneckAndPlotsPaperVsSimulated) {
  const std::string dir = sc.tmp("reproduce_plots");
  run_command("rm -rf '" + dir + "'");
  const std::string json = sc.tmp("reproduce_bn.json"), md = sc.tmp("reproduce_bn.md");
  const Result r = sc.run("reproduce", "--only I1,I2 --quiet --jobs 2 --out " + dir + " --json " + json + " --md " + md);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("bottleneck of each run:"), std::string::npos) << r.out;
  std::ifstream in(json);
  nlohmann::json j;
  in >> j;
  ASSERT_EQ(j["runs"].size(), 2u) << j.dump(1);
  for (const auto& run : j["runs"]) {
    ASSERT_TRUE(run["bottleneck"].is_object()) << run.dump(1);
    EXPECT_FALSE(run["bottleneck"]["summary"].get<std::string>().empty());
    // The summary shown is the one of the run's own report.
    EXPECT_NE(r.out.find(run["bottleneck"]["summary"].get<std::string>()), std::string::npos) << r.out;
  }
  // The 65 MHz system (I2) is bounded by the integral-image core, as its own report says.
  for (const auto& row : j["rows"])
    if (row["id"] == "I2") {
      EXPECT_EQ(row["bottleneck"]["kind"], "IP compute") << row.dump(1);
    }
  std::ifstream mdf(md);
  const std::string mds((std::istreambuf_iterator<char>(mdf)), std::istreambuf_iterator<char>());
  EXPECT_NE(mds.find("| rows | run | bottleneck |"), std::string::npos) << mds;
  // The wall time of each run, for the start order of the next reproduce in this folder.
  std::ifstream tf(dir + "/reproduce_run_times.tsv");
  int timed = 0;
  for (std::string line; std::getline(tf, line);) {
    EXPECT_EQ(line.rfind("iim|", line.find('\t') + 1), line.find('\t') + 1) << line;
    EXPECT_GT(std::stod(line), 0.0) << line;
    ++timed;
  }
  EXPECT_EQ(timed, 2);
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed";
  EXPECT_TRUE(is_png(dir + "/reproduce_iim.png")) << r.out;
  EXPECT_FALSE(exists(dir + "/reproduce_stereo.png")) << "only the systems of the rows run";
}

// A software row (I3, ps = iss) comes from the ARM program on the instruction-set simulator and
// says so; the hardware row of the same config (I7) stays on its native run: two runs. Without
// the ARM build both run native and one line says which rows fell back.
TEST(RunReport, ReproduceTakesSoftwareRowsFromTheIssAndSaysSo) {
  const std::string json = sc.tmp("reproduce_ps.json"), md = sc.tmp("reproduce_ps.md");
  const Result r = sc.run("reproduce", "--only I3,I7 --quiet --jobs 2 --out " + sc.tmp("reproduce_ps") + " --json " +
                                           json + " --md " + md);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(json);
  nlohmann::json j;
  in >> j;
  std::map<std::string, std::string> ps;
  for (const auto& row : j["rows"]) ps[row["id"]] = row["ps"];
  EXPECT_EQ(ps["I7"], "native") << j.dump(1);
  std::ifstream mdf(md);
  const std::string mds((std::istreambuf_iterator<char>(mdf)), std::istreambuf_iterator<char>());
  EXPECT_NE(mds.find("| basis | ps | verdict |"), std::string::npos) << mds;
  const size_t fallback = r.out.find("rows I3 run on the native cost model: ");
  if (fallback != std::string::npos) {
    EXPECT_EQ(ps["I3"], "native") << j.dump(1);
    EXPECT_EQ(j["runs"].size(), 1u) << j.dump(1);
    GTEST_SKIP() << "no ARM firmware or ISS in this build: " << r.out.substr(fallback, 120);
  }
  EXPECT_EQ(ps["I3"], "iss") << j.dump(1);
  ASSERT_EQ(j["runs"].size(), 2u) << j.dump(1);
  for (const auto& run : j["runs"]) {
    const bool iss = run["args"].get<std::string>().find("--set cpu.mode=iss") != std::string::npos;
    EXPECT_EQ(run["ps"], iss ? "iss" : "native") << run.dump(1);
    EXPECT_EQ(run["rows"], iss ? nlohmann::json({"I3"}) : nlohmann::json({"I7"})) << run.dump(1);
  }
  EXPECT_NE(mds.find("| I3 | iim | t_ms | 0.95 ms |"), std::string::npos) << mds;
  EXPECT_NE(mds.find(" | predicted | iss | "), std::string::npos) << mds;
}

// The user's --set cpu.mode decides every row: with cpu.mode=native the ps column adds nothing,
// so I3 and I7 share one native run again.
TEST(RunReport, ReproduceWithTheUsersCpuModeRunsEachConfigOnce) {
  const std::string json = sc.tmp("reproduce_native.json");
  const Result r = sc.run("reproduce", "--only I3,I7 --quiet --jobs 2 --set cpu.mode=native --out " +
                                           sc.tmp("reproduce_native") + " --json " + json);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(json);
  nlohmann::json j;
  in >> j;
  ASSERT_EQ(j["runs"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["runs"][0]["ps"], "native") << j.dump(1);
  EXPECT_EQ(j["runs"][0]["rows"], nlohmann::json({"I3", "I7"})) << j.dump(1);
}

TEST(RunReport, APlotFolderThatIsAFileIsBadInput) {
  const std::string f = sc.tmp("plot_file");
  std::ofstream(f) << "x";
  const Result r = sc.run("dma_loopback", kLoop + " --quiet --plot " + f);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--plot"), std::string::npos) << r.out;
}

}  // namespace
