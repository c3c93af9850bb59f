// AXI4-Stream infrastructure of the thesis systems (PG085 subset convert/combine/broadcast):
// a combiner (N narrow streams -> one wide: beat i of each input side by side), a broadcaster
// (one stream -> N with a TDATA byte slice per output), and a data-width converter (up and
// down by an integer ratio, TKEEP and TLAST handled). Each moves at most one beat per cycle
// per interface, through registered FIFOs (platform/sim/axis.h). The clock converter is
// platform/sc/axis_cdc.h.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {

class StatsRegistry;

// Copies `n` bytes of `src` from byte `from` into `dst` at byte `to` (lane 0 = bytes 0..7).
void axis_copy_bytes(const AxisBeat& src, unsigned from, AxisBeat& dst, unsigned to, unsigned n);

// Combiner: waits until every input has a beat, then emits their concatenation (input k at
// bytes k*in_width ..), TKEEP concatenated, TLAST from input 0 (PG085: "TLAST of slave 0"),
// TUSER concatenated by `user_bits` per input.
class AxisCombiner final : public Tickable {
 public:
  AxisCombiner(std::vector<AxisFifo*> in, AxisFifo* out, unsigned user_bits = 1);
  void tick(uint64_t cycle) override;
  bool idle() const override;
  uint64_t beats = 0, wait_cycles = 0, stall_cycles = 0, tlast_mismatch = 0;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  std::vector<AxisFifo*> in_;
  AxisFifo* out_;
  unsigned w_, user_bits_;
};

// Broadcaster: one beat goes to every output in the same cycle (all must have room); output
// k gets bytes [offset_k, offset_k + width_k) of TDATA/TKEEP. TLAST and TUSER are copied.
class AxisBroadcaster final : public Tickable {
 public:
  AxisBroadcaster(AxisFifo* in, std::vector<AxisFifo*> out, std::vector<unsigned> offsets);
  void tick(uint64_t cycle) override;
  bool idle() const override { return in_->occupancy() == 0; }
  uint64_t beats = 0, stall_cycles = 0;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  AxisFifo* in_;
  std::vector<AxisFifo*> out_;
  std::vector<unsigned> off_;
};

// Width converter, in_width : out_width an integer ratio either way.
// Up: packs `ratio` input beats per output beat, little-endian (first beat in the low bytes);
// a TLAST closes the output beat early with the missing bytes' TKEEP low. TUSER is ORed.
// Down: splits each input beat into `ratio` output beats, skipping trailing slices whose
// TKEEP is all zero; TLAST goes on the last slice emitted.
class AxisWidthConverter final : public Tickable {
 public:
  AxisWidthConverter(AxisFifo* in, AxisFifo* out);
  void tick(uint64_t cycle) override;
  bool idle() const override { return in_->occupancy() == 0 && !have_; }
  uint64_t in_beats = 0, out_beats = 0, stall_cycles = 0, starve_cycles = 0;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  AxisFifo* in_;
  AxisFifo* out_;
  unsigned wi_, wo_;
  bool up_;
  // Up: the output beat being assembled; Down: the input beat being split.
  AxisBeat acc_;
  bool have_ = false;
  unsigned n_ = 0;  // up: input beats packed; down: next slice
  unsigned slices_ = 0;
};

}  // namespace zvp
