#include "axis.h"

#include <bitset>
#include <stdexcept>

#include "stats.h"

namespace zvp {

AxisFifo::AxisFifo(std::string name, unsigned width_bytes, unsigned depth)
    : name_(std::move(name)), width_bytes_(width_bytes), depth_(depth) {
  if (width_bytes_ < 1 || width_bytes_ > 64)
    throw std::invalid_argument("stream '" + name_ + "': TDATA width " +
                                std::to_string(width_bytes_) + " bytes, accepted 1..64");
  if (depth_ < 1)
    throw std::invalid_argument("stream '" + name_ + "': depth 0, accepted >= 1");
}

bool AxisFifo::try_push(const AxisBeat& b) {
  if (!can_push()) {
    if (!stalled_) ++stall_cycles;
    stalled_ = true;
    return false;
  }
  q_.push_back(b);
  pushed_ = true;
  return true;
}

bool AxisFifo::try_pop(AxisBeat& b) {
  pop_wanted_ = true;
  if (!can_pop()) {
    if (!starved_ && !popped_) ++starve_cycles;
    starved_ = true;
    return false;
  }
  b = q_.front();
  q_.pop_front();
  popped_ = true;
  ++beats;
  uint64_t k = b.keep;
  if (width_bytes_ < 64) k &= (1ull << width_bytes_) - 1;
  bytes += std::bitset<64>(k).count();
  return true;
}

void AxisFifo::commit() {
  tvalid_ = visible_ > 0;
  tready_ = pop_wanted_;
  if (popped_) {
    --count_;
    --visible_;
  }
  if (pushed_) ++count_;
  visible_ = count_;
  if (count_ > max_occupancy) max_occupancy = count_;
  if (!q_.empty()) {
    tlast_ = q_.front().last;
    tuser_ = q_.front().user;
  }
  pushed_ = popped_ = stalled_ = starved_ = pop_wanted_ = false;
}

void AxisFifo::register_stats(StatsRegistry& reg, const std::string& prefix) const {
  reg.counter(prefix + ".beats", &beats, "beats", "beats transferred to the consumer");
  reg.counter(prefix + ".bytes", &bytes, "B", "bytes transferred (TKEEP)");
  reg.counter(prefix + ".stall_cycles", &stall_cycles, "cycles",
              "cycles the producer was blocked by a full FIFO");
  reg.counter(prefix + ".starve_cycles", &starve_cycles, "cycles",
              "cycles the consumer waited on an empty FIFO");
  reg.counter(prefix + ".max_occupancy", &max_occupancy, "beats", "highest FIFO occupancy");
}

}  // namespace zvp
