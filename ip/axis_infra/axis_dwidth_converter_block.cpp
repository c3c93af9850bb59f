// The AXI4-Stream Data Width Converter (PG085) as a block-design IP (type
// axis_dwidth_converter): s_axis of s_tdata_num_bytes, m_axis of m_tdata_num_bytes (an
// integer ratio either way), in its clock domain. Model: AxisWidthConverter (axis_infra_core.h).
#include <memory>

#include "ip/axis_infra/axis_infra_core.h"
#include "platform/design/ip_block.h"
#include "platform/sim/stats.h"

namespace zvp {
namespace bd {
namespace {

// The instance as the design sees it (System::ip<AxisDwidthConverter>()).
class AxisDwidthConverter final : public sc_core::sc_module {
 public:
  AxisDwidthConverter(sc_core::sc_module_name name, AxisFifo* in, AxisFifo* out)
      : sc_core::sc_module(name), conv(in, out) {}
  AxisWidthConverter conv;
};

class AxisDwidthConverterBlock final : public IpBlock {
 public:
  void configure(IpSetup& s) override {
    for (const auto& sec : s.sections) {
      s_bytes_ = static_cast<unsigned>(s.cfg.get_int(sec + ".s_tdata_num_bytes", s_bytes_, 1, 64,
                                                     "S_TDATA_NUM_BYTES: input stream width, bytes"));
      m_bytes_ = static_cast<unsigned>(s.cfg.get_int(sec + ".m_tdata_num_bytes", m_bytes_, 1, 64,
                                                     "M_TDATA_NUM_BYTES: output stream width, bytes"));
    }
    if (s_bytes_ % m_bytes_ && m_bytes_ % s_bytes_)
      s.fail("m_tdata_num_bytes", std::to_string(m_bytes_) + " bytes out of " + std::to_string(s_bytes_) +
                                      " in: accepted an integer ratio either way");
    s.ifs.streams = {{"s_axis", false, s_bytes_, true}, {"m_axis", true, m_bytes_, true}};
  }
  void build(IpBuild& b) override {
    ip_ = std::make_unique<AxisDwidthConverter>(b.instance.c_str(), b.stream("s_axis"), b.stream("m_axis"));
    b.dom->engine().add(&ip_->conv);
  }
  InitiatorSocket& master(const std::string&) override {
    throw std::logic_error("axis_dwidth_converter has no AXI master");
  }
  void register_stats(StatsRegistry& reg, const std::string& prefix) const override {
    ip_->conv.register_stats(reg, prefix);
  }
  sc_core::sc_module* module() override { return ip_.get(); }

 private:
  unsigned s_bytes_ = 4, m_bytes_ = 4;
  std::unique_ptr<AxisDwidthConverter> ip_;
};

}  // namespace

std::unique_ptr<IpBlock> make_axis_dwidth_converter_block() {
  return std::make_unique<AxisDwidthConverterBlock>();
}

}  // namespace bd
}  // namespace zvp
