// The one-scan CCA as a block-design IP (type cca_onescan): the AXI4-Lite slave, its
// completion interrupt `interrupt`, the pixel stream s_axis (1 byte) and the record stream
// m_axis (one 32-byte record per beat). Parameters: read_cca_onescan_config().
#include <memory>

#include "ip/cca_onescan/cca_onescan.h"
#include "ip/cca_onescan/cca_onescan_types.h"
#include "platform/design/lite_irq_block.h"

namespace zvp {
namespace bd {
namespace {

class CcaOneScanBlock final : public LiteIrqBlock<CcaOneScan> {
 public:
  void configure(IpSetup& s) override {
    for (const auto& sec : s.sections) cfg_ = read_cca_onescan_config(s.cfg, sec, cfg_);
    declare(s);
    s.ifs.streams = {{"s_axis", false, 1, true}, {"m_axis", true, kCcaRecordBytes, true}};
  }
  void build(IpBuild& b) override {
    shell_ = std::make_unique<CcaOneScan>(b.instance.c_str(), *b.dom, cfg_, *b.stream("s_axis"),
                                          *b.stream("m_axis"));
  }

 private:
  CcaOneScanConfig cfg_;
};

}  // namespace

std::unique_ptr<IpBlock> make_cca_onescan_block() { return std::make_unique<CcaOneScanBlock>(); }

}  // namespace bd
}  // namespace zvp
