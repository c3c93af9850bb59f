// What an IP type offers the block-design builder (platform/design/builder.h).
//
// An IP block is elaborated in two steps:
//  1. configure(): the block reads its parameters (the config section the design names, plus
//     whatever the system provides as arguments) and declares its interfaces: AXI4 masters,
//     the AXI4-Lite slave, interrupt outputs and AXI4-Stream ports with their widths. The
//     builder checks the design against these declarations before anything is built.
//  2. build(): the model is constructed in its clock domain with its streams resolved.
// Afterwards the builder binds the masters to the PS ports, maps the slave in the GP0 window,
// connects the interrupts and registers the statistics under "ips.<instance>".
//
// An IP type is registered with the builder in one place: platform/design/ip_catalog.cpp.
#pragma once
#include <any>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>

#include "platform/ps7/zynq_ps.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/trace_probes.h"
#include "platform/sim/config.h"

namespace zvp {

class RegTarget;
class StatsRegistry;

namespace bd {

using InitiatorSocket =
    tlm::tlm_initiator_socket<32, tlm::tlm_base_protocol_types, 1, sc_core::SC_ONE_OR_MORE_BOUND>;

struct StreamPortDecl {
  std::string name;       // e.g. "m_axis_mm2s"
  bool output = false;    // master (the block produces beats) or slave
  unsigned width_bytes = 1;
  bool required = true;   // a required port must be connected
};

// The interfaces one instance has, declared by configure().
struct IpInterfaces {
  std::vector<std::string> masters;  // AXI4 master interfaces, e.g. "m_axi_mm2s"
  bool slave = false;                // an AXI4-Lite register slave (mapped in GP0)
  uint64_t slave_range = 0x10000;    // its address window size
  std::vector<std::string> irqs;     // interrupt outputs, e.g. "s2mm_introut"
  std::vector<StreamPortDecl> streams;
  bool cycle_stepped = true;         // runs in its clock's ClockDomain
  // Longest burst its masters issue and the key that sets it: checked against the PS port.
  unsigned max_burst_beats = 0;
  std::string burst_key;
  // Address regions fixed by its parameters (key, base, bytes): checked against the window
  // the port forwards and the DRAM size.
  struct Region {
    std::string key;
    uint64_t base, bytes;
  };
  std::vector<Region> regions;
  // A free-running counter the firmware measures intervals with (0: none), the key that sets
  // its width: an interval the design declares (System::declare_interval) must not wrap it.
  unsigned counter_bits = 0;
  std::string counter_key;
};

// What configure() sees.
class IpSetup {
 public:
  IpSetup(Config& cfg, const std::string& instance, const std::vector<std::string>& sections,
          const ZynqParams& zp, double clock_mhz, const SlavePortParams* port,
          const std::map<std::string, std::any>& args)
      : cfg(cfg), instance(instance), sections(sections), zp(zp), clock_mhz(clock_mhz),
        port(port), master_data_bits(port ? port->data_bits : 0), args_(args) {}
  Config& cfg;
  const std::string& instance;  // instance name
  // Config sections of its parameters, read in order (a later one overrides an earlier one:
  // e.g. "dma dma_left", the parameters shared by the system's DMAs, then this one's).
  const std::vector<std::string>& sections;
  const std::string& section() const { return sections.back(); }
  const ZynqParams& zp;
  double clock_mhz;             // the clock it runs on
  const SlavePortParams* port;  // the PS port its masters connect to (bd.<inst>.m_axi), or null
  unsigned master_data_bits;    // data width of the PS port its masters connect to (0: none)
  IpInterfaces ifs;             // to be filled
  // A value the system provides for this instance (e.g. a frame size, a lookup table).
  template <typename T>
  const T* arg(const std::string& name) const {
    auto it = args_.find(name);
    return it == args_.end() ? nullptr : std::any_cast<T>(&it->second);
  }
  // The key of parameter `param`: in the last of its sections that gives it, else the first
  // (e.g. "dma.max_burst_beats", shared by the system's DMAs, unless this one overrides it).
  std::string key_of(const std::string& param) const {
    std::string sec = sections.front();
    for (const auto& x : sections)
      if (cfg.has_value(x + "." + param)) sec = x;
    return sec + "." + param;
  }
  // Fails with a ConfigError naming the instance's parameter key.
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    cfg.fail(section() + "." + key, why);
  }

 private:
  const std::map<std::string, std::any>& args_;
};

// What build() sees: the clock domain and the streams.
class IpBuild {
 public:
  IpBuild(const std::string& instance, ClockDomain* dom, double clock_mhz, int master_id,
          std::function<AxisFifo*(const std::string&)> stream)
      : instance(instance), dom(dom), clock_mhz(clock_mhz), master_id(master_id),
        stream_(std::move(stream)) {}
  const std::string& instance;
  ClockDomain* dom;  // the instance's clock domain (cycle-stepped blocks)
  double clock_mhz;
  int master_id;     // id of its first AXI master on the DDR controller's statistics
  // The FIFO connected to a declared stream port (nullptr when an optional port is open).
  AxisFifo* stream(const std::string& port) const { return stream_(port); }

 private:
  std::function<AxisFifo*(const std::string&)> stream_;
};

class IpBlock {
 public:
  virtual ~IpBlock() = default;
  virtual void configure(IpSetup& s) = 0;
  virtual void build(IpBuild& b) = 0;
  // The socket of a declared master interface (a block without masters keeps this one).
  virtual InitiatorSocket& master(const std::string& name) {
    throw std::logic_error("IP block has no AXI master " + name);
  }
  // Bounds the sync horizon of a master's completions (see TlmMasterPort::set_lookahead).
  virtual void set_lookahead(const std::string& /*master*/, sc_core::sc_time /*t*/) {}
  // The PS slave port a master is bound to when it is the port's only master.
  virtual void set_ps_port(const std::string& /*master*/, AxiSlavePort& /*port*/) {}
  virtual RegTarget* slave() { return nullptr; }
  // Called once with every connected interrupt output (declared name -> IRQ_F2P line).
  virtual void connect_irqs(const std::map<std::string, sc_core::sc_signal<bool>*>& /*lines*/) {}
  virtual void register_stats(StatsRegistry& /*reg*/, const std::string& /*prefix*/) const {}
  virtual void trace(sc_core::sc_trace_file* /*tf*/, const std::string& /*prefix*/) {}
  // Its state machines (the IP's phase, each DMA channel), for the timeline and the VCD; read
  // only when one of them records.
  virtual std::vector<StateProbe> probes() { return {}; }
  // The model object (for typed access from the system: System::ip<T>()).
  virtual sc_core::sc_module* module() = 0;
  // The run's lower bound of simulated time this block needs (0: none), for the watchdog.
  virtual double time_bound_ms() const { return 0; }
  // The parameters the IP's Xilinx standalone driver reads from xparameters.h (the Vivado
  // names without C_, e.g. INCLUDE_SG) and the driver's name (e.g. AXIDMA, empty: none). The
  // builder defines XPAR_<INSTANCE>_<NAME>, the canonical XPAR_<DRIVER>_<n>_<NAME> (n the
  // instance's DEVICE_ID) and XPAR_X<DRIVER>_NUM_INSTANCES.
  virtual std::string driver_name() const { return ""; }
  virtual std::vector<std::pair<std::string, uint64_t>> driver_params() const { return {}; }
};

using IpFactory = std::function<std::unique_ptr<IpBlock>()>;

}  // namespace bd
}  // namespace zvp
