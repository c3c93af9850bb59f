#include "cycle_engine.h"

#include <algorithm>

namespace zvp {

AxisFifo& CycleEngine::make_fifo(const std::string& name, unsigned width_bytes, unsigned depth) {
  owned_.push_back(std::make_unique<AxisFifo>(name, width_bytes, depth));
  fifos_.push_back(owned_.back().get());
  return *owned_.back();
}

void CycleEngine::step() {
  for (Tickable* t : comps_)
    if (!t->asleep_) t->tick(cycle_);
  for (AxisFifo* f : fifos_) f->commit();
  ++cycle_;
}

bool CycleEngine::all_idle() const {
  for (const Tickable* t : comps_)
    if (!t->idle()) return false;
  for (const AxisFifo* f : fifos_)
    if (!f->empty_and_quiet()) return false;
  return true;
}

uint64_t CycleEngine::next_event() const {
  uint64_t c = kNever;
  for (const Tickable* t : comps_) c = std::min(c, t->next_event());
  return c;
}

uint64_t CycleEngine::run_until(const std::function<bool()>& done, uint64_t max_cycles) {
  uint64_t n = 0;
  while (n < max_cycles && !done()) {
    step();
    ++n;
  }
  settle();
  return n;
}

void CycleEngine::set_dormancy(bool on) {
  if (!on) settle();
  dormancy_ = on;
  for (Tickable* t : comps_) {
    t->dormancy_ = on;
    if (!on) t->asleep_ = false;
  }
}

void VectorSource::tick(uint64_t cycle) {
  if (pos_ >= beats_.size() || cycle < start_ || cycle < next_) return;
  if (out_.try_push(beats_[pos_])) {
    ++pos_;
    next_ = cycle + interval_;
  }
}

void VectorSink::tick(uint64_t cycle) {
  if (expect_ != 0 && beats.size() >= expect_) return;
  if (cycle < next_) return;
  AxisBeat b;
  if (in_.try_pop(b)) {
    beats.push_back(b);
    cycles.push_back(cycle);
    next_ = cycle + interval_;
  }
}

}  // namespace zvp
