// AXI CDMA (PG034) in simple mode: memory-to-memory copy of BTT bytes from SA to DA through
// one AXI4 master, reads feeding writes through a store-and-forward data FIFO.
#pragma once
#include <cstdint>
#include <string>

#include "ip/axi_cdma/axi_cdma_regs.h"
#include "ip/axi_dma/axi_datamover.h"
#include "platform/sim/axis.h"
#include "platform/sim/bus_if.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"

namespace zvp {

class StatsRegistry;

struct AxiCdmaConfig {
  unsigned data_width_bits = 64;   // 32 .. 1024
  unsigned max_burst_beats = 16;   // 2 .. 256
  unsigned btt_width_bits = 23;    // Width of Buffer Length Register: 8 .. 26
  unsigned addr_width_bits = 32;   // 32 .. 64; > 32 adds SA_MSB / DA_MSB
  unsigned max_outstanding = 4;    // per direction: 1 .. 64
  unsigned fifo_bytes = 1024;      // store-and-forward buffer (>= one burst)
  bool dre = false;
  void validate() const;
};

class AxiCdmaCore final : public Tickable {
 public:
  AxiCdmaCore(const AxiCdmaConfig& cfg, BusMasterIf* m_axi);

  RegBank& regs() { return regs_; }
  void tick(uint64_t cycle) override;
  bool idle() const override { return !busy_ && !start_pending_ && !reset_pending_; }
  bool irq() const;  // cdma_introut

  const Mm2sMover& read_mover() const { return rd_; }
  const S2mmMover& write_mover() const { return wr_; }

  uint64_t transfers = 0, busy_cycles = 0, errors = 0, last_done_cycle = 0;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  void on_btt_write(uint32_t stored);
  void raise_error(uint32_t bit);
  uint64_t addr(uint32_t lo, uint32_t hi) const;
  void do_reset();

  AxiCdmaConfig cfg_;
  BusMasterIf* bus_;
  RegBank regs_{"axi_cdma"};
  AxisFifo link_;  // read side -> write side, inside the core
  Mm2sMover rd_;
  S2mmMover wr_;
  bool start_pending_ = false, busy_ = false, stopping_ = false, reset_pending_ = false;
};

}  // namespace zvp
