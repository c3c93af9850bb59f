#include "ip/video/video.h"

#include "platform/sc/config_read.h"
#include "platform/sim/config.h"

namespace zvp {

CameraConfig read_camera_config(Config& c, const std::string& s, const CameraConfig& d) {
  CameraConfig x = d;
  const UnsignedKeys u(c, s);
  x.width = u("width", x.width, 2, 4096, "active pixels per line");
  x.height = u("height", x.height, 1, 4096, "active lines per frame");
  x.h_blank = u("h_blank", x.h_blank, 0, 65536, "blank pixel clocks after each line");
  x.v_blank = u("v_blank", x.v_blank, 0, 4096, "blank lines after each frame");
  x.frames = u("frames", x.frames, 0, 1000000, "frames to send (0 = forever)");
  x.pattern = u("pattern", x.pattern, 0, 1, "synthetic content: 0 ramp, 1 bars");
  return validated(x, s);
}

VideoOutConfig read_video_out_config(Config& c, const std::string& s, const VideoOutConfig& d) {
  VideoOutConfig x = d;
  const UnsignedKeys u(c, s);
  x.h_active = u("h_active", x.h_active, 1, 4096, "active pixels per line");
  x.h_fp = u("h_fp", x.h_fp, 0, 4096, "horizontal front porch");
  x.h_sync = u("h_sync", x.h_sync, 1, 4096, "horizontal sync");
  x.h_bp = u("h_bp", x.h_bp, 0, 4096, "horizontal back porch");
  x.v_active = u("v_active", x.v_active, 1, 4096, "active lines per frame");
  x.v_fp = u("v_fp", x.v_fp, 0, 4096, "vertical front porch");
  x.v_sync = u("v_sync", x.v_sync, 1, 4096, "vertical sync");
  x.v_bp = u("v_bp", x.v_bp, 0, 4096, "vertical back porch");
  return validated(x, s);
}

AxiIic::AxiIic(sc_core::sc_module_name name, ClockDomain& dom)
    : sc_module(name), s_axi_lite("s_axi_lite", core.regs(), &dom, dom.period() * 2.0) {}

}  // namespace zvp
