// AXI Timer v2.0 (Xilinx PG079), cycle-stepped; used by the firmware to time the thesis phases.
//
// Generate mode, per clock edge with the timer enabled: the counter steps by one; stepping past
// the terminal count (all ones counting up, zero counting down) sets TINT; with ARHT=1 the next
// edge loads TLR, so a period is TLR + 2 cycles counting down and MAX - TLR + 2 counting up
// (the PG079 interval formulas); with ARHT=0 the counter holds the wrapped value and stops.
// LOAD=1 keeps loading TLR into TCR. In cascade mode (TCSR0.CASC) TCR1:TCR0 and TLR1:TLR0 form
// one 64-bit timer controlled by TCSR0 whose events set TCSR0.TINT.
// Capture mode, PWM and the external generate/capture pins are not modelled.
#include "axi_timer_core.h"

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

using namespace axi_timer;

void AxiTimerConfig::validate() const {
  if (counter_width_bits < 8 || counter_width_bits > 32)
    throw std::invalid_argument("axi_timer: counter_width_bits = " +
                                std::to_string(counter_width_bits) + ", accepted 8..32");
}

AxiTimerCore::AxiTimerCore(const AxiTimerConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  max_ = cfg_.counter_width_bits == 32 ? ~0u : ((1u << cfg_.counter_width_bits) - 1);
  for (unsigned t = 0; t < (cfg_.enable_timer1 ? 2u : 1u); ++t) {
    const uint32_t base = t * kTimer1Offset;
    RegDef cs{t ? "TCSR1" : "TCSR0", 0, t ? kTcsr1Writable : kTcsr0Writable, kTint, nullptr,
              nullptr};
    cs.on_write = [this, t](uint32_t stored, uint32_t written) {
      settle_all();
      // ENALL is one bit seen in both TCSRs.
      const uint32_t other = t ? kTcsr0 : kTcsr1;
      if (regs_.has(other)) {
        if (written & kEnall) regs_.set_bits(other, kEnall);
        else regs_.clear_bits(other, kEnall);
      }
      if (!(stored & kEnt) && !(stored & kEnall)) held_[t] = false;
      if (stored & kLoad) held_[t] = false;
      if (t == 0 && !cfg_.enable_timer1) regs_.clear_bits(kTcsr0, kCasc);
    };
    regs_.add(base + 0x00, cs);
    RegDef lr{t ? "TLR1" : "TLR0", 0, max_, 0, nullptr, nullptr};
    lr.on_write = [this](uint32_t, uint32_t) { settle_all(); };
    regs_.add(base + 0x04, lr);
    RegDef cr{t ? "TCR1" : "TCR0", 0, 0, 0, nullptr, nullptr};
    cr.on_read = [this, t](uint32_t) { return counter(t); };
    regs_.add(base + 0x08, cr);
  }
}

bool AxiTimerCore::enabled(unsigned t) const {
  const uint32_t c = tcsr(t);
  return (c & (kEnt | kEnall)) && !(c & kLoad) && !held_[t];
}

bool AxiTimerCore::irq() const {
  for (unsigned t = 0; t < 2; ++t) {
    const uint32_t c = tcsr(t);
    if ((c & kTint) && (c & kEnit)) return true;
  }
  return false;
}

bool AxiTimerCore::idle() const {
  // A running counter changes every cycle; the engine must not skip it unless it coasts to a
  // terminal count it will be woken for.
  for (unsigned t = 0; t < 2; ++t) {
    if (coast_[t]) {
      if (now_() >= wrap_cycle_[t]) return false;
      continue;
    }
    if ((tcsr(t) & (kEnt | kEnall | kLoad)) || reload_[t]) return false;
  }
  return true;
}

uint64_t AxiTimerCore::next_event() const {
  uint64_t c = kNever;
  for (unsigned t = 0; t < 2; ++t)
    if (coast_[t] && wrap_cycle_[t] < c) c = wrap_cycle_[t];
  return c;
}

uint64_t AxiTimerCore::coasted(unsigned t) const {
  if (!coast_[t]) return 0;
  const uint64_t c = now_();
  return c > base_cycle_[t] ? c - base_cycle_[t] : 0;
}

uint32_t AxiTimerCore::counter(unsigned t) const {
  const uint32_t n = static_cast<uint32_t>(coasted(t));
  return (coast_down_[t] ? tcr_[t] - n : tcr_[t] + n) & max_;
}

void AxiTimerCore::settle(unsigned t, uint64_t cycle) {
  if (!coast_[t]) return;
  const uint64_t n = cycle > base_cycle_[t] ? cycle - base_cycle_[t] : 0;
  const uint32_t n32 = static_cast<uint32_t>(n);
  tcr_[t] = (coast_down_[t] ? tcr_[t] - n32 : tcr_[t] + n32) & max_;
  count_cycles[t] += n;
  coast_[t] = false;
}

void AxiTimerCore::settle_all() {
  // A register write lands before the tick of the cycle now_() names; the counter is brought
  // up to that cycle with the direction it counted in, and ticks normally from there on.
  for (unsigned t = 0; t < 2; ++t)
    if (coast_[t]) settle(t, now_());
}

void AxiTimerCore::maybe_coast(unsigned t, uint64_t next) {
  const uint32_t c = tcsr(t);
  if (!now_ || (c & kLoad) || reload_[t] || !enabled(t)) return;
  coast_down_[t] = (c & kUdt) != 0;
  coast_[t] = true;
  base_cycle_[t] = next;
  // The tick at base + k sees tcr_ +/- k; the wrap is the tick that sees the terminal count.
  wrap_cycle_[t] = next + (coast_down_[t] ? tcr_[t] : max_ - tcr_[t]);
}

void AxiTimerCore::set_tint(unsigned t) {
  regs_.set_bits(t ? kTcsr1 : kTcsr0, kTint);
  ++events[t];
}

void AxiTimerCore::step32(unsigned t) {
  const uint32_t c = tcsr(t);
  const uint32_t tlr = regs_.get(t ? kTlr1 : kTlr0);
  if (c & kLoad) {
    tcr_[t] = tlr;
    reload_[t] = false;
    return;
  }
  if (!enabled(t)) return;
  ++count_cycles[t];
  if (reload_[t]) {
    tcr_[t] = tlr;
    reload_[t] = false;
    return;
  }
  const bool down = c & kUdt;
  const bool wrap = down ? tcr_[t] == 0 : tcr_[t] == max_;
  tcr_[t] = (down ? tcr_[t] - 1 : tcr_[t] + 1) & max_;
  if (!wrap) return;
  if (!(c & kMdt)) set_tint(t);
  if (c & kArht) reload_[t] = true;
  else held_[t] = true;
}

void AxiTimerCore::step64() {
  const uint32_t c = tcsr(0);
  const uint64_t tlr = (uint64_t(regs_.get(kTlr1)) << 32) | regs_.get(kTlr0);
  uint64_t v = (uint64_t(tcr_[1]) << 32) | tcr_[0];
  if (c & kLoad) {
    v = tlr;
    reload_[0] = false;
  } else if (enabled(0)) {
    ++count_cycles[0];
    if (reload_[0]) {
      v = tlr;
      reload_[0] = false;
    } else {
      const bool down = c & kUdt;
      const bool wrap = down ? v == 0 : v == ~0ull;
      v = down ? v - 1 : v + 1;
      if (wrap) {
        if (!(c & kMdt)) set_tint(0);
        if (c & kArht) reload_[0] = true;
        else held_[0] = true;
      }
    }
  }
  tcr_[0] = static_cast<uint32_t>(v);
  tcr_[1] = static_cast<uint32_t>(v >> 32);
}

void AxiTimerCore::tick(uint64_t cycle) {
  if (cfg_.enable_timer1 && (tcsr(0) & kCasc)) {
    step64();
    return;
  }
  for (unsigned t = 0; t < (cfg_.enable_timer1 ? 2u : 1u); ++t) {
    if (coast_[t]) {
      if (cycle < wrap_cycle_[t]) continue;
      settle(t, cycle);
    }
    step32(t);
    maybe_coast(t, cycle + 1);
  }
}

void AxiTimerCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.derived(
      p + ".timer0.count_cycles",
      [this] { return static_cast<double>(count_cycles[0] + coasted(0)); }, "cycles",
      "cycles timer 0 counted");
  reg.counter(p + ".timer0.events", &events[0], "events", "timer 0 terminal-count events");
  reg.derived(
      p + ".timer1.count_cycles",
      [this] { return static_cast<double>(count_cycles[1] + coasted(1)); }, "cycles",
      "cycles timer 1 counted");
  reg.counter(p + ".timer1.events", &events[1], "events", "timer 1 terminal-count events");
}

}  // namespace zvp
