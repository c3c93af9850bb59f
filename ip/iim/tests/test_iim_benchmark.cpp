// Simulation speed of IimCore on one 1920x1080 frame (prints only, asserts nothing on speed).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "ip/iim/tests/iim_test_util.h"

using namespace zvp;
using namespace zvp::iim_test;

namespace {
// Accepts every beat and keeps only a checksum, so the measurement is the core and its streams,
// not the storage of 1M collected beats.
class DiscardSink final : public Tickable {
 public:
  explicit DiscardSink(AxisFifo& in) : in_(in) {}
  void tick(uint64_t) override {
    AxisBeat b;
    if (in_.can_pop() && in_.try_pop(b)) {
      sum += b.data[0];
      ++count;
    }
  }
  uint64_t sum = 0, count = 0;

 private:
  AxisFifo& in_;
};
}  // namespace

TEST(BenchmarkIim, Frame1920x1080) {
  IimConfig cfg;
  cfg.width = 1920;
  cfg.height = 1080;
  const cv::Mat img = random_image(1920, 1080, 1);
  {
    Rig rig(cfg, img);
    const auto t0 = std::chrono::steady_clock::now();
    rig.run();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cycles = static_cast<double>(rig.eng.cycle());
    std::printf("IIM 1920x1080 with VectorSinks: %.0f cycles in %.4f s = %.1f M cycles/s\n", cycles,
                s, cycles / s / 1e6);
  }
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 8, 2);
  std::array<AxisFifo*, 4> out{};
  for (int r = 0; r < 4; ++r) out[r] = &eng.make_fifo("m_axis" + std::to_string(r), 8, 2);
  IimCore core(cfg, in, out);
  VectorSource src(in, image_to_beats(img));
  std::array<std::unique_ptr<DiscardSink>, 4> sinks;
  eng.add(&src);
  eng.add(&core);
  for (int r = 0; r < 4; ++r) {
    sinks[r] = std::make_unique<DiscardSink>(*out[r]);
    eng.add(sinks[r].get());
  }
  core.regs().write(iim_regs::kCtrl, iim_regs::kCtrlStart);
  const auto t0 = std::chrono::steady_clock::now();
  eng.run_until([&] { return !core.busy(); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cycles = static_cast<double>(eng.cycle());
  std::printf("IIM 1920x1080 with discarding sinks: %.0f cycles in %.4f s = %.1f M cycles/s\n",
              cycles, s, cycles / s / 1e6);
}
