// A system as a block design: the config describes the hardware the way a Vivado block design
// does, and System elaborates it (the PS, one clock domain per PL clock, every IP instance,
// the AXI interconnect in front of each PS slave port, the GP0 address map, the IRQ_F2P lines
// and the AXI4-Stream connections). Scenarios build their hardware only through it.
//
// Keys (see README "How to change the architecture"):
//   [bd]              instances = a b c ...   IP instances, in elaboration order
//                     streams = s t ...       AXI4-Stream connections
//                     clocks = pl ...         PL clocks
//   [bd.clock.<c>]    mhz                     its frequency (the HP port it drives follows it)
//   [bd.<inst>]       type                    IP type (platform/design/ip_catalog.cpp)
//                     clock                   the PL clock it runs on
//                     params                  config section of its parameters (default: <inst>)
//                     base                    AXI4-Lite base address in the GP0 window
//                     m_axi                   PS slave port of every AXI master: hp0..hp3, acp
//                     <master interface>      that master's port, when it differs
//                     <interrupt output>      its IRQ_F2P line, 0..15
//                     <stream port>           the stream it is connected to
//   [bd.stream.<s>]   depth                   FIFO depth in beats (default: the system's)
//                     cdc                     true: an asynchronous FIFO between two clocks
//                     sync_stages             its synchroniser stages
// A description the builder cannot elaborate is bad input: a ConfigError naming the instance
// and key (unknown IP type, a port the device does not have, overlapping address windows, an
// IRQ line used twice, a stream with one end open or of two widths, two clocks on one stream
// or one port without a converter). So is a design that cannot work: a master's bursts longer
// than its port takes (checked as it is read), a buffer outside its ports' windows or the DRAM,
// two of the system's buffers that overlap, a counter that wraps within an interval the
// firmware measures (checked by check_design() once the system has declared its buffers).
#pragma once
#include <any>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <systemc>

#include "platform/axi/axi_merge.h"
#include "platform/design/ip_block.h"
#include "platform/design/xparameters.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sc/axis_cdc.h"
#include "platform/sc/clock_domain.h"

namespace zvp {

class StatsRegistry;

namespace bd {

// What the system's code gives the builder besides the config.
struct SystemArgs {
  // Design file loaded as defaults under the user's keys (empty: none).
  std::string default_design;
  // Default FIFO depth of a stream without bd.stream.<s>.depth.
  unsigned default_stream_depth = 32;
  // Values for instances: args[instance][name] (frame sizes, lookup tables ...).
  std::map<std::string, std::map<std::string, std::any>> args;
};

// The folder of the shipped designs (scenarios/designs).
std::string designs_dir();

class System {
 public:
  System(Config& cfg, const SystemArgs& args);
  ~System();

  ZynqPs& ps() { return *ps_; }
  const ZynqParams& zynq() const { return zp_; }
  bool has_ip(const std::string& inst) const { return index_.count(inst) != 0; }
  template <typename T>
  T& ip(const std::string& inst) {
    T* t = dynamic_cast<T*>(block(inst).module());
    if (!t) throw std::logic_error("bd::System: instance '" + inst + "' is not of the type asked");
    return *t;
  }
  IpBlock& block(const std::string& inst);
  // Instances of one type, in design order.
  std::vector<std::string> instances_of(const std::string& type) const;
  const std::string& type_of(const std::string& inst) const;
  ClockDomain& domain(const std::string& clock);
  bool has_domain(const std::string& clock) const { return domains_.count(clock) != 0; }
  double clock_mhz(const std::string& clock) const;
  const std::string& clock_of(const std::string& inst) const;
  // The PS port of an instance's master interface ("" when it has none).
  std::string port_of(const std::string& inst, const std::string& master = "") const;
  // The stream's FIFO as its consumer sees it.
  AxisFifo& stream(const std::string& name);
  const XParams& xparams() const { return xp_; }

  void register_stats(StatsRegistry& reg) const;
  // Sets every domain tracing and traces the PS, the IPs, the IRQ lines and every stream's
  // TVALID ("<stream>_tvalid") by their names.
  void trace(sc_core::sc_trace_file* tf);
  // The blocks' bound on the run's simulated time (max of IpBlock::time_bound_ms()).
  double time_bound_ms() const;

  // A buffer [base, base + bytes) in the DRAM that the IP parameters do not place: the
  // firmware's own layout (`key` empty) or a buffer a system's key places (`key`). `what` says
  // what it holds; `masters` name the instances whose AXI masters move it (none: the PS alone).
  void declare_dram_region(const std::string& what, uint64_t base, uint64_t bytes,
                           const std::string& key = "", const std::vector<std::string>& masters = {});
  // The firmware measures intervals of up to `span_s` seconds (`what`) with the free-running
  // counter of instance `timer` (IpInterfaces::counter_bits).
  void declare_interval(const std::string& timer, double span_s, const std::string& what);
  // The key that sets the width of instance `timer`'s counter (e.g. "timer.counter_width_bits").
  const std::string& counter_key(const std::string& timer) const;
  // The design checks, run once when elaboration is over (run_design_checks(), before anything
  // is simulated), over the regions the IP blocks declare (IpInterfaces::regions) and the ones
  // declared above: each region lies in the window of every PS port that moves it, the DRAM
  // (ddr.size_mb) holds them all, no two declared buffers overlap, and no declared interval
  // wraps its counter. Throws ConfigError naming the key (ddr.size_mb: the size needed).
  void check_design();

 private:
  struct Inst;
  struct Stream;
  struct Region {
    std::string what, key;
    std::vector<std::string> masters;
    uint64_t base, bytes;
    bool declared;  // by the system (else by an IP block)
  };
  struct Interval {
    std::string timer, what;
    double span_s;
  };
  void read_design(Config& cfg, const SystemArgs& args);
  void elaborate(Config& cfg);

  ZynqParams zp_;
  std::vector<std::string> clocks_;
  std::map<std::string, double> mhz_;
  std::vector<std::unique_ptr<Inst>> insts_;
  std::map<std::string, size_t> index_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::unique_ptr<ZynqPs> ps_;
  std::map<std::string, std::unique_ptr<ClockDomain>> domains_;
  std::vector<std::string> domain_order_;
  std::vector<std::unique_ptr<AxiMerge>> merges_;
  std::vector<std::unique_ptr<AxisCdc>> cdcs_;
  std::vector<std::pair<unsigned, std::string>> irq_names_;  // IRQ_F2P line, trace name
  std::unique_ptr<sc_core::sc_vector<sc_core::sc_signal<bool>>> stream_tvalid_;  // VCD only
  XParams xp_;
  std::string xp_file_;
  Config* cfg_;
  std::vector<Region> regions_;
  std::vector<Interval> intervals_;
};

}  // namespace bd
}  // namespace zvp
