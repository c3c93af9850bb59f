// The processing system as PL masters and the firmware see it: DDR controller, S_AXI_HP0..3
// and S_AXI_ACP slave ports, with the Zynq-7000 or Zynq UltraScale+ defaults of
// [platform] family. Every parameter can be changed in the config.
#pragma once
#include <memory>
#include <string>

#include <systemc>

#include "platform/ps7/axi_slave_port.h"
#include "platform/ps7/ddr_controller.h"
#include "platform/ps7/gp_interconnect.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {

class Config;
class StatsRegistry;

// The programmable logic's resources, as the device config gives them ([device]; 0 = not
// given): the budget an accelerator's DSPs and block RAM are checked against.
struct DeviceParams {
  std::string part;
  unsigned dsp_slices = 0;
  unsigned bram36 = 0;  // 36 Kb block RAMs
  void read(Config& cfg);  // [device] part, dsp_slices, bram36
};

struct ZynqParams {
  std::string family = "zynq7000";  // or "zynqmp"
  DeviceParams device;
  CpuParams cpu;
  GpParams gp0;
  DdrParams ddr;
  SlavePortParams hp[4];
  SlavePortParams acp;
  void read(Config& cfg);
};

class ZynqPs final : public sc_core::sc_module {
 public:
  ZynqPs(sc_core::sc_module_name name, const ZynqParams& p);

  DdrController ddr;
  sc_core::sc_vector<AxiSlavePort> s_axi_hp;
  AxiSlavePort s_axi_acp;
  Ps7Cpu cpu;
  GpInterconnect m_axi_gp0;
  // IRQ_F2P[15:0]: PL interrupt lines into the GIC (IDs 61-68 and 84-91).
  sc_core::sc_vector<sc_core::sc_signal<bool>> irq_f2p;
  static unsigned gic_id(unsigned f2p) { return f2p < 8 ? 61 + f2p : 84 + (f2p - 8); }

  static constexpr uint64_t kGp0Base = 0x40000000, kGp1Base = 0x80000000;

  const ZynqParams& params() const { return p_; }
  // A PS slave port by its design name: hp0..hp3 or acp.
  const SlavePortParams& port_params(const std::string& port) const;
  static unsigned port_index(const std::string& port);  // hp0..hp3 -> 0..3, acp -> 4
  static constexpr unsigned kPlSlavePorts = 5;             // hp0..hp3, acp
  // The PL-facing slave port of index port_index(): its statistics and parameters.
  const AxiSlavePort& slave_port(unsigned i) const { return i < 4 ? s_axi_hp[i] : s_axi_acp; }
  static std::string port_title(const std::string& port);  // "S_AXI_HP0" ...
  // Lower bound of the request-to-response time through HP port i (or the ACP for i = 4).
  sc_core::sc_time min_latency(unsigned port, unsigned bytes) const;
  // Minimum time from the DDR controller's decision on a burst to its completion at the PL
  // side of HP port i (ACP for i = 4): the clock domains' sync horizon.
  sc_core::sc_time lookahead(unsigned port) const;

  // Makes `dom` safe for register accesses from the CPU (see ClockDomain::set_input_horizon).
  // `own_bounds` false: the CPU's plain bound (every interrupt wait and register access stops
  // the domain near the kernel's time), the reference the tighter one is tested against.
  void attach_domain(class ClockDomain& dom, bool own_bounds = true);

  void register_stats(StatsRegistry& reg) const;
  void trace(sc_core::sc_trace_file* tf);

 private:
  ZynqParams p_;
};

}  // namespace zvp
