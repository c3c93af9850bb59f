// SystemC shells of the AXI VDMA: the core in a clock domain, M_AXI_MM2S and M_AXI_S2MM as TLM
// initiator sockets, S_AXI_LITE as a TLM target, mm2s_introut / s2mm_introut driving IRQ lines.
// AxiVdmaArray is the four-channel stride variant of the integral-image system (thesis
// Figure 3.23): N VDMAs whose masters share one AXI interconnect towards one HP port, channel
// k reading rows k, k+N, k+2N ... of the same frame.
#pragma once
#include <memory>
#include <string>
#include <systemc>
#include <vector>

#include "ip/axi_vdma/axi_vdma_core.h"
#include "platform/axi/axi_merge.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] keys into an AxiVdmaConfig (and validates it).
AxiVdmaConfig read_axi_vdma_config(Config& cfg, const std::string& section,
                                   const AxiVdmaConfig& defaults = AxiVdmaConfig());

class AxiVdma final : public sc_core::sc_module {
 public:
  // The streams live in `dom`'s engine; either may be nullptr when its channel is excluded.
  AxiVdma(sc_core::sc_module_name name, ClockDomain& dom, const AxiVdmaConfig& cfg,
          AxisFifo* m_axis_mm2s, AxisFifo* s_axis_s2mm, int master_id = -1);

  TlmMasterPort& m_axi_mm2s;
  TlmMasterPort& m_axi_s2mm;
  AxiVdmaCore core;
  RegTarget s_axi_lite;

  // Drives the interrupt outputs onto PS lines (either may be nullptr).
  void connect_irq(sc_core::sc_signal<bool>* mm2s_introut, sc_core::sc_signal<bool>* s2mm_introut);
  // Bounds every master's sync horizon by `t` (see TlmMasterPort::set_lookahead).
  void set_lookahead(sc_core::sc_time t);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
};

// N VDMA instances (each with its own register window and interrupts) behind one N:1
// interconnect: bind m_axi to the HP port. The per-channel streams are given in order; a
// nullptr excludes that direction of that channel.
class AxiVdmaArray final : public sc_core::sc_module {
 public:
  AxiVdmaArray(sc_core::sc_module_name name, ClockDomain& dom, const AxiVdmaConfig& cfg,
               const std::vector<AxisFifo*>& m_axis_mm2s, const std::vector<AxisFifo*>& s_axis_s2mm,
               sc_core::sc_time interconnect_latency = sc_core::SC_ZERO_TIME);

  unsigned size() const { return static_cast<unsigned>(ch_.size()); }
  AxiVdma& operator[](unsigned k) { return *ch_[k]; }
  const AxiVdma& operator[](unsigned k) const { return *ch_[k]; }

  void set_lookahead(sc_core::sc_time t);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  std::vector<std::unique_ptr<AxiVdma>> ch_;

 public:
  AxiMerge merge;
  decltype(merge.m_axi)& m_axi;
};

}  // namespace zvp
