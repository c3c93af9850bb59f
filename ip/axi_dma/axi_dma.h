// SystemC shell of the AXI DMA: the core in a clock domain, M_AXI_MM2S and M_AXI_S2MM as TLM
// initiator sockets, S_AXI_LITE as a TLM target, mm2s_introut / s2mm_introut driving IRQ lines.
#pragma once
#include <string>

#include <systemc>

#include "ip/axi_dma/axi_dma_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] keys into an AxiDmaConfig (and validates it).
AxiDmaConfig read_axi_dma_config(Config& cfg, const std::string& section,
                                 const AxiDmaConfig& defaults = AxiDmaConfig());

class AxiDma final : public sc_core::sc_module {
 public:
  // The streams live in `dom`'s engine; either may be nullptr when its channel is excluded.
  AxiDma(sc_core::sc_module_name name, ClockDomain& dom, const AxiDmaConfig& cfg,
         AxisFifo* m_axis_mm2s, AxisFifo* s_axis_s2mm, int master_id = -1);

  TlmMasterPort& m_axi_mm2s;
  TlmMasterPort& m_axi_s2mm;
  AxiDmaCore core;
  RegTarget s_axi_lite;

  // Drives the interrupt outputs onto PS lines (e.g. ZynqPs::irq_f2p[n]).
  void connect_irq(sc_core::sc_signal<bool>* mm2s_introut, sc_core::sc_signal<bool>* s2mm_introut);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
};

}  // namespace zvp
