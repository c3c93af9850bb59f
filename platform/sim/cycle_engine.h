// Cycle-stepped execution of the components of one clock domain, without SystemC.
//
// A component is a Tickable: tick(cycle) is one rising clock edge. The engine ticks every
// component once per cycle in registration order and then commits every stream FIFO, so the
// order of registration never changes the result (FIFOs are registered, see axis.h).
// The SystemC shell (platform/sc/clock_domain.h) runs the same engine inside an SC_THREAD and
// synchronises with the kernel only where it must; unit tests run it directly.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "axis.h"

namespace zvp {

constexpr uint64_t kNever = std::numeric_limits<uint64_t>::max();

class Tickable {
 public:
  virtual ~Tickable() = default;
  virtual void tick(uint64_t cycle) = 0;
  // True when the component has nothing to do until an input arrives (a stream beat, a
  // register write, a bus response). The engine may skip cycles only when every component
  // is idle and no FIFO holds data; idle components are not ticked during the skip.
  virtual bool idle() const { return false; }
  // For an idle component: the earliest cycle it must be ticked again without any input (a
  // timer reaching its terminal count), kNever if none. The engine's owner does not skip it.
  virtual uint64_t next_event() const { return kNever; }

  // Dormancy (a fast path, off unless the engine allows it): a component whose every cycle
  // would only count the same stall or wait cycles until an input changes (a stream FIFO's
  // occupancy, a register write) may fall asleep; the engine then does not tick it until
  // wake(). It counts the cycles it slept in bulk, on its next tick or in settle(), so its
  // counters equal those of the plain path once settled.
  bool asleep() const { return asleep_; }
  void wake() { asleep_ = false; }
  // Brings the counters of the cycles before `cycle` it did not tick up to date (nothing else).
  virtual void settle(uint64_t cycle) { (void)cycle; }
  // Whether it may fall asleep at all (the engine settles only those).
  virtual bool may_nap() const { return false; }
  bool dormancy_allowed() const { return dormancy_; }

 protected:
  void fall_asleep() { asleep_ = true; }

 private:
  friend class CycleEngine;
  bool asleep_ = false;
  bool dormancy_ = false;  // set by the engine
};

class CycleEngine {
 public:
  void add(Tickable* t) {
    comps_.push_back(t);
    t->dormancy_ = dormancy_;
    if (t->may_nap()) nappers_.push_back(t);
  }
  void add(AxisFifo* f) { fifos_.push_back(f); }
  // Creates a FIFO owned by the engine and registers it.
  AxisFifo& make_fifo(const std::string& name, unsigned width_bytes, unsigned depth);

  uint64_t cycle() const { return cycle_; }
  void set_cycle(uint64_t c) { cycle_ = c; }  // fast-forward over idle time

  // One cycle: tick all, commit all.
  void step();
  // Steps until done() is true (checked before each cycle) or max_cycles have run.
  // Returns the cycles stepped.
  uint64_t run_until(const std::function<bool()>& done, uint64_t max_cycles = kNever);
  bool all_idle() const;
  uint64_t next_event() const;  // the earliest next_event() of the components

  const std::vector<AxisFifo*>& fifos() const { return fifos_; }

  // Dormancy (see Tickable): off by default; off, every component is ticked every cycle (the
  // reference the dormancy is tested against). Turning it off wakes every component.
  void set_dormancy(bool on);
  bool dormancy() const { return dormancy_; }
  // Every sleeping component's counters brought up to the current cycle (before anything
  // outside the engine may read them).
  void settle() {
    for (Tickable* t : nappers_) t->settle(cycle_);
  }

 private:
  uint64_t cycle_ = 0;
  std::vector<Tickable*> comps_;
  std::vector<Tickable*> nappers_;  // the components that may fall asleep
  std::vector<AxisFifo*> fifos_;
  bool dormancy_ = false;
  std::vector<std::unique_ptr<AxisFifo>> owned_;
};

// Test and scenario helpers: a stream source fed from a vector, and a sink that accepts one
// beat every `interval` cycles (throttling), both Tickables.
class VectorSource final : public Tickable {
 public:
  VectorSource(AxisFifo& out, std::vector<AxisBeat> beats, unsigned interval = 1,
               uint64_t start_cycle = 0)
      : out_(out), beats_(std::move(beats)), interval_(interval), start_(start_cycle) {}
  void tick(uint64_t cycle) override;
  bool idle() const override { return pos_ >= beats_.size(); }
  bool done() const { return pos_ >= beats_.size(); }
  size_t sent() const { return pos_; }

 private:
  AxisFifo& out_;
  std::vector<AxisBeat> beats_;
  unsigned interval_;
  uint64_t start_;
  size_t pos_ = 0;
  uint64_t next_ = 0;
};

class VectorSink final : public Tickable {
 public:
  explicit VectorSink(AxisFifo& in, unsigned interval = 1, size_t expect = 0)
      : in_(in), interval_(interval), expect_(expect) {}
  void tick(uint64_t cycle) override;
  bool idle() const override { return expect_ != 0 && beats.size() >= expect_; }
  std::vector<AxisBeat> beats;
  std::vector<uint64_t> cycles;  // cycle in which each beat was accepted

 private:
  AxisFifo& in_;
  unsigned interval_;
  size_t expect_;
  uint64_t next_ = 0;
};

}  // namespace zvp
