// SystemC shell of the AXI CDMA (simple mode): the core in a clock domain, M_AXI as a TLM
// initiator socket, S_AXI_LITE as a TLM target, cdma_introut driving an IRQ line.
#pragma once
#include <string>
#include <systemc>

#include "ip/axi_cdma/axi_cdma_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] keys into an AxiCdmaConfig (and validates it).
AxiCdmaConfig read_axi_cdma_config(Config& cfg, const std::string& section,
                                   const AxiCdmaConfig& defaults = AxiCdmaConfig());

class AxiCdma final : public sc_core::sc_module {
 public:
  AxiCdma(sc_core::sc_module_name name, ClockDomain& dom, const AxiCdmaConfig& cfg,
          int master_id = -1);

  TlmMasterPort& m_axi;
  AxiCdmaCore core;
  RegTarget s_axi_lite;

  // Drives cdma_introut onto a PS line (e.g. ZynqPs::irq_f2p[n]).
  void connect_irq(sc_core::sc_signal<bool>* cdma_introut);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
};

}  // namespace zvp
