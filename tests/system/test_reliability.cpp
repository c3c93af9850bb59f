// Bad input, runs that cannot finish and outputs that cannot be written, as a user meets them
// with the scenario binaries: every bad input is refused before anything is simulated (exit
// code 2, one message naming the origin, the key and the value), a run that cannot finish ends
// (exit code 1) naming what the firmware waited for, and an output is written whole or not at
// all.
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_run.h"

using namespace zvp::test;

namespace {

const ScenarioRunner sc("reliability_", "dma_loopback");
// A short loopback: one 4 KB transfer.
const std::string kSmall = "--set loopback.bytes=4096 --set loopback.transfers=1";

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}
// Lines of output that are not empty.
size_t lines(const std::string& out) {
  size_t n = 0;
  std::istringstream in(out);
  std::string l;
  while (std::getline(in, l))
    if (!l.empty()) ++n;
  return n;
}
// The output without AddressSanitizer's notice about an exception leaving a SystemC thread's
// stack (its three lines; printed only in a sanitizer build).
std::string without_sanitizer_notice(const std::string& out) {
  std::istringstream in(out);
  std::string kept, l;
  int skip = 0;
  while (std::getline(in, l)) {
    if (l.find("ASan is ignoring requested __asan_handle_no_return") != std::string::npos) skip = 3;
    if (skip > 0) {
      --skip;
      continue;
    }
    kept += l + "\n";
  }
  return kept;
}
// The run was refused with one message that contains every one of `parts`; nothing simulated.
void expect_refused(const Result& res, const std::vector<std::string>& parts) {
  Result r = res;
  r.out = without_sanitizer_notice(res.out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(lines(r.out), 1u) << r.out;
  for (const auto& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << p << " in: " << r.out;
  EXPECT_EQ(r.out.find("=="), std::string::npos) << "a report was printed: " << r.out;
}
// Entries of folder `dir`.
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> v;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (e->d_name[0] != '.') v.push_back(e->d_name);
    closedir(d);
  }
  return v;
}

}  // namespace

// ---- configuration files and values -------------------------------------------------------

TEST(BadConfig, AFolderAsConfigFileIsRefused) {
  const std::string dir = sc.tmp("cfgdir");
  mkdir(dir.c_str(), 0755);
  expect_refused(sc.run("--config " + dir), {dir, "is a directory"});
}

TEST(BadConfig, AFolderOrNothingAsIncludeIsRefusedNamingTheIncludingFile) {
  const std::string dir = sc.tmp("incdir");
  mkdir(dir.c_str(), 0755);
  const std::string a = sc.tmp("inc_dir.ini"), b = sc.tmp("inc_empty.ini");
  write_file(a, "include = " + dir + "\n[loopback]\nbytes = 4096\n");
  write_file(b, "include =\n[loopback]\nbytes = 4096\n");
  expect_refused(sc.run("--config " + a), {a, "line 1", dir, "is a directory"});
  expect_refused(sc.run("--config " + b), {b, "line 1", "include = ''"});
}

TEST(BadConfig, ADeviceOrAHugeFileIsRefusedWithoutReadingIt) {
  expect_refused(sc.run("--config /dev/zero"), {"/dev/zero", "not a regular file"});
  const std::string big = sc.tmp("big.ini");
  write_file(big, "[loopback]\n" + std::string(2u << 20, '#') + "\n");
  expect_refused(sc.run("--config " + big), {big, "bytes", "at most"});
}

TEST(BadConfig, ANulByteOrBytesThatAreNotUtf8AreRefusedAtParseTime) {
  const std::string nul = sc.tmp("nul.ini"), latin = sc.tmp("latin1.ini");
  write_file(nul, std::string("[camera]\nimage = a\0b.png\n", 25));
  write_file(latin, "[camera]\nimage = caf\xE9.png\n");
  expect_refused(sc.run("vdma_frames", "--config " + nul), {nul, "line 2", "NUL"});
  expect_refused(sc.run("vdma_frames", "--config " + latin), {latin, "line 2", "UTF-8"});
  expect_refused(sc.run("vdma_frames", "--set \"camera.image=$(printf 'caf\\351.png')\""),
                 {"--set", "camera.image", "UTF-8"});
}

TEST(BadConfig, NumbersAreDecimalWithHexOnlyForAddresses) {
  // 010 is neither octal 8 nor silently ten; 08 the same.
  expect_refused(sc.run(kSmall + " --set loopback.transfers=010"),
                 {"--set", "loopback.transfers", "'010'", "decimal integer"});
  expect_refused(sc.run(kSmall + " --set loopback.transfers=08"), {"loopback.transfers", "'08'"});
  // A clock is a number, not an address.
  expect_refused(sc.run(kSmall + " --set hp0.clock_mhz=0x96"), {"hp0.clock_mhz", "'0x96'"});
  expect_refused(sc.run(kSmall + " --set hp0.clock_mhz=inf"), {"hp0.clock_mhz", "'inf'"});
  // An address takes 0x.
  EXPECT_EQ(sc.run(kSmall + " --quiet --set loopback.src=0x10100000").code, 0);
  expect_refused(sc.run(kSmall + " --set loopback.src=0x1000000G"), {"loopback.src", "0x hexadecimal"});
}

TEST(BadConfig, AByteOrderMarkAndCrLfLineEndsAreText) {
  const std::string f = sc.tmp("bom_crlf.ini");
  write_file(f, "\xEF\xBB\xBF[loopback]\r\nbytes = 4096\r\ntransfers = 1\r\n");
  const Result r = sc.run("--quiet --config " + f);
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(BadConfig, AKeyWithASpaceInsideIsRefused) {
  const std::string f = sc.tmp("space.ini");
  write_file(f, "[loopback]\ntrans fers = 2\n");
  expect_refused(sc.run("--config " + f), {f, "'loopback.trans fers'"});
  expect_refused(sc.run("--set 'loopback.trans fers=2'"), {"--set", "'loopback.trans fers'"});
}

TEST(BadConfig, ALineThatIsNeitherASectionNorAKeyIsRefusedWithItsNumber) {
  const std::string a = sc.tmp("noeq.ini"), b = sc.tmp("open_section.ini");
  write_file(a, "[loopback]\n# a comment\nbytes 4096\n");
  write_file(b, "[loopback]\nbytes = 4096\n[dma\n");
  expect_refused(sc.run("--config " + a), {a, "line 3", "'bytes 4096'", "key = value"});
  expect_refused(sc.run("--config " + b), {b, "line 3", "'[dma'", "[section]"});
}

TEST(BadConfig, AnOptionIsNotTheValueOfThePreviousOne) {
  const std::string cwd_json = "--quiet";
  std::remove(cwd_json.c_str());
  expect_refused(sc.run(kSmall + " --json --quiet"), {"--json", "got the option '--quiet'"});
  expect_refused(sc.run(kSmall + " --config --set loopback.bytes=4096"), {"--config", "'--set'"});
  EXPECT_FALSE(exists(cwd_json));
  const Result r = sc.run("reproduce", "--only S1 --json --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("got the option '--quiet'"), std::string::npos) << r.out;
}

// A key that the chosen mode ignores is a mistake the user would not see.
TEST(BadConfig, AKeyTheChosenModeIgnoresIsRefused) {
  expect_refused(sc.run("cnn_vgg16", "--set net.layers=8x8x8-8"), {"net.layers", "net.network = custom"});
  expect_refused(sc.run("cnn_reconf", "--set net.network=vggs --set net.layers=8x8x8-8k3"),
                 {"net.layers", "net.network = vggs"});
  expect_refused(sc.run("iim", "--set frame.path=" + std::string(ZVP_SOURCE_DIR) + "/tests/data/stereo/cones_all.png"),
                 {"frame.path", "frame.pattern = file"});
  expect_refused(sc.run("cca1s", "--set app.pgm=" + std::string(ZVP_SOURCE_DIR) + "/tests/data/stereo/cones_all.png"),
                 {"app.pgm", "app.input = pgm", "gtsrb"});
}

// ---- outputs --------------------------------------------------------------------------------

TEST(Outputs, UnwritablePathsAreRefusedBeforeTheRun) {
  const std::string dir = sc.tmp("outdir");
  mkdir(dir.c_str(), 0755);
  expect_refused(sc.run(kSmall + " --json /proc/x.json"), {"--json", "/proc/x.json", "cannot create a file in folder '/proc'"});
  expect_refused(sc.run(kSmall + " --json " + dir + "/missing/r.json"), {"--json", "missing"});
  expect_refused(sc.run(kSmall + " --json " + dir), {"--json", "is a directory"});
  expect_refused(sc.run(kSmall + " --vcd " + dir + "/"), {"--vcd", "folder"});
  expect_refused(sc.run(kSmall + " --vcd /proc/x.vcd"), {"--vcd", "/proc/x.vcd"});
  expect_refused(sc.run(kSmall + " --json="), {"--json", "non-empty"});
  expect_refused(sc.run(kSmall + " --vcd ''"), {"--vcd", "non-empty"});
  EXPECT_FALSE(exists(dir + "/.vcd"));
}

TEST(Outputs, OutputKeysOfTheConfigurationAreCheckedBeforeTheRun) {
  expect_refused(sc.run("cnn_vgg16", "--set net.output_file=/proc/x.raw"),
                 {"net.output_file", "/proc/x.raw"});
  expect_refused(sc.run("cnn_reconf", "--set net.output_file=/proc/x.raw"),
                 {"net.output_file", "/proc/x.raw"});
  expect_refused(sc.run("iim", "--set frame.dump_prefix=/proc/none/x"),
                 {"frame.dump_prefix", "/proc/none/x"});
  expect_refused(sc.run("cnn_reconf_dse", "--set dse.csv_file=/proc/x.csv"), {"dse.csv_file"});
  expect_refused(sc.run("cnn_reconf_dse", "--set dse.png_file=/nonexistent/x.png"),
                 {"dse.png_file", "/nonexistent"});
  expect_refused(sc.run("cnn_vgg16", "--set net.input_file=/nonexistent.raw"),
                 {"net.input_file", "/nonexistent.raw"});
}

TEST(Outputs, AFailedRunLeavesAnEarlierReportAsItWas) {
  const std::string json = sc.tmp("keep.json");
  write_file(json, "earlier\n");
  const Result r = sc.run(kSmall + " --quiet --set sim.watchdog_ms=0.001 --json " + json);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(read_file(json), "earlier\n");
  // A successful run replaces it with a whole report.
  EXPECT_EQ(sc.run(kSmall + " --quiet --json " + json).code, 0);
  std::ifstream in(json);
  nlohmann::json j;
  ASSERT_NO_THROW(in >> j);
  EXPECT_EQ(j["scenario"], "dma_loopback");
  EXPECT_EQ(j["valid"], true);
}

TEST(Outputs, ASignalDuringTheRunLeavesNoReport) {
  const std::string json = sc.tmp("signal.json");
  std::remove(json.c_str());
  // A long run, stopped by SIGTERM.
  const std::string cmd = ScenarioRunner::path("dma_loopback") +
                          " --quiet --set loopback.transfers=1000 --json " + json +
                          " & p=$!; sleep 1; kill -TERM $p; wait $p";
  const Result r = run_command(cmd);
  EXPECT_EQ(r.code, 128 + SIGTERM) << r.out;
  EXPECT_FALSE(exists(json));
}

TEST(Outputs, ReproduceChecksItsOutputsBeforeRunning) {
  const Result a = sc.run("reproduce", "--only S1 --json /proc/x.json");
  EXPECT_EQ(a.code, 2) << a.out;
  EXPECT_NE(a.out.find("/proc/x.json"), std::string::npos) << a.out;
  const Result b = sc.run("reproduce", "--only S1 --md " + sc.tmp("no_such_dir") + "/t.md");
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("no_such_dir"), std::string::npos) << b.out;
  const Result c = sc.run("reproduce", "--only S1 --out /proc/x");
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find("--out '/proc/x'"), std::string::npos) << c.out;
}

// The files the scenarios write go to --out DIR, not next to the binary.
TEST(Outputs, ReproduceWritesTheScenariosFilesToItsOutFolder) {
  const std::string dir = sc.tmp("reproduce_out_dir") + "/sub";
  std::remove((dir + "/cnn_reconf_dse.csv").c_str());
  const Result r = sc.run("reproduce", "--only R6 --quiet --out " + dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(exists(dir + "/cnn_reconf_dse.csv")) << r.out;
}

// ---- sweeps ---------------------------------------------------------------------------------

TEST(Sweeps, EveryPointIsCheckedBeforeAnyRuns) {
  // The sweep's temporary folder goes to TMPDIR: a private one, empty again afterwards.
  const std::string tmpdir = sc.tmp("sweep_tmpdir");
  mkdir(tmpdir.c_str(), 0755);
  const std::string env = "TMPDIR=" + tmpdir + " ";
  const std::string bin = env + ScenarioRunner::path("dma_loopback") + " " + kSmall + " --quiet ";
  const std::string csv = sc.tmp("sweep_bad.csv");
  std::remove(csv.c_str());
  const Result a = run_command(bin + "--sweep loopback.fifo_depth=16,0 --csv " + csv);
  EXPECT_EQ(a.code, 2) << a.out;
  EXPECT_NE(a.out.find("loopback.fifo_depth=0"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("'0'"), std::string::npos) << a.out;
  EXPECT_FALSE(exists(csv));
  const Result b = run_command(bin + "--sweep loopback.no_such_key=1,2 --csv " + csv);
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("unknown key 'loopback.no_such_key'"), std::string::npos) << b.out;
  const Result c = run_command(bin + "--sweep loopback.fifo_depth=16,32 --csv /proc/x.csv");
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find("/proc/x.csv"), std::string::npos) << c.out;
  const Result d = run_command(bin + "--sweep loopback.fifo_depth=16,32 --csv " + csv);
  EXPECT_EQ(d.code, 0) << d.out;
  EXPECT_NE(read_file(csv).find("32,ok,"), std::string::npos) << read_file(csv);
  EXPECT_TRUE(entries(tmpdir).empty()) << "a sweep left its temporary folder behind";
}

TEST(Sweeps, AnEmptyValueARepeatedKeyOrAnOptionThatASweepCannotHonourIsRefused) {
  expect_refused(sc.run(kSmall + " --sweep loopback.fifo_depth=16,,32"), {"--sweep", "value 2 is empty"});
  expect_refused(sc.run(kSmall + " --sweep loopback.fifo_depth=16,"), {"--sweep", "value 2 is empty"});
  expect_refused(sc.run(kSmall + " --sweep loopback.fifo_depth=16 --sweep loopback.fifo_depth=32"),
                 {"--sweep loopback.fifo_depth", "given twice"});
  expect_refused(sc.run(kSmall + " --sweep loopback.fifo_depth=16,32 --dump-config"), {"--dump-config", "--sweep"});
  // Options of a sweep without one: nothing would honour them.
  const std::string csv = sc.tmp("no_sweep.csv");
  std::remove(csv.c_str());
  expect_refused(sc.run(kSmall + " --csv " + csv), {"--csv", "only with --sweep"});
  expect_refused(sc.run(kSmall + " --jobs 2"), {"--jobs", "only with --sweep"});
  EXPECT_FALSE(exists(csv));
}

TEST(Sweeps, ASignalToTheSweepEndsItsPointsAndRemovesItsFiles) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const std::string tmpdir = sc.tmp("sweep_signal_tmpdir");
    mkdir(tmpdir.c_str(), 0755);
    const std::string csv = sc.tmp("sweep_signal.csv");
    std::remove(csv.c_str());
    // Long points (999 transfers each, which marks them), stopped while they run.
    const std::string cmd = "env TMPDIR=" + tmpdir + " " + ScenarioRunner::path("dma_loopback") +
                            " --quiet --set loopback.transfers=999 --set loopback.bytes=65536"
                            " --sweep loopback.fifo_depth=16,32,64,128 --jobs 2 --csv " + csv +
                            " & p=$!; sleep 2; kill -" + std::to_string(sig) + " $p; wait $p; echo rc=$?; "
                            "sleep 0.5; echo running=$(ps -eo args | grep -c '^[^ ]*dma_loopback .*transfers=999 ')";
    const Result r = run_command(cmd);
    EXPECT_NE(r.out.find("rc=" + std::to_string(128 + sig)), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("running=0"), std::string::npos) << "points still running: " << r.out;
    EXPECT_TRUE(entries(tmpdir).empty()) << "a sweep left its temporary folder behind";
    EXPECT_FALSE(exists(csv));
  }
}

// ---- runs that cannot finish ----------------------------------------------------------------

TEST(Hangs, ABurstLongerThanTheAxi3PortTakesIsRefused) {
  expect_refused(sc.run("--set dma.max_burst_beats=32"),
                 {"dma.max_burst_beats", "'32'", "S_AXI_HP0", "16"});
  expect_refused(sc.run("--set dma.max_burst_beats=32 --set loopback.use_irq=false"),
                 {"dma.max_burst_beats"});
  expect_refused(sc.run("ddr_bw", "--set tg.hp0.burst_beats=32"), {"tg.hp0.burst_beats", "16"});
  expect_refused(sc.run("vdma_frames", "--set vdma.max_burst_beats=64"), {"vdma.max_burst_beats"});
}

TEST(Hangs, BuffersPastTheEndOfTheDramAreRefused) {
  expect_refused(sc.run("--set ddr.size_mb=128"), {"loopback.src", "ddr.size_mb"});
  expect_refused(sc.run("ddr_bw", "--set tg.hp0.base=0x3FFF0000 --set tg.hp0.region_kb=1024"),
                 {"tg.hp0.region_kb", "S_AXI_HP0"});
  expect_refused(sc.run("vdma_frames", "--set ddr.size_mb=256"), {"frames.store_base"});
  // Misaligned without the realignment engine: DMAIntErr in the hardware, refused here.
  expect_refused(sc.run("--set loopback.src=0x10000004"), {"loopback.src", "dma.dre"});
}

TEST(Hangs, BuffersOfEverySystemPastTheEndOfTheDramAreRefused) {
  expect_refused(sc.run("cca2d", "--config " + kConfigDir + "cca2d_z7045_225_nl64.ini --set ddr.size_mb=1"),
                 {"ddr.size_mb", "'1'", "label frames", "past the end of the DRAM"});
  expect_refused(sc.run("cca1s", "--config " + kConfigDir + "cca1s_z7020_100_nl256.ini --set ddr.size_mb=256"),
                 {"ddr.size_mb", "'256'", "result records"});
  expect_refused(sc.run("cnn_vgg16", "--config " + kConfigDir + "cnn_vgg16_z7020_tm8_tn2.ini --set ddr.size_mb=1"),
                 {"ddr.size_mb", "feature maps and kernels"});
  expect_refused(sc.run("cnn_reconf", "--config " + kConfigDir + "cnn_reconf_vgg16_zu9eg.ini --set ddr.size_mb=16"),
                 {"ddr.size_mb", "feature maps and weights"});
}

// A block design of the user's own (bd.file), not one of the shipped ones: the builder checks
// every master's burst against its port and every region against the ports and the DRAM.
TEST(Hangs, AUsersBlockDesignThatCannotWorkIsRefusedByTheBuilder) {
  const std::string tg = sc.tmp("my_tg_design.ini"), dma = sc.tmp("my_dma_design.ini");
  write_file(tg,
             "[bd]\nclocks = fclk\ninstances = gen_a gen_b\n[bd.clock.fclk]\nmhz = 100\n"
             "[bd.gen_a]\ntype = traffic_gen\nparams = gen_a\nm_axi = hp1\n"
             "[bd.gen_b]\ntype = traffic_gen\nparams = gen_b\nm_axi = hp2\n"
             "[gen_a]\nenable = true\nbase = 0x08000000\nregion_kb = 1024\ntotal_kb = 64\n"
             "[gen_b]\nenable = true\nbase = 0x20000000\nregion_kb = 65536\ntotal_kb = 64\n");
  // The design as it is runs.
  EXPECT_EQ(sc.run("ddr_bw", "--quiet --set bd.file=" + tg).code, 0);
  // A DRAM too small for gen_b's region: the size it needs, named by ddr.size_mb.
  expect_refused(sc.run("ddr_bw", "--set bd.file=" + tg + " --set ddr.size_mb=256"),
                 {"ddr.size_mb", "'256'", "gen_b.region_kb", "0x24000000", "at least 576 MiB"});
  // 32-beat bursts on an AXI3 HP port (16 at most).
  expect_refused(sc.run("ddr_bw", "--set bd.file=" + tg + " --set gen_a.burst_beats=32"),
                 {"gen_a.burst_beats", "'32'", "S_AXI_HP1", "16"});
  // The same in the design file itself, for a DMA: its parameter section names the key.
  write_file(dma,
             "[bd]\nclocks = pl\ninstances = mover\nstreams = s\n"
             "[bd.mover]\ntype = axi_dma\nparams = mover\nbase = 0x40400000\nm_axi = hp3\n"
             "mm2s_introut = 0\ns2mm_introut = 1\nm_axis_mm2s = s\ns_axis_s2mm = s\n"
             "[mover]\nmax_burst_beats = 32\nfifo_bytes = 4096\n");
  expect_refused(sc.run(kSmall + " --set loopback.dma=mover --set bd.file=" + dma),
                 {"mover.max_burst_beats", "'32'", "S_AXI_HP3", "16"});
  // On the ACP (AXI3 too) and with a DRAM below the firmware's buffers.
  expect_refused(sc.run(kSmall + " --set loopback.dma=mover --set bd.file=" + dma + " --set bd.mover.m_axi=acp"),
                 {"mover.max_burst_beats", "S_AXI_ACP"});
  expect_refused(sc.run(kSmall + " --set loopback.dma=mover --set bd.file=" + dma +
                        " --set mover.max_burst_beats=16 --set ddr.size_mb=256"),
                 {"ddr.size_mb", "loopback.src", "loopback.dst", "at least 385 MiB"});
}

// The firmware looks its interrupts up in the design's parameter table as it starts: one the
// design leaves unconnected is bad input naming the key, before anything is measured.
TEST(Hangs, AnInterruptTheFirmwareNeedsLeftUnconnectedIsRefusedNamingTheKey) {
  expect_refused(sc.run(kSmall + " --set bd.dma0.s2mm_introut=-1"),
                 {"bd.dma0.s2mm_introut", "XPAR_FABRIC_DMA0_S2MM_INTROUT_INTR", "IRQ_F2P line"});
  expect_refused(sc.run("vdma_frames", "--set frames.count=3 --set bd.vdma_in.s2mm_introut=-1"),
                 {"bd.vdma_in.s2mm_introut"});
}

TEST(Hangs, BuffersThatOverlapAreRefusedNamingBoth) {
  expect_refused(sc.run("--set loopback.bytes=4096 --set loopback.dst=0x10000800"),
                 {"loopback.dst", "overlaps", "loopback.src"});
  expect_refused(sc.run("vdma_frames", "--set frames.source=ddr --set frames.input_base=0x10100000"),
                 {"frames.input_base", "overlaps", "frames.store_base"});
}

TEST(Hangs, AStereoTimerWithoutItsSecondCounterStillMeasures) {
  const nlohmann::json j = sc.run_json(
      "stereo", "--set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity --set stereo.frames=3"
                " --set timer.enable_timer1=false", "stereo_t1off");
  EXPECT_GT(metric(j, "t_disp_ms"), 0);
  EXPECT_EQ(metric(j, "sim.reported_errors"), 0);
}

TEST(Hangs, TheWatchdogEndsARunNamingWhatTheFirmwareWaitsFor) {
  const Result irq = sc.run("--quiet --set sim.watchdog_ms=1");
  EXPECT_EQ(irq.code, 1) << irq.out;
  EXPECT_NE(irq.out.find("sim.watchdog_ms = 1 ms"), std::string::npos) << irq.out;
  EXPECT_NE(irq.out.find("interrupt IRQ_F2P[0] or IRQ_F2P[1]"), std::string::npos) << irq.out;
  const Result poll = sc.run("--quiet --set sim.watchdog_ms=1 --set loopback.use_irq=false");
  EXPECT_EQ(poll.code, 1) << poll.out;
  EXPECT_NE(poll.out.find("register 0x40400034"), std::string::npos) << poll.out;  // S2MM_DMASR
  EXPECT_NE(poll.out.find("polled"), std::string::npos) << poll.out;
  // The default limit is far above a correct run.
  EXPECT_EQ(sc.run("--quiet").code, 0);
}

TEST(Hangs, ATimerWithoutItsSecondCounterStillMeasuresTheCapture) {
  const nlohmann::json j =
      sc.run_json("vdma_frames", "--set frames.count=3 --set timer.enable_timer1=false", "t1off");
  EXPECT_GT(metric(j, "capture_fps"), 0);
  EXPECT_EQ(metric(j, "sim.reported_errors"), 0);
}

TEST(Hangs, ACounterThatMustWrapWithinTheMeasurementIsRefused) {
  const std::string small = "--set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity";
  expect_refused(sc.run("stereo", small + " --set timer.counter_width_bits=8"),
                 {"timer.counter_width_bits", "'8'", "wraps after"});
  expect_refused(sc.run("stereo", small + " --set stereo.source=camera --set stereo.uniqueness=discard_all"
                                          " --set timer.counter_width_bits=8"),
                 {"timer.counter_width_bits", "wraps after"});
  expect_refused(sc.run("vdma_frames", "--set frames.count=3 --set timer.counter_width_bits=16"),
                 {"timer.counter_width_bits", "'16'", "wraps after"});
  // The design's own parameter section for its timer: the builder names that key.
  expect_refused(sc.run("stereo", small + " --set bd.timer0.params=my_timer --set my_timer.counter_width_bits=8"),
                 {"my_timer.counter_width_bits", "'8'", "wraps after"});
  expect_refused(sc.run("vdma_frames", "--set frames.count=3 --set bd.timer0.params=my_timer"
                                       " --set my_timer.counter_width_bits=16"),
                 {"my_timer.counter_width_bits", "'16'", "wraps after"});
}

TEST(Hangs, ACounterThatWrapsDuringTheRunFailsItAndInvalidatesItsMetrics) {
  // 16 bits at 150 MHz wrap after 0.44 ms: more than the disparity of a 96x40 frame takes, less
  // than the whole measured run.
  const std::string json = sc.tmp("wrapped.json");
  std::remove(json.c_str());
  const Result r = sc.run("stereo", "--set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity"
                                    " --set stereo.frames=2 --set timer.counter_width_bits=16 --json " + json);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("timer 0 reached its terminal count"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("timer.counter_width_bits = 16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("t_rect_ms"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("34359"), std::string::npos) << "a wrapped interval was printed: " << r.out;
  std::ifstream in(json);
  nlohmann::json j;
  ASSERT_NO_THROW(in >> j);
  EXPECT_EQ(j["valid"], false);
  EXPECT_TRUE(j["metrics"]["t_rect_ms"].is_null());
  EXPECT_FALSE(j["metrics"]["sim.sim_time_s"].is_null());
}

// ---- input files ----------------------------------------------------------------------------

TEST(InputFiles, ABadCameraImageIsOneMessageNamingTheKey) {
  const std::string png = std::string(ZVP_SOURCE_DIR) + "/tests/data/stereo/cones_all.png";
  const std::string whole = read_file(png);
  ASSERT_GT(whole.size(), 1000u);
  const std::string empty = sc.tmp("empty.png"), cut = sc.tmp("cut.png"), junk = sc.tmp("junk.png");
  write_file(empty, "");
  write_file(cut, whole.substr(0, whole.size() / 3));
  write_file(junk, "\x89PNG\r\n\x1a\n this is not a PNG");
  for (const std::string& f : {std::string("/nonexistent.png"), empty, cut, junk}) {
    const Result r = sc.run("vdma_frames", "--set frames.count=1 --set camera.image=" + f);
    expect_refused(r, {"camera.image", f});
    EXPECT_EQ(r.out.find("libpng"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("E549"), std::string::npos) << r.out;
  }
}

TEST(InputFiles, AFolderWhereAFileIsExpectedIsNamedAsSuch) {
  const std::string dir = sc.tmp("list_dir");
  mkdir(dir.c_str(), 0755);
  expect_refused(sc.run("cca2d", "--set app.input=gtsrb_list --set app.gtsrb_list=" + dir),
                 {"app.gtsrb_list", dir, "is a directory"});
}

TEST(InputFiles, ABadImageOfAnySystemIsOneMessageNamingTheKey) {
  const std::string png = std::string(ZVP_SOURCE_DIR) + "/tests/data/stereo/cones_all.png";
  const std::string cut = sc.tmp("cut_any.png"), junk = sc.tmp("junk_any.png");
  write_file(cut, read_file(png).substr(0, read_file(png).size() / 3));
  write_file(junk, "\x89PNG\r\n\x1a\n this is not a PNG");
  const std::string stereo = "--set stereo.width=96 --set stereo.height=40 --set stereo.calibration=identity ";
  const std::string iim = "--config " + kConfigDir + "iim_z7020_65.ini --set frame.pattern=file ";
  const std::string cca = "--config " + kConfigDir + "cca2d_z7045_225_nl64.ini --set app.input=pgm ";
  for (const std::string& f : {cut, junk}) {
    for (const auto& c : std::vector<std::pair<std::string, std::string>>{
             {"stereo", stereo + "--set stereo.left=" + f},
             {"stereo", stereo + "--set stereo.right=" + f},
             {"iim", iim + "--set frame.path=" + f},
             {"cca2d", cca + "--set app.pgm=" + f}}) {
      const Result r = sc.run(c.first, c.second);
      const std::string key = c.second.substr(c.second.rfind("--set ") + 6, c.second.rfind('=') - c.second.rfind("--set ") - 6);
      expect_refused(r, {key, f});
      EXPECT_EQ(r.out.find("libpng"), std::string::npos) << c.first << ": " << r.out;
    }
  }
}

TEST(Defaults, EverySystemsDefaultsAreAValidDesign) {
  for (const char* bin : {"dma_loopback", "vdma_frames", "ddr_bw", "stereo", "cnn_reconf",
                          "cnn_vgg16", "iim", "cca2d", "cca1s", "cnn_reconf_dse"}) {
    if (!ScenarioRunner::built(bin)) continue;
    const Result r = sc.run(bin, "--dump-config");
    EXPECT_EQ(r.code, 0) << bin << ": " << r.out;
    EXPECT_NE(r.out.find("watchdog_ms = "), std::string::npos) << bin;
  }
}
