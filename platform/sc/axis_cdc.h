// AXI4-Stream clock converter between two clock domains (an asynchronous FIFO with
// `sync_stages` synchroniser flops on each pointer), for domains that run ahead of the
// kernel independently (see clock_domain.h).
//
// A beat taken from s_axis() in source cycle c becomes visible to the destination
// sync_stages destination cycles after the source edge that follows c; a slot freed by the
// destination becomes usable by the source sync_stages source cycles later. Each side
// knows the other's past up to the other's local time, so each domain is held back only
// when it needs the other's future: the destination when the FIFO is empty, the source when
// it is full.
#pragma once
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "platform/sc/clock_domain.h"
#include "platform/sim/axis.h"

namespace zvp {

class StatsRegistry;

class AxisCdc {
 public:
  AxisCdc(const std::string& name, ClockDomain& src, ClockDomain& dst, unsigned width_bytes,
          unsigned depth, unsigned sync_stages = 2);

  AxisFifo& s_axis() { return *in_; }   // producer side, in the source domain
  AxisFifo& m_axis() { return *out_; }  // consumer side, in the destination domain
  unsigned depth() const { return depth_; }

  uint64_t beats = 0, full_cycles = 0;
  // Called whenever a beat enters or leaves the asynchronous FIFO, with its occupancy and the
  // time of the edge (the report's time series). It must not change the simulation.
  void set_level_watch(std::function<void(unsigned, const sc_core::sc_time&)> f) { watch_ = std::move(f); }
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  struct Item {
    AxisBeat b;
    sc_core::sc_time visible;
  };
  class SrcSide;
  class DstSide;
  unsigned occupancy_seen_by_src(const sc_core::sc_time& t);

  std::string name_;
  ClockDomain& src_;
  ClockDomain& dst_;
  unsigned depth_;
  sc_core::sc_time src_delay_, dst_delay_;  // pointer synchronisation into each side
  AxisFifo* in_ = nullptr;
  AxisFifo* out_ = nullptr;
  std::deque<Item> q_;                  // beats in the asynchronous FIFO
  std::deque<sc_core::sc_time> pops_;   // when the destination freed slots
  uint64_t pushed_ = 0, freed_seen_ = 0;
  std::unique_ptr<Tickable> src_side_, dst_side_;
  std::function<void(unsigned, const sc_core::sc_time&)> watch_;
};

}  // namespace zvp
