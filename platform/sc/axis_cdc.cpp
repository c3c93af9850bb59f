#include "axis_cdc.h"

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

using sc_core::sc_time;

class AxisCdc::SrcSide final : public Tickable {
 public:
  explicit SrcSide(AxisCdc& c) : c_(c) {}
  void tick(uint64_t cycle) override {
    if (!c_.in_->can_pop()) return;
    const sc_time t = c_.src_.time_of(cycle);
    if (c_.occupancy_seen_by_src(t) >= c_.depth_) {
      ++c_.full_cycles;
      return;
    }
    AxisBeat b;
    c_.in_->try_pop(b);
    // Written at this edge, seen by the destination after its synchroniser.
    const sc_time vis = t + c_.src_.period() + c_.dst_delay_;
    c_.q_.push_back(Item{b, vis});
    ++c_.pushed_;
    if (c_.watch_) c_.watch_(static_cast<unsigned>(c_.q_.size()), t);
    c_.dst_.wake_at(vis);
  }
  bool idle() const override { return true; }  // its input FIFO keeps the domain awake

 private:
  AxisCdc& c_;
};

class AxisCdc::DstSide final : public Tickable {
 public:
  explicit DstSide(AxisCdc& c) : c_(c) {}
  void tick(uint64_t cycle) override {
    if (c_.q_.empty()) return;
    const sc_time t = c_.dst_.time_of(cycle);
    if (c_.q_.front().visible > t || !c_.out_->can_push()) return;
    c_.out_->try_push(c_.q_.front().b);
    c_.q_.pop_front();
    if (c_.watch_) c_.watch_(static_cast<unsigned>(c_.q_.size()), t);
    c_.pops_.push_back(t + c_.dst_.period() + c_.src_delay_);
    ++c_.beats;
    c_.src_.wake_at(c_.pops_.back());
  }
  bool idle() const override { return c_.q_.empty(); }

 private:
  AxisCdc& c_;
};

AxisCdc::AxisCdc(const std::string& name, ClockDomain& src, ClockDomain& dst, unsigned width_bytes,
                 unsigned depth, unsigned sync_stages)
    : name_(name), src_(src), dst_(dst), depth_(depth) {
  if (depth < 2) throw std::invalid_argument("clock converter '" + name + "': depth " +
                                             std::to_string(depth) + ", accepted >= 2");
  if (&src == &dst) throw std::invalid_argument("clock converter '" + name + "': same domain");
  src_delay_ = src.period() * double(sync_stages);
  dst_delay_ = dst.period() * double(sync_stages);
  in_ = &src.engine().make_fifo(name + ".s_axis", width_bytes, 2);
  out_ = &dst.engine().make_fifo(name + ".m_axis", width_bytes, 2);
  src_side_ = std::make_unique<SrcSide>(*this);
  dst_side_ = std::make_unique<DstSide>(*this);
  src.engine().add(src_side_.get());
  dst.engine().add(dst_side_.get());
  // The destination cannot conclude "empty" beyond what the source has simulated; the source
  // cannot conclude "full" beyond what the destination has simulated.
  dst.add_horizon([this] {
    return q_.empty() ? src_.local_time() + src_.period() + dst_delay_
                      : sc_time(1, sc_core::SC_SEC) + sc_core::sc_time_stamp();
  });
  src.add_horizon([this] {
    return pushed_ - freed_seen_ >= depth_ && pops_.empty()
               ? dst_.local_time() + dst_.period() + src_delay_
               : sc_time(1, sc_core::SC_SEC) + sc_core::sc_time_stamp();
  });
}

unsigned AxisCdc::occupancy_seen_by_src(const sc_time& t) {
  while (!pops_.empty() && pops_.front() <= t) {
    pops_.pop_front();
    ++freed_seen_;
  }
  return static_cast<unsigned>(pushed_ - freed_seen_);
}

void AxisCdc::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".beats", &beats, "beats", "beats through the clock converter");
  reg.counter(p + ".full_cycles", &full_cycles, "cycles", "source cycles the converter was full");
}

}  // namespace zvp
