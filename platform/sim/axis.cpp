#include "axis.h"

#include <stdexcept>

#include "cycle_engine.h"
#include "stats.h"

namespace zvp {

AxisFifo::AxisFifo(std::string name, unsigned width_bytes, unsigned depth)
    : name_(std::move(name)), width_bytes_(width_bytes), depth_(depth) {
  if (width_bytes_ < 1 || width_bytes_ > 64)
    throw std::invalid_argument("stream '" + name_ + "': TDATA width " +
                                std::to_string(width_bytes_) + " bytes, accepted 1..64");
  if (depth_ < 1)
    throw std::invalid_argument("stream '" + name_ + "': depth 0, accepted >= 1");
  q_.resize(depth_);
  full_keep_ = width_bytes_ >= 64 ? ~0ull : (1ull << width_bytes_) - 1;
}

void AxisFifo::commit_slow() {
  // One beat in or one beat out (the interface signals are already settled by commit()).
  if (popped_) --count_;
  else ++count_;
  visible_ = count_;
  if (count_ > max_occupancy) max_occupancy = count_;
  if (watch_) watch_(count_);
  if (waiter_) {
    waiter_->wake();
    waiter_ = nullptr;
  }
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
