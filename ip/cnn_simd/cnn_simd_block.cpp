// The SIMD CNN accelerator and the AXI4-Stream glue of Figure 5.12 as block-design IPs:
//  - cnn_simd: the AXI4-Lite slave, the interrupt output "interrupt", the streams
//    s_axis_ifmap (T_M*16 bit), s_axis_kernel (64 bit) and m_axis_ofmap (T_N*16 bit);
//  - axis_combiner: s_axis_0 .. s_axis_<inputs-1> (in_bits each) -> m_axis (inputs x in_bits);
//  - axis_splitter (AXIS Broadcaster with a TDATA remap): s_axis (outputs x out_bits) ->
//    m_axis_0 .. m_axis_<outputs-1>.
// Parameters: [<params>] of read_cnn_simd_config (defaults: the XC7Z020 system), and
// inputs / in_bits, outputs / out_bits of the glue.
#include <memory>
#include <stdexcept>

#include "ip/cnn_simd/cnn_simd.h"
#include "ip/cnn_simd/cnn_stream_glue.h"
#include "platform/design/accel_block.h"

namespace zvp {
namespace bd {
namespace {

// Reads "<key>" (a count) and "<bits_key>" (a width) from the block's sections.
void read_glue(IpSetup& s, const char* key, const char* bits_key, unsigned& n, unsigned& bits) {
  for (const auto& sec : s.sections) {
    n = static_cast<unsigned>(s.cfg.get_int(sec + "." + key, n, 1, 16, std::string("number of narrow streams")));
    bits = static_cast<unsigned>(s.cfg.get_int(sec + "." + bits_key, bits, 8, 512, "width of each narrow stream, bits"));
    if (bits % 8) s.cfg.fail(sec + "." + bits_key, "must be a multiple of 8");
  }
}

// Stateless glue: a Tickable in its clock's engine, without an sc_module of its own.
template <typename Glue, bool kCombine>
class GlueBlock final : public IpBlock {
 public:
  void configure(IpSetup& s) override {
    read_glue(s, kCombine ? "inputs" : "outputs", kCombine ? "in_bits" : "out_bits", n_, bits_);
    const unsigned w = bits_ / 8;
    s.ifs.streams.push_back({kCombine ? "m_axis" : "s_axis", kCombine, n_ * w, true});
    for (unsigned i = 0; i < n_; ++i)
      s.ifs.streams.push_back({(kCombine ? "s_axis_" : "m_axis_") + std::to_string(i), !kCombine, w, true});
  }
  void build(IpBuild& b) override {
    std::vector<AxisFifo*> narrow;
    for (unsigned i = 0; i < n_; ++i) narrow.push_back(b.stream((kCombine ? "s_axis_" : "m_axis_") + std::to_string(i)));
    AxisFifo& wide = *b.stream(kCombine ? "m_axis" : "s_axis");
    if constexpr (kCombine) glue_ = std::make_unique<Glue>(narrow, wide);
    else glue_ = std::make_unique<Glue>(wide, narrow);
    b.dom->engine().add(glue_.get());
  }
  InitiatorSocket& master(const std::string&) override { throw std::logic_error("stream glue has no AXI master"); }
  void register_stats(StatsRegistry& reg, const std::string& prefix) const override {
    glue_->register_stats(reg, prefix);
  }
  sc_core::sc_module* module() override { return nullptr; }

 private:
  unsigned n_ = 4, bits_ = 32;
  std::unique_ptr<Glue> glue_;
};

}  // namespace

std::unique_ptr<IpBlock> make_cnn_simd_block() {
  return std::make_unique<AccelBlock<CnnSimd, CnnSimdConfig>>(
      "cnn_simd", CnnSimdConfig::xc7z020(),
      [](Config& c, const std::string& s, const CnnSimdConfig& d) { return read_cnn_simd_config(c, s, d); },
      [](const CnnSimdConfig& c) {
        return std::vector<StreamPortDecl>{{"s_axis_ifmap", false, c.t_m * 2, true},
                                           {"s_axis_kernel", false, 8, true},
                                           {"m_axis_ofmap", true, c.t_n * 2, true}};
      });
}
std::unique_ptr<IpBlock> make_cnn_axis_combiner_block() { return std::make_unique<GlueBlock<CnnAxisCombiner, true>>(); }
std::unique_ptr<IpBlock> make_cnn_axis_splitter_block() { return std::make_unique<GlueBlock<CnnAxisSplitter, false>>(); }

}  // namespace bd
}  // namespace zvp
