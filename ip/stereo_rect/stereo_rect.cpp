#include "ip/stereo_rect/stereo_rect.h"

#include <stdexcept>

#include "platform/sim/config.h"

namespace zvp {

StereoRectConfig read_stereo_rect_config(Config& c, const std::string& s,
                                         const StereoRectConfig& d) {
  StereoRectConfig x = d;
  x.line_rows = static_cast<unsigned>(
      c.get_int(s + ".line_rows", x.line_rows, 2, 1024, "raw rows in the line buffer"));
  return x;
}

StereoRect::StereoRect(sc_core::sc_module_name name, ClockDomain& dom, const StereoRectConfig& cfg,
                       RectifyLut map, AxisFifo& in, AxisFifo& out)
    : sc_module(name),
      core(cfg, std::move(map), in, out),
      s_axi_lite("s_axi_lite", core.regs(), &dom, dom.period() * 2.0) {
  dom.engine().add(&core);
}

}  // namespace zvp
