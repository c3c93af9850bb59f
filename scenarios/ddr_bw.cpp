// ddr_bw: AXI traffic generators on the PS slave ports (the design scenarios/designs/ddr_bw.ini
// puts one on each of HP0..HP3 and the ACP), to measure what the DDR controller and the ports
// give each master: GB/s per port and in total, latency, stalls.
#include <algorithm>
#include <memory>
#include <vector>

#include "platform/design/builder.h"
#include "platform/sc/scenario.h"
#include "platform/sc/traffic_gen.h"

namespace {

using namespace zvp;

class DdrBw final : public Scenario {
 public:
  explicit DdrBw(ScenarioEnv& env) : env_(env) {
    bd::SystemArgs args;
    args.default_design = bd::designs_dir() + "/ddr_bw.ini";
    sys_ = std::make_unique<bd::System>(env.cfg, args);
    for (const auto& n : sys_->instances_of("traffic_gen")) {
      TrafficGen& tg = sys_->ip<TrafficGen>(n);
      if (tg.params().enable) tgs_.push_back(&tg);
    }
    env.sim_time_bound_ms = sys_->time_bound_ms();
    sys_->register_stats(env.stats);
    env.ref_clock_mhz = sys_->zynq().ddr.clock_mhz;
  }

  void trace(sc_core::sc_trace_file* tf) override { sys_->trace(tf); }

  void finish() override {
    double bytes = 0, end = 0;
    for (TrafficGen* tg : tgs_) {
      bytes += static_cast<double>(tg->bytes());
      end = std::max(end, tg->finish_time().to_seconds());
    }
    env_.stats.value("masters", static_cast<double>(tgs_.size()), "count", "traffic generators that ran");
    env_.stats.value("total_gbps", end > 0 ? bytes / end / 1e9 : 0, "GB/s",
                     "bytes moved by all masters / time until the last finished");
    env_.stats.value("total_mb", bytes / 1e6, "MB", "simulated traffic");
    const auto& p = sys_->ps().ddr.params();
    env_.stats.value("ddr_peak_gbps", p.peak_bytes_per_s() / 1e9, "GB/s", "DRAM peak");
    env_.stats.value("ddr_efficiency", end > 0 ? bytes / end / p.peak_bytes_per_s() : 0, "ratio",
                     "total_gbps / ddr_peak_gbps (UG585's efficiency when the masters saturate)");
    env_.stats.derived("sim.mb_per_wall_s",
                       [this, bytes] {
                         double w = env_.stats.get("sim.wall_s");
                         return w > 0 ? bytes / 1e6 / w : 0.0;
                       },
                       "MB/s", "simulated traffic per wall second");
  }

 private:
  ScenarioEnv& env_;
  std::unique_ptr<bd::System> sys_;
  std::vector<TrafficGen*> tgs_;
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "ddr_bw", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new DdrBw(env));
  });
}
