// SystemC shell of the one-scan CCA accelerator (thesis section 4.5, Figure 4.15): the
// cycle-stepped core in a clock domain, S_AXI_LITE as a TLM target, s_axis (pixels) and m_axis
// (32-byte result records) as FIFOs of the domain's engine, and the interrupt on completion.
// With --vcd, BUSY, DONE and the IRQ are driven onto signals every cycle.
#pragma once
#include <string>

#include <systemc>

#include "ip/cca_onescan/cca_onescan_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] max_width, max_height, width, height, n_labels, bbox, centroid into a
// CcaOneScanConfig and validates it (ConfigError naming the key on a bad value).
CcaOneScanConfig read_cca_onescan_config(Config& cfg, const std::string& section,
                                         const CcaOneScanConfig& defaults = CcaOneScanConfig());

class CcaOneScan final : public sc_core::sc_module {
 public:
  CcaOneScan(sc_core::sc_module_name name, ClockDomain& dom, const CcaOneScanConfig& cfg,
             AxisFifo& s_axis, AxisFifo& m_axis);

  CcaOneScanCore core;
  RegTarget s_axi_lite;

  void connect_irq(sc_core::sc_signal<bool>* irq);
  void trace(sc_core::sc_trace_file* tf, const std::string& prefix);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
  sc_core::sc_signal<bool> sig_busy_{"busy"}, sig_irq_{"irq"};
};

}  // namespace zvp
