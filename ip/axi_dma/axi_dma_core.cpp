// AXI DMA v7.1, Direct Register Mode (Xilinx PG021), cycle-stepped. The thesis systems (stereo,
// IIM, CCA, CNN) all feed their accelerators through this IP; see README.md.
//
// Register semantics follow PG021: DMASR.Halted resets to 1; DMACR.RS=1 starts the channel
// (Halted -> 0); a non-zero LENGTH write while running starts one transfer; LENGTH writes while
// halted have no effect; IOC/Dly/Err_Irq are write-1-to-clear; an error latches DMAIntErr /
// DMASlvErr / DMADecErr, clears RS and halts the channel once its bursts in flight returned;
// only a soft reset (DMACR.Reset, which resets both channels) clears the error bits.
#include "axi_dma_core.h"

#include <cstdio>

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

using namespace axi_dma;

namespace {
bool pow2(unsigned v) { return v != 0 && (v & (v - 1)) == 0; }
[[noreturn]] void bad(const std::string& key, unsigned v, const std::string& accepted) {
  throw std::invalid_argument("axi_dma: " + key + " = " + std::to_string(v) + ", accepted " +
                              accepted);
}
}  // namespace

void AxiDmaConfig::validate() const {
  if (!pow2(mm_width_bits) || mm_width_bits < 32 || mm_width_bits > 1024)
    bad("mm_width_bits", mm_width_bits, "32, 64, 128, 256, 512, 1024");
  for (unsigned w : {mm2s_stream_bits, s2mm_stream_bits}) {
    if (!pow2(w) || w < 8 || w > 512)
      bad("stream width bits", w, "8, 16, ... 512");
    if (w > mm_width_bits)
      bad("stream width bits", w, "<= mm_width_bits (" + std::to_string(mm_width_bits) + ")");
  }
  if (!pow2(max_burst_beats) || max_burst_beats < 2 || max_burst_beats > 256)
    bad("max_burst_beats", max_burst_beats, "2, 4, 8, 16, 32, 64, 128, 256");
  if (length_width_bits < 8 || length_width_bits > 26)
    bad("length_width_bits", length_width_bits, "8..26");
  if (addr_width_bits < 32 || addr_width_bits > 64)
    bad("addr_width_bits", addr_width_bits, "32..64");
  if (max_outstanding < 1 || max_outstanding > 64)
    bad("max_outstanding", max_outstanding, "1..64");
  if (fifo_bytes < max_burst_beats * (mm_width_bits / 8))
    bad("fifo_bytes", fifo_bytes,
        ">= max_burst_beats x mm width = " +
            std::to_string(max_burst_beats * (mm_width_bits / 8)));
  if (!include_mm2s && !include_s2mm) bad("include_mm2s + include_s2mm", 0, "at least one");
}

AxiDmaCore::AxiDmaCore(const AxiDmaConfig& cfg, BusMasterIf* m_axi_mm2s,
                       BusMasterIf* m_axi_s2mm, AxisFifo* m_axis_mm2s, AxisFifo* s_axis_s2mm)
    : cfg_(cfg), bus_mm2s_(m_axi_mm2s), bus_s2mm_(m_axi_s2mm) {
  cfg_.validate();
  mm2s_ = Chan{kMm2sDmacr, kMm2sDmasr, kMm2sSa, kMm2sSaMsb, kMm2sLength};
  s2mm_ = Chan{kS2mmDmacr, kS2mmDmasr, kS2mmDa, kS2mmDaMsb, kS2mmLength};
  mm2s_.present = cfg_.include_mm2s;
  s2mm_.present = cfg_.include_s2mm;
  if (mm2s_.present && (!m_axi_mm2s || !m_axis_mm2s))
    throw std::invalid_argument("axi_dma: MM2S included but its bus or stream is null");
  if (s2mm_.present && (!m_axi_s2mm || !s_axis_s2mm))
    throw std::invalid_argument("axi_dma: S2MM included but its bus or stream is null");
  MoverConfig mc;
  mc.mm_bytes = cfg_.mm_width_bits / 8;
  mc.max_burst_beats = cfg_.max_burst_beats;
  mc.max_outstanding = cfg_.max_outstanding;
  mc.fifo_bytes = cfg_.fifo_bytes;
  if (mm2s_.present) {
    if (m_axis_mm2s->width_bytes() != cfg_.mm2s_stream_bits / 8)
      throw std::invalid_argument("axi_dma: m_axis_mm2s width " +
                                  std::to_string(m_axis_mm2s->width_bytes()) +
                                  " bytes differs from mm2s_stream_bits / 8");
    mc.stream_bytes = cfg_.mm2s_stream_bits / 8;
    mc.validate("axi_dma mm2s");
    mm2s_mover_.configure(mc, m_axi_mm2s, m_axis_mm2s);
  }
  if (s2mm_.present) {
    if (s_axis_s2mm->width_bytes() != cfg_.s2mm_stream_bits / 8)
      throw std::invalid_argument("axi_dma: s_axis_s2mm width " +
                                  std::to_string(s_axis_s2mm->width_bytes()) +
                                  " bytes differs from s2mm_stream_bits / 8");
    mc.stream_bytes = cfg_.s2mm_stream_bits / 8;
    mc.axi_id = 1;
    mc.validate("axi_dma s2mm");
    s2mm_mover_.configure(mc, m_axi_s2mm, s_axis_s2mm);
  }
  build_regs();
}

void AxiDmaCore::build_regs() {
  const uint32_t len_mask =
      cfg_.length_width_bits >= 32 ? ~0u : ((1u << cfg_.length_width_bits) - 1);
  const uint32_t cr_rw = kCrRs | kCrReset | kCrKeyhole | kCrCyclicBd | kCrIrqEnAll |
                         (0xFFu << kCrIrqThresholdShift) | (0xFFu << kCrIrqDelayShift);
  for (Chan* c : {&mm2s_, &s2mm_}) {
    if (!c->present) continue;
    const std::string n = c == &mm2s_ ? "MM2S_" : "S2MM_";
    RegDef cr{n + "DMACR", kCrResetValue, cr_rw, 0, nullptr, nullptr};
    cr.on_write = [this, c](uint32_t stored, uint32_t) { on_cr_write(*c, stored); };
    regs_.add(c->cr, cr);
    regs_.add(c->sr, RegDef{n + "DMASR", kSrResetValue, 0, kSrIrqAll, nullptr, nullptr});
    regs_.add(c->addr, RegDef{n + (c == &mm2s_ ? "SA" : "DA"), 0, ~0u, 0, nullptr, nullptr});
    if (cfg_.addr_width_bits > 32) {
      const uint32_t hi = cfg_.addr_width_bits >= 64 ? ~0u
                                                     : ((1u << (cfg_.addr_width_bits - 32)) - 1);
      regs_.add(c->addr_msb,
                RegDef{n + (c == &mm2s_ ? "SA_MSB" : "DA_MSB"), 0, hi, 0, nullptr, nullptr});
    }
    RegDef len{n + "LENGTH", 0, len_mask, 0, nullptr, nullptr};
    len.on_write = [this, c](uint32_t stored, uint32_t) { on_len_write(*c, stored); };
    regs_.add(c->len, len);
  }
}

bool AxiDmaCore::introut(const Chan& c) const {
  if (!c.present) return false;
  // IOC_Irq/Dly_Irq/Err_Irq sit on the same bit positions as their enables.
  return (regs_.get(c.sr) & regs_.get(c.cr) & kSrIrqAll) != 0;
}

std::string AxiDmaCore::probe_args(bool s2mm) const {
  const Chan& c = s2mm ? s2mm_ : mm2s_;
  char b[96];
  std::snprintf(b, sizeof b, "{\"addr\":\"0x%08llx\",\"bytes\":%u,\"n\":%llu}",
                static_cast<unsigned long long>(address(c)), regs_.get(c.len),
                static_cast<unsigned long long>((s2mm ? s2mm_transfers : mm2s_transfers) + 1));
  return b;
}

uint64_t AxiDmaCore::address(const Chan& c) const {
  uint64_t a = regs_.get(c.addr);
  if (cfg_.addr_width_bits > 32) a |= uint64_t(regs_.get(c.addr_msb)) << 32;
  return a;
}

void AxiDmaCore::on_cr_write(Chan& c, uint32_t stored) {
  wake();  // a sleeping core sees the write in the cycle it takes effect
  if (stored & kCrReset) {
    // A soft reset of either channel resets the whole core, gracefully (tick() waits for the
    // bursts in flight before the registers return to their reset values).
    reset_pending_ = true;
    regs_.set_bits(mm2s_.cr, mm2s_.present ? kCrReset : 0);
    if (s2mm_.present) regs_.set_bits(s2mm_.cr, kCrReset);
    return;
  }
  const bool rs = stored & kCrRs;
  if (rs && c.st == State::Halted) {
    if (regs_.get(c.sr) & kSrErrAll) {
      regs_.clear_bits(c.cr, kCrRs);  // a latched error keeps the channel halted until reset
      return;
    }
    c.st = State::Running;
    regs_.clear_bits(c.sr, kSrHalted);
  } else if (!rs && c.st == State::Running) {
    c.st = State::Stopping;
    c.start_pending = false;
    c.busy = false;
    if (&c == &mm2s_) mm2s_mover_.abort();
    else s2mm_mover_.abort();
  }
}

void AxiDmaCore::on_len_write(Chan& c, uint32_t stored) {
  wake();
  // PG021: writing LENGTH while halted has no effect on DMA operations; writing it during a
  // transfer is not a supported use and is ignored here as well.
  if (c.st != State::Running || c.busy || c.start_pending || stored == 0) return;
  c.start_pending = true;
}

void AxiDmaCore::raise_error(Chan& c, uint32_t err_bit) {
  ++errors;
  regs_.set_bits(c.sr, err_bit | kSrErrIrq);
  regs_.clear_bits(c.sr, kSrIdle);
  regs_.clear_bits(c.cr, kCrRs);
  c.busy = false;
  c.start_pending = false;
  c.st = State::Stopping;
  if (&c == &mm2s_) mm2s_mover_.abort();
  else s2mm_mover_.abort();
}

void AxiDmaCore::finish_stop(Chan& c, bool quiet) {
  if (c.st == State::Stopping && quiet) {
    c.st = State::Halted;
    regs_.set_bits(c.sr, kSrHalted);
  }
}

static uint32_t resp_bit(BusResp r) {
  return r == BusResp::DecErr ? kSrDmaDecErr : kSrDmaSlvErr;
}

void AxiDmaCore::step_mm2s(uint64_t cycle) {
  Chan& c = mm2s_;
  if (c.start_pending) {
    c.start_pending = false;
    const uint64_t a = address(c);
    if (!cfg_.dre && (a % (cfg_.mm_width_bits / 8)) != 0) {
      raise_error(c, kSrDmaIntErr);  // SA must be aligned to the memory-map width without DRE
    } else {
      regs_.clear_bits(c.sr, kSrIdle);
      Mm2sMover::Cmd cmd;
      cmd.addr = a;
      cmd.len = regs_.get(c.len);
      cmd.tlast = true;
      mm2s_mover_.push_cmd(cmd);
      c.busy = true;
    }
  }
  mm2s_mover_.step(cycle);
  if (c.busy) {
    ++mm2s_busy_cycles;
    if (mm2s_mover_.error != BusResp::Okay) {
      const BusResp e = mm2s_mover_.error;
      mm2s_mover_.clear_error();
      raise_error(c, resp_bit(e));
    } else if (mm2s_mover_.cmds_done != mm2s_seen_) {
      mm2s_seen_ = mm2s_mover_.cmds_done;
      c.busy = false;
      ++mm2s_transfers;
      mm2s_last_done_cycle = cycle;
      regs_.set_bits(c.sr, kSrIocIrq | kSrIdle);
    }
  }
  finish_stop(c, mm2s_mover_.outstanding() == 0);
}

void AxiDmaCore::step_s2mm(uint64_t cycle) {
  Chan& c = s2mm_;
  if (c.start_pending) {
    c.start_pending = false;
    const uint64_t a = address(c);
    if (!cfg_.dre && (a % (cfg_.mm_width_bits / 8)) != 0) {
      raise_error(c, kSrDmaIntErr);
    } else {
      regs_.clear_bits(c.sr, kSrIdle);
      S2mmMover::Cmd cmd;
      cmd.addr = a;
      cmd.len = regs_.get(c.len);
      s2mm_mover_.push_cmd(cmd);
      c.busy = true;
    }
  }
  s2mm_mover_.step(cycle);
  if (c.busy) {
    ++s2mm_busy_cycles;
    S2mmMover::Status st;
    if (s2mm_mover_.error != BusResp::Okay) {
      const BusResp e = s2mm_mover_.error;
      s2mm_mover_.clear_error();
      raise_error(c, resp_bit(e));
    } else if (s2mm_mover_.pop_status(st)) {
      regs_.set(c.len, st.bytes);  // bytes actually written, up to TLAST
      if (st.overflow) {
        // The packet did not fit the buffer (PG021: LENGTH must cover the largest packet).
        raise_error(c, kSrDmaIntErr);
      } else {
        c.busy = false;
        ++s2mm_transfers;
        s2mm_last_done_cycle = cycle;
        regs_.set_bits(c.sr, kSrIocIrq | kSrIdle);
      }
    }
  }
  finish_stop(c, s2mm_mover_.outstanding() == 0);
}

void AxiDmaCore::do_reset() {
  regs_.reset();
  for (Chan* c : {&mm2s_, &s2mm_}) {
    c->st = State::Halted;
    c->busy = c->start_pending = false;
  }
  if (mm2s_.present) {
    mm2s_mover_.abort();
    mm2s_mover_.clear_error();
    mm2s_seen_ = mm2s_mover_.cmds_done;
  }
  if (s2mm_.present) {
    s2mm_mover_.abort();
    s2mm_mover_.clear_error();
  }
  reset_pending_ = false;
}

void AxiDmaCore::settle_nap(Nap& n, bool s2mm, uint64_t cycle) {
  const uint64_t k = cycle - n.from;
  n.from = cycle;
  if (k == 0) return;
  napped_cycles += k;
  if (s2mm) {
    s2mm_mover_.count_starving(k);
    if (n.busy) s2mm_busy_cycles += k;
  } else {
    mm2s_mover_.count_blocked(k, n.burst_waits);
    if (n.busy) mm2s_busy_cycles += k;
  }
}

void AxiDmaCore::settle(uint64_t cycle) {
  if (mm2s_nap_.on) settle_nap(mm2s_nap_, false, cycle);
  if (s2mm_nap_.on) settle_nap(s2mm_nap_, true, cycle);
}

void AxiDmaCore::end_nap(Nap& n, bool s2mm, uint64_t cycle) {
  settle_nap(n, s2mm, cycle);
  n.on = false;
}

void AxiDmaCore::maybe_nap(uint64_t cycle) {
  if (!dormancy_allowed() || reset_pending_) return;
  const uint64_t v = regs_.version();
  if (mm2s_.present && !mm2s_nap_.on && mm2s_.st == State::Running && !mm2s_.start_pending &&
      mm2s_mover_.blocked()) {
    mm2s_nap_ = Nap{true, mm2s_mover_.blocked_burst_waits(), mm2s_.busy, cycle + 1, v};
  }
  if (s2mm_.present && !s2mm_nap_.on && s2mm_.st == State::Running && !s2mm_.start_pending &&
      s2mm_mover_.starving()) {
    s2mm_nap_ = Nap{true, false, s2mm_.busy, cycle + 1, v};
  }
  if (mm2s_nap_.on) mm2s_nap_.version = v;
  if (s2mm_nap_.on) s2mm_nap_.version = v;
  // The whole core sleeps when no channel would do anything but count.
  auto quiet = [](const Chan& c, bool napping, bool active) {
    return !c.present || napping ||
           (!active && !c.busy && !c.start_pending && c.st != State::Stopping);
  };
  if (quiet(mm2s_, mm2s_nap_.on, mm2s_.present && mm2s_mover_.active()) &&
      quiet(s2mm_, s2mm_nap_.on, s2mm_.present && s2mm_mover_.active()) &&
      (mm2s_nap_.on || s2mm_nap_.on)) {
    if (mm2s_nap_.on) mm2s_mover_.stream()->wake_on_change(this);
    if (s2mm_nap_.on) s2mm_mover_.stream()->wake_on_change(this);
    fall_asleep();
    ++sleeps;
  }
}

void AxiDmaCore::tick(uint64_t cycle) {
  if (mm2s_.present) drain_responses(bus_mm2s_, cycle);
  if (s2mm_.present && (!mm2s_.present || bus_s2mm_ != bus_mm2s_))
    drain_responses(bus_s2mm_, cycle);
  if (reset_pending_) {
    settle(cycle);
    mm2s_nap_.on = s2mm_nap_.on = false;
    if (mm2s_.present) mm2s_mover_.abort();
    if (s2mm_.present) s2mm_mover_.abort();
    if ((!mm2s_.present || mm2s_mover_.outstanding() == 0) &&
        (!s2mm_.present || s2mm_mover_.outstanding() == 0))
      do_reset();
    return;
  }
  // A channel blocked in this cycle may begin a nap; one napping on may let the core sleep
  // unless the other one works.
  bool blocked = false, napping = false, working = false;
  if (mm2s_.present) {
    if (mm2s_nap_.on && nap_over(mm2s_nap_, false)) end_nap(mm2s_nap_, false, cycle);
    if (!mm2s_nap_.on) {
      step_mm2s(cycle);
      if (mm2s_mover_.stalled_now()) blocked = true;
      else working = mm2s_mover_.active();
    } else {
      napping = true;
    }
  }
  if (s2mm_.present) {
    if (s2mm_nap_.on && nap_over(s2mm_nap_, true)) end_nap(s2mm_nap_, true, cycle);
    if (!s2mm_nap_.on) {
      step_s2mm(cycle);
      if (s2mm_mover_.starved_now()) blocked = true;
      else working |= s2mm_mover_.active();
    } else {
      napping = true;
    }
  }
  if (blocked || (napping && !working)) maybe_nap(cycle);
}

bool AxiDmaCore::idle() const {
  if (reset_pending_) return false;
  auto busy = [](const Chan& c) {
    return c.present && (c.busy || c.start_pending || c.st == State::Stopping);
  };
  return !busy(mm2s_) && !busy(s2mm_);
}

void AxiDmaCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  if (mm2s_.present) {
    reg.counter(p + ".mm2s.transfers", &mm2s_transfers, "transfers", "MM2S transfers completed");
    reg.counter(p + ".mm2s.channel_busy_cycles", &mm2s_busy_cycles, "cycles",
                "cycles from the start of an MM2S transfer to its completion");
    mm2s_mover_.register_stats(reg, p + ".mm2s");
  }
  if (s2mm_.present) {
    reg.counter(p + ".s2mm.transfers", &s2mm_transfers, "transfers", "S2MM transfers completed");
    reg.counter(p + ".s2mm.channel_busy_cycles", &s2mm_busy_cycles, "cycles",
                "cycles from the start of an S2MM transfer to its completion");
    s2mm_mover_.register_stats(reg, p + ".s2mm");
  }
  reg.counter(p + ".errors", &errors, "errors", "DMA errors latched (internal, slave, decode)");
}

}  // namespace zvp
