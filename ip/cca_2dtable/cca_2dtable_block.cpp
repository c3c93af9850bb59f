// The 2D-table CCA as a block-design IP (type cca_2dtable): the AXI4-Lite slave, its
// completion interrupt `interrupt`, the labeling streams s_axis (binary pixel, 1 byte) and
// m_axis (label, pixel: 2 bytes), and the Slice's streams s_axis_slice / m_axis_slice (2 bytes).
// Parameters: read_cca2d_config().
#include <memory>

#include "ip/cca_2dtable/cca_2dtable.h"
#include "platform/design/lite_irq_block.h"

namespace zvp {
namespace bd {
namespace {

class Cca2dTableBlock final : public LiteIrqBlock<Cca2dTableIp> {
 public:
  void configure(IpSetup& s) override {
    for (const auto& sec : s.sections) cfg_ = read_cca2d_config(s.cfg, sec, cfg_);
    declare(s);
    s.ifs.streams = {{"s_axis", false, 1, true},
                     {"m_axis", true, 2, true},
                     {"s_axis_slice", false, 2, true},
                     {"m_axis_slice", true, 2, true}};
  }
  void build(IpBuild& b) override {
    shell_ = std::make_unique<Cca2dTableIp>(b.instance.c_str(), *b.dom, cfg_, *b.stream("s_axis"),
                                            *b.stream("m_axis"), *b.stream("s_axis_slice"),
                                            *b.stream("m_axis_slice"));
  }

 private:
  Cca2dConfig cfg_;
};

}  // namespace

std::unique_ptr<IpBlock> make_cca_2dtable_block() { return std::make_unique<Cca2dTableBlock>(); }

}  // namespace bd
}  // namespace zvp
