// AXI4-Stream glue of the CNN system of Figure 5.12 (thesis section 5.3.1), cycle-stepped:
//  - CnnAxisCombiner: N narrow streams -> one stream N times as wide (Xilinx AXIS Combiner): a
//    beat leaves when every input has one and the output has room; input i becomes bytes
//    [i*w, (i+1)*w) of the output. TLAST/TUSER of input 0.
//  - CnnAxisSplitter: one wide stream -> N narrow streams (AXIS Broadcaster with a TDATA remap,
//    output i = bytes [i*w, (i+1)*w)): a beat is taken when every output has room.
// Both are registered by their output FIFO (one beat per cycle, one cycle of latency) and
// hold no state besides it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {

class StatsRegistry;

class CnnAxisCombiner final : public Tickable {
 public:
  CnnAxisCombiner(std::vector<AxisFifo*> in, AxisFifo& out);
  void tick(uint64_t cycle) override;
  bool idle() const override { return true; }  // no state of its own
  uint64_t beats = 0;
  uint64_t wait_cycles = 0;   // some inputs had a beat, another did not (skew between DMAs)
  uint64_t stall_cycles = 0;  // all inputs ready, output full
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  std::vector<AxisFifo*> in_;
  AxisFifo& out_;
  unsigned w_;
};

class CnnAxisSplitter final : public Tickable {
 public:
  CnnAxisSplitter(AxisFifo& in, std::vector<AxisFifo*> out);
  void tick(uint64_t cycle) override;
  bool idle() const override { return true; }
  uint64_t beats = 0;
  uint64_t stall_cycles = 0;  // a beat waiting and some output full
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  AxisFifo& in_;
  std::vector<AxisFifo*> out_;
  unsigned w_;
};

}  // namespace zvp
