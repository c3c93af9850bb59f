#include "ip/cca_onescan/cca_onescan.h"

#include "platform/sc/config_read.h"
#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

CcaOneScanConfig read_cca_onescan_config(Config& c, const std::string& s,
                                         const CcaOneScanConfig& d) {
  CcaOneScanConfig x = d;
  const UnsignedKeys u(c, s);
  x.max_width = u("max_width", x.max_width, 2, 16384, "line buffer size (synthesis maximum width)");
  x.max_height = u("max_height", x.max_height, 1, 16384, "synthesis maximum height");
  x.width = u("width", x.width, 2, 16384, "frame width m (WIDTH reset value)");
  x.height = u("height", x.height, 1, 16384, "frame height n (HEIGHT reset value)");
  x.n_labels = u("n_labels", x.n_labels, 4, 65536,
                 "N_L, Translator LUT / Features Table depth: a power of two (thesis: 64, 128, 256)");
  x.bbox = c.get_bool(s + ".bbox", x.bbox, "bounding boxes in the Features Table");
  x.centroid = c.get_bool(s + ".centroid", x.centroid, "coordinate sums (centroids)");
  return validated(x, s);
}

CcaOneScan::CcaOneScan(sc_core::sc_module_name name, ClockDomain& dom,
                       const CcaOneScanConfig& cfg, AxisFifo& s_axis, AxisFifo& m_axis)
    : sc_module(name),
      core(cfg, s_axis, m_axis),
      s_axi_lite("s_axi_lite", core.regs(), &dom, dom.period() * 2.0),
      dom_(dom) {
  dom.engine().add(&core);
}

void CcaOneScan::connect_irq(sc_core::sc_signal<bool>* irq) {
  if (irq) dom_.add_irq([this] { return core.irq(); }, *irq);
}

void CcaOneScan::trace(sc_core::sc_trace_file* tf, const std::string& p) {
  sc_core::sc_trace(tf, sig_busy_, p + ".busy");
  sc_core::sc_trace(tf, sig_irq_, p + ".irq");
  dom_.add_trace_hook([this] {
    sig_busy_.write(core.busy());
    sig_irq_.write(core.irq());
  });
}

void CcaOneScan::register_stats(StatsRegistry& reg, const std::string& prefix) const {
  core.register_stats(reg, prefix);
}

}  // namespace zvp
