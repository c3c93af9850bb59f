// SystemC shell of the SIMD CNN accelerator (thesis Figure 5.2 in the system of Figure 5.12):
// the cycle-stepped core in a PL clock domain, S_AXI_LITE as a TLM target (configured over
// M_AXI_GP0), the interrupt output driving an IRQ_F2P line. The streams live in the domain's
// engine: s_axis_ifmap (T_M*16 bit, after the AXIS combiner), s_axis_kernel (64 bit, Store
// Kernels), m_axis_ofmap (T_N*16 bit, before AXIS-Broadcaster1).
#pragma once
#include <string>

#include <systemc>

#include "ip/cnn_simd/cnn_simd_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] keys (t_m, t_n, n_dmac, k_max, fs_max, dsp_budget) and validates them.
CnnSimdConfig read_cnn_simd_config(Config& cfg, const std::string& section,
                                   const CnnSimdConfig& defaults = CnnSimdConfig());

class CnnSimd final : public sc_core::sc_module {
 public:
  CnnSimd(sc_core::sc_module_name name, ClockDomain& dom, const CnnSimdConfig& cfg,
          AxisFifo& s_axis_ifmap, AxisFifo& s_axis_kernel, AxisFifo& m_axis_ofmap);

  CnnSimdCore core;
  RegTarget s_axi_lite;

  void connect_irq(sc_core::sc_signal<bool>* introut);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
};

}  // namespace zvp
