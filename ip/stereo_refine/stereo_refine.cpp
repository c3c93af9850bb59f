#include "ip/stereo_refine/stereo_refine.h"

#include <stdexcept>

#include "platform/sc/config_read.h"
#include "platform/sim/config.h"

namespace zvp {

StereoRefineConfig read_stereo_refine_config(Config& c, const std::string& s,
                                             const StereoRefineConfig& d) {
  StereoRefineConfig x = d;
  x.row_slots = static_cast<unsigned>(
      c.get_int(s + ".row_slots", x.row_slots, 6, 64, "disparity rows held (median + in flight)"));
  return validated(x, s);
}

StereoRefine::StereoRefine(sc_core::sc_module_name name, ClockDomain& dom,
                           const StereoRefineConfig& cfg, AxisFifo& in, AxisFifo& out)
    : sc_module(name),
      core(cfg, in, out),
      s_axi_lite("s_axi_lite", core.regs(), &dom, dom.period() * 2.0) {
  dom.engine().add(&core);
}

}  // namespace zvp
