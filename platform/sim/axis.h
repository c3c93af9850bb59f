// AXI4-Stream channel between two cycle-stepped components of one clock domain.
//
// Semantics (a registered FIFO without bypass, as an AXIS data FIFO in RTL):
//  - at most one push and one pop per cycle;
//  - a beat pushed in cycle c is visible to the consumer from cycle c+1;
//  - a slot freed by a pop in cycle c is usable by the producer from cycle c+1;
//  so depth 1 gives half rate and depth >= 2 gives one beat per cycle.
// The channel counts beats, bytes (TKEEP), stall cycles (the producer wanted to push and the
// FIFO was full) and starve cycles (the consumer wanted to pop and the FIFO was empty).
// commit() ends the cycle; the CycleEngine calls it after all components ticked.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace zvp {

class StatsRegistry;
class Tickable;

struct AxisBeat {
  std::array<uint64_t, 8> data{};  // TDATA, up to 512 bits, lane 0 = bits 63..0
  uint64_t keep = ~0ull;           // TKEEP, one bit per byte
  bool last = false;               // TLAST
  uint32_t user = 0;               // TUSER
  uint8_t id = 0;                  // TID
  uint8_t dest = 0;                // TDEST
};

class AxisFifo {
 public:
  // width_bytes: TDATA width (1..64); depth: FIFO slots (>= 1).
  AxisFifo(std::string name, unsigned width_bytes, unsigned depth);

  const std::string& name() const { return name_; }
  unsigned width_bytes() const { return width_bytes_; }
  unsigned depth() const { return depth_; }

  // Producer side.
  bool can_push() const { return !pushed_ && count_ < depth_; }
  // Pushes when there is room and returns true; otherwise counts a stall cycle and returns false.
  bool try_push(const AxisBeat& b) {
    if (!can_push()) {
      note_stall();
      return false;
    }
    push_slot() = b;
    return true;
  }
  // The producer wanted to push and the FIFO was full (what a failed try_push counts).
  void note_stall() {
    if (!stalled_) ++stall_cycles;
    stalled_ = true;
  }
  // In-place push, only when can_push(): the slot the next beat is written to (its previous
  // contents are stale; the caller sets every field it needs).
  AxisBeat& push_slot() {
    unsigned tail = head_ + size_;
    if (tail >= depth_) tail -= depth_;
    ++size_;
    pushed_ = true;
    return q_[tail];
  }

  // Consumer side.
  bool can_pop() const { return !popped_ && visible_ > 0; }
  const AxisBeat& front() const { return q_[head_]; }  // only when can_pop()
  // Pops into b and returns true; otherwise counts a starve cycle and returns false.
  bool try_pop(AxisBeat& b) {
    pop_wanted_ = true;
    if (!can_pop()) {
      if (!starved_ && !popped_) ++starve_cycles;
      starved_ = true;
      return false;
    }
    b = pop_ref();
    return true;
  }
  // The consumer wanted a beat and the FIFO had none to give (what a failed try_pop counts).
  void note_starve() {
    pop_wanted_ = true;
    if (!starved_ && !popped_) ++starve_cycles;
    starved_ = true;
  }
  // In-place pop, only when can_pop(): the popped beat, valid until the next push of this cycle
  // could reuse its slot (read it before pushing into the same FIFO).
  const AxisBeat& pop_ref() {
    pop_wanted_ = true;
    const AxisBeat& b = q_[head_];
    if (++head_ == depth_) head_ = 0;
    --size_;
    popped_ = true;
    ++beats;
    const uint64_t k = b.keep & full_keep_;
    bytes += k == full_keep_ ? width_bytes_ : popcount64(k);
    return b;
  }
  // The consumer looked for a beat but chose not to take one (counts nothing).
  // Only pops whose wish failed count as starve.

  // End of cycle: pushes become visible, pops free their slots.
  void commit() {
    tvalid_ = visible_ > 0;
    tready_ = pop_wanted_;
    stall_last_ = stalled_;
    starve_last_ = starved_;
    // One beat in and one out, or none: the occupancy holds, only the interface signals settle.
    if (pushed_ != popped_) commit_slow();  // the occupancy changes
    pushed_ = popped_ = stalled_ = starved_ = pop_wanted_ = false;
  }

  // Occupancy as seen by the consumer in the current cycle.
  unsigned occupancy() const { return visible_; }
  bool empty_and_quiet() const { return count_ == 0 && !pushed_ && !popped_; }

  // Signals of the consumer-side interface in the last committed cycle (for VCD).
  bool tvalid_last() const { return tvalid_; }
  bool tready_last() const { return tready_; }
  // TLAST/TUSER of the head beat, or while the FIFO is empty of the beat popped last (its slot
  // is the one before the head, untouched until a push fills the head slot).
  bool tlast_last() const { return shown_beat().last; }
  uint32_t tuser_last() const { return shown_beat().user; }
  // Whether the producer was blocked by a full FIFO / the consumer found it empty in the last
  // committed cycle (timeline).
  bool stalled_last() const { return stall_last_; }
  bool starved_last() const { return starve_last_; }

  uint64_t beats = 0;
  uint64_t bytes = 0;
  uint64_t stall_cycles = 0;
  uint64_t starve_cycles = 0;
  uint64_t max_occupancy = 0;

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

  // Dormancy (cycle_engine.h): `t` sleeps until the occupancy changes (a producer blocked by a
  // full FIFO, a consumer by an empty one); the commit that changes it wakes `t`, which is
  // ticked again from the next cycle, the first one the change is visible in.
  void wake_on_change(Tickable* t) { waiter_ = t; }
  // The stall / starve cycles of a sleeping producer / consumer, counted in bulk: n cycles in
  // each of which it would have found the FIFO full / empty (one count per cycle, as
  // note_stall() / note_starve()).
  void add_stall_cycles(uint64_t n) { stall_cycles += n; }
  void add_starve_cycles(uint64_t n) { starve_cycles += n; }

  // Called at the end of every cycle in which the occupancy changed, with the new occupancy
  // (the report's time series). It must not change the simulation.
  void set_level_watch(std::function<void(unsigned)> f) { watch_ = std::move(f); }

 private:
  static unsigned popcount64(uint64_t k) { return static_cast<unsigned>(__builtin_popcountll(k)); }
  void commit_slow();
  const AxisBeat& shown_beat() const { return q_[size_ ? head_ : (head_ ? head_ - 1 : depth_ - 1)]; }
  std::function<void(unsigned)> watch_;
  Tickable* waiter_ = nullptr;
  std::string name_;
  unsigned width_bytes_;
  unsigned depth_;
  std::vector<AxisBeat> q_;  // ring of depth_ slots: held beats plus the one pushed this cycle
  unsigned head_ = 0, size_ = 0;
  uint64_t full_keep_ = 0;   // TKEEP bits of a full beat
  unsigned count_ = 0;    // beats held (committed), the producer's view
  unsigned visible_ = 0;  // beats the consumer may pop this cycle
  bool pushed_ = false;
  bool popped_ = false;
  bool stalled_ = false;
  bool starved_ = false;
  bool pop_wanted_ = false;
  bool tvalid_ = false, tready_ = false;
  bool stall_last_ = false, starve_last_ = false;
};

}  // namespace zvp
