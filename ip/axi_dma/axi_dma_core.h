// AXI DMA (PG021) in Direct Register Mode: an MM2S channel (memory -> AXI4-Stream) and an S2MM
// channel (AXI4-Stream -> memory), each with its DMACR/DMASR/address/LENGTH registers, run/stop
// and soft-reset state machine, interrupt output and an AXI DataMover (axi_datamover.h).
// Used by every thesis system to move frames between DDR and the accelerators.
#pragma once
#include <cstdint>
#include <string>

#include "ip/axi_dma/axi_datamover.h"
#include "ip/axi_dma/axi_dma_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/bus_if.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"

namespace zvp {

class StatsRegistry;

struct AxiDmaConfig {
  unsigned mm_width_bits = 64;       // memory-map data width: 32, 64, 128, ... 1024
  unsigned mm2s_stream_bits = 64;    // MM2S TDATA width: 8 .. 512, <= memory-map width
  unsigned s2mm_stream_bits = 64;    // S2MM TDATA width: 8 .. 512, <= memory-map width
  unsigned max_burst_beats = 16;     // 2 .. 256 (16 for the AXI3 HP ports)
  unsigned length_width_bits = 14;   // Buffer Length Register Width: 8 .. 26
  unsigned addr_width_bits = 32;     // 32 .. 64; > 32 adds the *_MSB registers
  unsigned max_outstanding = 4;      // bursts in flight per channel: 1 .. 64
  unsigned fifo_bytes = 1024;        // data FIFO per channel (>= one burst)
  bool dre = false;                  // Data Realignment Engine: byte-aligned addresses
  bool include_mm2s = true;
  bool include_s2mm = true;
  void validate() const;
};

class AxiDmaCore final : public Tickable {
 public:
  // Either bus may be the same object; the streams may be nullptr for an excluded channel.
  AxiDmaCore(const AxiDmaConfig& cfg, BusMasterIf* m_axi_mm2s, BusMasterIf* m_axi_s2mm,
             AxisFifo* m_axis_mm2s, AxisFifo* s_axis_s2mm);

  RegBank& regs() { return regs_; }
  const AxiDmaConfig& config() const { return cfg_; }

  void tick(uint64_t cycle) override;
  bool idle() const override;
  // Dormancy: a channel whose mover is blocked (Mm2sMover::blocked(), S2mmMover::starving())
  // naps: it is not stepped until its stream changes or a register is written; with every
  // present channel napping or quiet the core sleeps (the engine does not tick it).
  bool may_nap() const override { return true; }
  void settle(uint64_t cycle) override;

  bool mm2s_introut() const { return introut(mm2s_); }
  bool s2mm_introut() const { return introut(s2mm_); }
  bool irq() const { return mm2s_introut() || s2mm_introut(); }

  bool mm2s_busy() const { return mm2s_.busy || mm2s_.start_pending; }
  bool s2mm_busy() const { return s2mm_.busy || s2mm_.start_pending; }

  // For the timeline and the VCD: a channel's state (0 idle, 1 a transfer in progress) and
  // the transfer's address and length.
  static constexpr const char* kUnit = "transfer";
  unsigned probe_state(bool s2mm) const { return (s2mm ? s2mm_busy() : mm2s_busy()) ? 1 : 0; }
  std::string probe_args(bool s2mm) const;

  const Mm2sMover& mm2s_mover() const { return mm2s_mover_; }
  const S2mmMover& s2mm_mover() const { return s2mm_mover_; }

  // Statistics (the movers add bursts, bus waits and stream stalls).
  uint64_t mm2s_transfers = 0, s2mm_transfers = 0;
  uint64_t mm2s_busy_cycles = 0, s2mm_busy_cycles = 0;
  uint64_t errors = 0;
  uint64_t mm2s_last_done_cycle = 0, s2mm_last_done_cycle = 0;
  // Dormancy diagnostics (not simulated figures): channel cycles counted in bulk, and how often
  // the whole core fell asleep.
  uint64_t napped_cycles = 0, sleeps = 0;

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  enum class State { Halted, Running, Stopping };
  struct Chan {
    uint32_t cr, sr, addr, addr_msb, len;  // register offsets
    State st = State::Halted;
    bool start_pending = false;
    bool busy = false;
    bool present = true;
  };
  // A channel's nap: since cycle `from`, each cycle counts what `burst_waits` / `busy` say.
  struct Nap {
    bool on = false;
    bool burst_waits = false;  // MM2S: fifo_full_cycles counts too
    bool busy = false;         // the channel's busy cycles count too
    uint64_t from = 0;
    uint64_t version = 0;      // regs_.version() when it began
  };
  void settle_nap(Nap& n, bool s2mm, uint64_t cycle);
  // Ends a nap: its cycles before `cycle` counted, the channel stepped again from `cycle`.
  void end_nap(Nap& n, bool s2mm, uint64_t cycle);
  // Whether the nap is over: its stream changed, a register was written, a reset is pending or
  // dormancy is off (checked in every cycle of a nap, so inline).
  bool nap_over(const Nap& n, bool s2mm) const {
    const bool changed = s2mm ? s2mm_mover_.stream()->can_pop() : mm2s_mover_.stream()->can_push();
    return changed || regs_.version() != n.version || reset_pending_ || !dormancy_allowed();
  }
  void maybe_nap(uint64_t cycle);
  void build_regs();
  void on_cr_write(Chan& c, uint32_t stored);
  void on_len_write(Chan& c, uint32_t stored);
  void raise_error(Chan& c, uint32_t err_bit);
  void step_mm2s(uint64_t cycle);
  void step_s2mm(uint64_t cycle);
  void finish_stop(Chan& c, bool quiet);
  bool introut(const Chan& c) const;
  uint64_t address(const Chan& c) const;
  void do_reset();

  AxiDmaConfig cfg_;
  BusMasterIf* bus_mm2s_;
  BusMasterIf* bus_s2mm_;
  RegBank regs_{"axi_dma"};
  Chan mm2s_, s2mm_;
  Mm2sMover mm2s_mover_;
  S2mmMover s2mm_mover_;
  uint64_t mm2s_seen_ = 0;
  bool reset_pending_ = false;
  Nap mm2s_nap_, s2mm_nap_;
};

}  // namespace zvp
