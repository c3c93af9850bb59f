// The PS refinement (thesis 3.2.3) compiled for the Cortex-A9 (firmware/arm refine_kernel.elf,
// the loops of firmware/kernels/stereo_refine_core.h) and executed on the ISS, on the Tsukuba
// disparity map of the golden stereo algorithm scaled to 640x480 (as the kernel benchmark):
// - each step's result is bit-exact with the native kernel's;
// - the instructions the compiled code executes per pixel, by class, and the ISS timing
//   model's cycles are printed beside the native kernel's hand counts and its cost-model
//   cycles for the same input (the start-up and exit, measured by a run of no step, are
//   subtracted).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "firmware/apps/refine_kernel/refine_kernel_abi.h"
#include "firmware/kernels/stereo_refine.h"
#include "ip/stereo/stereo_algo.h"
#include "platform/ps7/a9_iss.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sim/config.h"

namespace zvp {
namespace {

const std::string kElf = std::string(ZVP_ARM_FIRMWARE_DIR) + "/refine_kernel.elf";
constexpr uint32_t kMapAddr = 0x01000000, kOutAddr = 0x01800000;
constexpr unsigned kW = 640, kH = 480, kDmax = 15;

bool iss_ready() {
  struct stat st;
  return iss_available() && ZVP_ARM_FIRMWARE_DIR[0] && stat(kElf.c_str(), &st) == 0;
}

std::vector<uint8_t> load_gray(const std::string& name, unsigned& w, unsigned& h) {
  const std::string path = std::string(ZVP_TEST_DATA) + "/stereo/" + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  w = static_cast<unsigned>(m.cols), h = static_cast<unsigned>(m.rows);
  return std::vector<uint8_t>(m.data, m.data + m.total());
}

// The golden algorithm's Tsukuba map (dmax 15), nearest-neighbour scaled to 640x480.
std::vector<uint8_t> tsukuba_map_640x480() {
  unsigned w, h;
  const auto left = load_gray("tsukuba_left.png", w, h);
  const auto right = load_gray("tsukuba_right.png", w, h);
  StereoParams p;
  p.dmax = kDmax;
  std::vector<uint8_t> disp = stereo_disparity(left.data(), right.data(), w, h, p);
  cv::Mat src(static_cast<int>(h), static_cast<int>(w), CV_8U, disp.data()), big;
  cv::resize(src, big, cv::Size(kW, kH), 0, 0, cv::INTER_NEAREST);
  return std::vector<uint8_t>(big.data, big.data + big.total());
}

struct IssRun {
  int code = -1;
  A9Iss::Stats st;
  std::vector<uint8_t> map, out;
};

// One run of the program on `map` with `steps`, in the firmware thread of the PS's CPU.
IssRun run_program(Hal& hal, ZynqPs& ps, const std::vector<uint8_t>& map, unsigned w, unsigned h,
                   uint32_t steps) {
  IssParams p;
  p.enabled = true;
  p.elf = kElf;
  SparseMemory& dram = ps.ddr.memory();
  A9Iss iss(p, ps.cpu.params().cpi, ElfImage::read(kElf), dram);
  iss.load();
  dram.write(kMapAddr, map.data(), map.size());
  zvp_refine_params a{kMapAddr, kOutAddr, w, h, kDmax, steps};
  dram.write(iss.image().symbol("zvp_refine_params_in"), reinterpret_cast<const uint8_t*>(&a), sizeof a);
  IssRun r;
  r.code = iss.run(hal);
  r.st = iss.stats();
  r.map.resize(map.size());
  r.out.resize(map.size());
  dram.read(kMapAddr, r.map.data(), r.map.size());
  dram.read(kOutAddr, r.out.data(), r.out.size());
  return r;
}

struct Rig {
  Config cfg;
  ZynqParams zp;
  std::unique_ptr<ZynqPs> ps;
  Rig() {
    zp.read(cfg);
    ps = std::make_unique<ZynqPs>("ps", zp);
  }
};

uint64_t cls(const A9Iss::Stats& s, A9Op op) { return s.by_class[static_cast<int>(op)]; }

void print_row(const char* step, const A9Iss::Stats& a, const A9Iss::Stats& b, const InstrMix& m,
               const CpiTable& cpi) {
  const double px = double(kW) * kH;
  auto d = [&](A9Op op) { return double(cls(b, op) - cls(a, op)) / px; };
  const double vfp_neon = d(A9Op::kVfpMove) + d(A9Op::kVfpAdd) + d(A9Op::kVfpCmp) + d(A9Op::kVfpMul) +
                          d(A9Op::kVfpMac) + d(A9Op::kVfpDiv) + d(A9Op::kNeon) + d(A9Op::kNeonMul);
  std::printf("%-10s compiled: instr/px %6.2f (alu %5.2f mul %4.2f load %5.2f store %5.2f branch %5.2f "
              "vfp+neon %4.2f) cycles/px %6.2f | hand count: instr/px %6.2f (alu %5.2f load %5.2f "
              "store %5.2f branch %5.2f) cycles/px %6.2f\n",
              step, double(b.instructions - a.instructions) / px, d(A9Op::kAlu), d(A9Op::kMul),
              d(A9Op::kLoad), d(A9Op::kStore), d(A9Op::kBranch), vfp_neon,
              double(b.cycles - a.cycles) / px, double(m.instructions()) / px, m.alu / px, m.load / px,
              m.store / px, m.branch / px, cpi.cycles(m) / px);
}

TEST(IssRefine, CompiledStepsAreBitExactWithTheNativeKernelAndCounted) {
  if (!iss_ready()) GTEST_SKIP() << "no ARM firmware or ISS in this build (gcc-arm-none-eabi, libunicorn-dev)";
  Rig rig;
  const std::vector<uint8_t> map = tsukuba_map_640x480();
  // Native: the same steps, each with its own mix.
  InstrMix m_check, m_fill, m_med;
  std::vector<uint8_t> checked = map;
  refine_uniqueness_check(checked.data(), kW, kH, kDmax, m_check);
  std::vector<uint8_t> filled = checked;
  refine_fill_holes(filled.data(), kW, kH, kRefineInvalid, m_fill);
  std::vector<uint8_t> median(map.size());
  refine_median5x5(filled.data(), median.data(), kW, kH, m_med);
  size_t holes = 0;
  for (uint8_t v : checked) holes += v == kRefineInvalid;
  ASSERT_GT(holes, 10000u);  // the check discards pixels of the real map: the filling has work

  IssRun none, check, fill, all;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    none = run_program(hal, *rig.ps, map, kW, kH, 0);
    check = run_program(hal, *rig.ps, map, kW, kH, ZVP_REFINE_CHECK);
    fill = run_program(hal, *rig.ps, map, kW, kH, ZVP_REFINE_CHECK | ZVP_REFINE_FILL);
    all = run_program(hal, *rig.ps, map, kW, kH, ZVP_REFINE_CHECK | ZVP_REFINE_FILL | ZVP_REFINE_MEDIAN);
  });
  sc_core::sc_start();
  for (const IssRun* r : {&none, &check, &fill, &all}) EXPECT_EQ(r->code, 0);
  EXPECT_EQ(none.map, map);
  EXPECT_TRUE(check.map == checked) << "uniqueness check differs from the native kernel";
  EXPECT_TRUE(fill.map == filled) << "filling differs from the native kernel";
  EXPECT_TRUE(all.out == median) << "median differs from the native kernel";
  EXPECT_GT(check.st.instructions, none.st.instructions + kW * kH);

  const CpiTable& cpi = rig.ps->cpu.params().cpi;
  std::printf("start-up and exit: %llu instructions, %llu cycles\n",
              static_cast<unsigned long long>(none.st.instructions),
              static_cast<unsigned long long>(none.st.cycles));
  print_row("check", none.st, check.st, m_check, cpi);
  print_row("fill", check.st, fill.st, m_fill, cpi);
  print_row("median", fill.st, all.st, m_med, cpi);
  InstrMix total = m_check;
  total += m_fill;
  total += m_med;
  print_row("total", none.st, all.st, total, cpi);
}

TEST(IssRefine, ProgramRefusesParametersOutOfRange) {
  if (!iss_ready()) GTEST_SKIP() << "no ARM firmware or ISS in this build";
  Rig rig;
  const std::vector<uint8_t> map(64, 3);
  int code = -1;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    code = run_program(hal, *rig.ps, map, 8, 8, 8).code;  // no step 8
  });
  sc_core::sc_start();
  EXPECT_EQ(code, 2);
}

}  // namespace
}  // namespace zvp
