// SystemC shell of the hardware rectification core: StereoRectCore in a PL clock domain with
// S_AXI_LITE as a TLM target. s_axis (raw luma) and m_axis (rectified luma) are FIFOs of the
// domain's engine, given by the system.
#pragma once
#include <string>

#include <systemc>

#include "ip/stereo_rect/stereo_rect_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

StereoRectConfig read_stereo_rect_config(Config& cfg, const std::string& section,
                                         const StereoRectConfig& defaults = StereoRectConfig());

class StereoRect final : public sc_core::sc_module {
 public:
  StereoRect(sc_core::sc_module_name name, ClockDomain& dom, const StereoRectConfig& cfg,
             RectifyLut map, AxisFifo& s_axis, AxisFifo& m_axis);

  StereoRectCore core;
  RegTarget s_axi_lite;

  void register_stats(StatsRegistry& reg, const std::string& prefix) const {
    core.register_stats(reg, prefix);
  }
};

}  // namespace zvp
