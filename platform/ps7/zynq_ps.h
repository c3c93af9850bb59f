// The processing system as PL masters and the firmware see it: DDR controller, S_AXI_HP0..3
// and S_AXI_ACP slave ports, with the Zynq-7000 or Zynq UltraScale+ defaults of
// [platform] family. Every parameter can be changed in the config.
#pragma once
#include <memory>
#include <string>

#include <systemc>

#include "platform/ps7/axi_slave_port.h"
#include "platform/ps7/ddr_controller.h"

namespace zvp {

class Config;
class StatsRegistry;

struct ZynqParams {
  std::string family = "zynq7000";  // or "zynqmp"
  double cpu_mhz = 666.667;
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

  const ZynqParams& params() const { return p_; }
  // Lower bound of the request-to-response time through HP port i (or the ACP for i = 4).
  sc_core::sc_time min_latency(unsigned port, unsigned bytes) const;

  void register_stats(StatsRegistry& reg) const;
  void trace(sc_core::sc_trace_file* tf);

 private:
  ZynqParams p_;
};

}  // namespace zvp
