// The AXI traffic generator as a block-design IP (type traffic_gen): one AXI master, m_axi.
// It runs on its own clock (default: its design clock), 16-beat bursts of the port's width.
#include <algorithm>
#include <memory>

#include "platform/design/ip_block.h"
#include "platform/sc/traffic_gen.h"

namespace zvp {
namespace bd {
namespace {

class TrafficGenBlock final : public IpBlock {
 public:
  void configure(IpSetup& s) override {
    p_.clock_mhz = s.clock_mhz;
    if (s.port) {
      p_.beat_bytes = s.port->data_bits / 8;
      p_.burst_beats = std::min(16u, s.port->max_beats);
    }
    for (const auto& sec : s.sections) p_.read(s.cfg, sec, p_.enable);
    if (s.port && p_.beat_bytes > s.port->data_bits / 8) s.fail("beat_bytes", "wider than the port");
    s.ifs.masters = {"m_axi"};
    s.ifs.cycle_stepped = false;
    if (p_.enable) {
      s.ifs.max_burst_beats = p_.burst_beats;
      s.ifs.burst_key = s.section() + ".burst_beats";
      s.ifs.regions.push_back({s.section() + ".region_kb", p_.base, p_.region_bytes});
    }
    if (s.port) {
      // A bound on a correct run (the watchdog's default): the traffic at 1% of the port's
      // width x clock, or at the generator's demand when that is lower.
      double rate = 0.01 * s.port->data_bits / 8 * s.port->clock_mhz * 1e6;
      if (p_.rate_mbps > 0) rate = std::min(rate, p_.rate_mbps * 1e6);
      bound_ms_ = p_.enable ? double(p_.total_bytes) / rate * 1e3 : 0;
    }
  }
  double time_bound_ms() const override { return bound_ms_; }
  void build(IpBuild& b) override { tg_ = std::make_unique<TrafficGen>(b.instance.c_str(), p_, b.master_id); }
  InitiatorSocket& master(const std::string&) override { return tg_->m_axi; }
  void set_ps_port(const std::string&, AxiSlavePort& port) override { tg_->set_ps_port(port); }
  void register_stats(StatsRegistry& reg, const std::string& prefix) const override {
    if (p_.enable) tg_->register_stats(reg, prefix);
  }
  sc_core::sc_module* module() override { return tg_.get(); }
  const TrafficParams& params() const { return p_; }

 private:
  TrafficParams p_;
  std::unique_ptr<TrafficGen> tg_;
  double bound_ms_ = 0;
};

}  // namespace

std::unique_ptr<IpBlock> make_traffic_gen_block() { return std::make_unique<TrafficGenBlock>(); }

}  // namespace bd
}  // namespace zvp
