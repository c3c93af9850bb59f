// SystemC shell of the stereo Disparity computation block (thesis section 3.3.1): the
// cycle-stepped StereoCore in a PL clock domain (clk_op), S_AXI_LITE as a TLM target and the
// frame-done interrupt driving an IRQ_F2P line. The three AXI4-Stream interfaces
// (s_axis_left, s_axis_right, m_axis) are FIFOs of the domain's engine, given by the system.
#pragma once
#include <string>

#include <systemc>

#include "ip/stereo/stereo_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] keys (wt, w, dmin, dmax, pl, width, height, max_width, diss_int_bits,
// diss_frac_bits) into a StereoCoreConfig and validates it.
StereoCoreConfig read_stereo_config(Config& cfg, const std::string& section,
                                    const StereoCoreConfig& defaults = StereoCoreConfig());

class Stereo final : public sc_core::sc_module {
 public:
  Stereo(sc_core::sc_module_name name, ClockDomain& dom, const StereoCoreConfig& cfg,
         AxisFifo& s_axis_left, AxisFifo& s_axis_right, AxisFifo& m_axis);

  StereoCore core;
  RegTarget s_axi_lite;

  void connect_irq(sc_core::sc_signal<bool>* interrupt);
  // Per-cycle signals for the VCD (only with tracing on).
  void trace(sc_core::sc_trace_file* tf, const std::string& prefix);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
  sc_core::sc_signal<bool> busy_sig_{"busy"};
  sc_core::sc_signal<uint32_t> frames_sig_{"frames"};
};

}  // namespace zvp
