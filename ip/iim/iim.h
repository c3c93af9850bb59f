// SystemC shell of the integral-image accelerator (thesis Figure 3.20): the IimCore in a clock
// domain, S_AXI_LITE (CTRL/IER/ISR/WIDTH/HEIGHT ... of iim_regs.h) as a TLM target and the DONE
// interrupt driving a PS IRQ_F2P line. The streams (s_axis 64 bit, m_axis[0..3] 64 bit) are
// FIFOs of the domain's engine, given by the system that instantiates it.
#pragma once
#include <array>
#include <memory>
#include <string>

#include <systemc>

#include "ip/iim/iim_core.h"
#include "ip/iim/iim_stream_io.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

// Reads [section] keys (width, height, max_width, max_height, out_bits, allow_narrow_output)
// into an IimConfig and validates it (ConfigError naming the key, value and what is accepted).
IimConfig read_iim_config(Config& cfg, const std::string& section,
                          const IimConfig& defaults = IimConfig());

class Iim final : public sc_core::sc_module {
 public:
  Iim(sc_core::sc_module_name name, ClockDomain& dom, const IimConfig& cfg, AxisFifo& s_axis,
      const std::array<AxisFifo*, IimCore::kRows>& m_axis);

  IimCore core;
  RegTarget s_axi_lite;

  // Drives the DONE interrupt (irq = ISR & IER) onto a PS line, e.g. ZynqPs::irq_f2p[n].
  void connect_irq(sc_core::sc_signal<bool>* irq);
  // Signals for the VCD (driven every cycle while tracing).
  void trace(sc_core::sc_trace_file* tf, const std::string& prefix);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  ClockDomain& dom_;
  AxisFifo& in_;
  std::array<AxisFifo*, IimCore::kRows> out_;
  sc_core::sc_signal<bool> busy_sig_{"busy"};
  sc_core::sc_signal<bool> s_tvalid_{"s_axis_tvalid"}, s_tready_{"s_axis_tready"};
  sc_core::sc_signal<bool> s_tlast_{"s_axis_tlast"};
  sc_core::sc_vector<sc_core::sc_signal<bool>> m_tvalid_{"m_axis_tvalid", IimCore::kRows};
  sc_core::sc_vector<sc_core::sc_signal<bool>> m_tlast_{"m_axis_tlast", IimCore::kRows};
  bool traced_ = false;
};

// The test bench of the accelerator alone (block type iim_stream_tb): a source driving the
// frame's beats at one per cycle and four row sinks taking one beat per cycle each.
class IimStreamTb final : public sc_core::sc_module {
 public:
  explicit IimStreamTb(sc_core::sc_module_name n) : sc_module(n) {}
  std::unique_ptr<VectorSource> src;
  std::array<std::unique_ptr<IimRowSink>, IimCore::kRows> sinks;
};

}  // namespace zvp
