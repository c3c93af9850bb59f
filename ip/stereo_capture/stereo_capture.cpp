#include "ip/stereo_capture/stereo_capture.h"

#include <stdexcept>

#include "platform/sc/config_read.h"
#include "platform/sim/config.h"

namespace zvp {

StereoCaptureConfig read_stereo_capture_config(Config& c, const std::string& s,
                                               const StereoCaptureConfig& d) {
  StereoCaptureConfig x = d;
  x.width = static_cast<unsigned>(c.get_int(s + ".width", x.width, 1, 8192, "pixels per line"));
  x.height = static_cast<unsigned>(c.get_int(s + ".height", x.height, 1, 8192, "lines per frame"));
  return validated(x, s);
}

StereoCapture::StereoCapture(sc_core::sc_module_name name, ClockDomain& dom,
                             const StereoCaptureConfig& cfg, AxisFifo& s_axis, AxisFifo& m_axis)
    : sc_module(name), core(cfg, s_axis, m_axis), dom_(dom) {
  dom.engine().add(&core);
}

void StereoCapture::trace(sc_core::sc_trace_file* tf, const std::string& p) {
  sc_core::sc_trace(tf, frames_sig_, p + ".frames");
  dom_.add_trace_hook([this] { frames_sig_.write(static_cast<uint32_t>(core.frames)); });
}

void StereoCapture::register_stats(StatsRegistry& reg, const std::string& prefix) const {
  core.register_stats(reg, prefix);
}

}  // namespace zvp
