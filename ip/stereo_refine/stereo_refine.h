// SystemC shell of the hardware refinement core: StereoRefineCore in a PL clock domain with
// S_AXI_LITE as a TLM target. s_axis (raw disparities) and m_axis (refined disparities) are
// FIFOs of the domain's engine, given by the system.
#pragma once
#include <string>

#include <systemc>

#include "ip/stereo_refine/stereo_refine_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

StereoRefineConfig read_stereo_refine_config(Config& cfg, const std::string& section,
                                             const StereoRefineConfig& defaults);

class StereoRefine final : public sc_core::sc_module {
 public:
  StereoRefine(sc_core::sc_module_name name, ClockDomain& dom, const StereoRefineConfig& cfg,
               AxisFifo& s_axis, AxisFifo& m_axis);

  StereoRefineCore core;
  RegTarget s_axi_lite;

  void register_stats(StatsRegistry& reg, const std::string& prefix) const {
    core.register_stats(reg, prefix);
  }
};

}  // namespace zvp
