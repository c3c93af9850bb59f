// The AXI4-Stream infrastructure as block-design IPs:
//  axis_combiner  PG085 combiner: num_si inputs s_axis0.. of si_bytes each -> m_axis of
//                 num_si x si_bytes (parameters num_si, si_bytes, user_bits of its section).
#include <memory>
#include <vector>

#include "ip/axis_infra/axis_infra_core.h"
#include "platform/design/ip_block.h"
#include "platform/sim/stats.h"

namespace zvp {
namespace bd {
namespace {

// A cycle-stepped core with no SystemC interface of its own, named in the hierarchy.
template <typename Core>
class CoreModule final : public sc_core::sc_module {
 public:
  template <typename... A>
  CoreModule(sc_core::sc_module_name n, A&&... a) : sc_module(n), core(std::forward<A>(a)...) {}
  Core core;
};

class AxisCombinerBlock final : public IpBlock {
 public:
  void configure(IpSetup& s) override {
    for (const auto& sec : s.sections) {
      num_si_ = static_cast<unsigned>(s.cfg.get_int(sec + ".num_si", num_si_, 2, 16, "input streams"));
      si_bytes_ = static_cast<unsigned>(s.cfg.get_int(sec + ".si_bytes", si_bytes_, 1, 8, "TDATA bytes of each input"));
      user_bits_ = static_cast<unsigned>(s.cfg.get_int(sec + ".user_bits", user_bits_, 0, 16, "TUSER bits of each input"));
    }
    if (num_si_ * user_bits_ > 32) s.fail("user_bits", "num_si x user_bits must be at most 32");
    for (unsigned k = 0; k < num_si_; ++k) s.ifs.streams.push_back({"s_axis" + std::to_string(k), false, si_bytes_, true});
    s.ifs.streams.push_back({"m_axis", true, num_si_ * si_bytes_, true});
  }
  void build(IpBuild& b) override {
    std::vector<AxisFifo*> in;
    for (unsigned k = 0; k < num_si_; ++k) in.push_back(b.stream("s_axis" + std::to_string(k)));
    m_ = std::make_unique<CoreModule<AxisCombiner>>(b.instance.c_str(), in, b.stream("m_axis"), user_bits_);
    b.dom->engine().add(&m_->core);
  }
  void register_stats(StatsRegistry& reg, const std::string& prefix) const override {
    m_->core.register_stats(reg, prefix);
  }
  sc_core::sc_module* module() override { return m_.get(); }

 private:
  unsigned num_si_ = 2, si_bytes_ = 1, user_bits_ = 1;
  std::unique_ptr<CoreModule<AxisCombiner>> m_;
};

}  // namespace

std::unique_ptr<IpBlock> make_axis_combiner_block() { return std::make_unique<AxisCombinerBlock>(); }

}  // namespace bd
}  // namespace zvp
