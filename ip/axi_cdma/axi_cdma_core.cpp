// AXI CDMA v4.1, simple mode (Xilinx PG034), cycle-stepped. Used by the thesis systems for
// DDR-to-DDR / DDR-to-BRAM copies (see README.md).
//
// Writing BTT while CDMASR.Idle=1 starts a copy; BTT=0 latches DMAIntErr. The read DataMover
// fills an internal stream one memory-width beat per cycle; the write DataMover issues a write
// burst only when it holds the whole burst (store and forward), so a write never waits for
// read data mid-burst. Both share the single m_axi master. An error response latches
// DMASlvErr/DMADecErr, raises Err_Irq and stops the copy; only a soft reset clears errors.
#include "axi_cdma_core.h"

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

using namespace axi_cdma;

namespace {
bool pow2(unsigned v) { return v != 0 && (v & (v - 1)) == 0; }
[[noreturn]] void bad(const std::string& key, unsigned v, const std::string& accepted) {
  throw std::invalid_argument("axi_cdma: " + key + " = " + std::to_string(v) + ", accepted " +
                              accepted);
}
}  // namespace

void AxiCdmaConfig::validate() const {
  if (!pow2(data_width_bits) || data_width_bits < 32 || data_width_bits > 1024)
    bad("data_width_bits", data_width_bits, "32, 64, ... 1024");
  if (data_width_bits > 512) bad("data_width_bits", data_width_bits, "<= 512 in this model");
  if (!pow2(max_burst_beats) || max_burst_beats < 2 || max_burst_beats > 256)
    bad("max_burst_beats", max_burst_beats, "2, 4, ... 256");
  if (btt_width_bits < 8 || btt_width_bits > 26) bad("btt_width_bits", btt_width_bits, "8..26");
  if (addr_width_bits < 32 || addr_width_bits > 64)
    bad("addr_width_bits", addr_width_bits, "32..64");
  if (max_outstanding < 1 || max_outstanding > 64)
    bad("max_outstanding", max_outstanding, "1..64");
  if (fifo_bytes < max_burst_beats * (data_width_bits / 8))
    bad("fifo_bytes", fifo_bytes, ">= max_burst_beats x data width in bytes");
}

AxiCdmaCore::AxiCdmaCore(const AxiCdmaConfig& cfg, BusMasterIf* m_axi)
    : cfg_(cfg), bus_(m_axi), link_("axi_cdma.link", cfg.data_width_bits / 8, 2) {
  cfg_.validate();
  if (!bus_) throw std::invalid_argument("axi_cdma: m_axi is null");
  MoverConfig mc;
  mc.mm_bytes = cfg_.data_width_bits / 8;
  mc.stream_bytes = cfg_.data_width_bits / 8;
  mc.max_burst_beats = cfg_.max_burst_beats;
  mc.max_outstanding = cfg_.max_outstanding;
  mc.fifo_bytes = cfg_.fifo_bytes;
  rd_.configure(mc, bus_, &link_);
  mc.axi_id = 1;
  wr_.configure(mc, bus_, &link_);

  const uint32_t cr_rw = kCrReset | kCrKeyHoleRead | kCrKeyHoleWrite | kCrIocIrqEn |
                         kCrDlyIrqEn | kCrErrIrqEn | (0xFFu << kCrIrqThresholdShift) |
                         (0xFFu << kCrIrqDelayShift);
  RegDef cr{"CDMACR", kCrResetValue, cr_rw, 0, nullptr, nullptr};
  cr.on_write = [this](uint32_t stored, uint32_t) {
    if (stored & kCrReset) reset_pending_ = true;
  };
  regs_.add(kCdmacr, cr);
  regs_.add(kCdmasr, RegDef{"CDMASR", kSrResetValue, 0, kSrIrqAll, nullptr, nullptr});
  regs_.add(kSa, RegDef{"SA", 0, ~0u, 0, nullptr, nullptr});
  regs_.add(kDa, RegDef{"DA", 0, ~0u, 0, nullptr, nullptr});
  if (cfg_.addr_width_bits > 32) {
    const uint32_t hi =
        cfg_.addr_width_bits >= 64 ? ~0u : ((1u << (cfg_.addr_width_bits - 32)) - 1);
    regs_.add(kSaMsb, RegDef{"SA_MSB", 0, hi, 0, nullptr, nullptr});
    regs_.add(kDaMsb, RegDef{"DA_MSB", 0, hi, 0, nullptr, nullptr});
  }
  RegDef btt{"BTT", 0, (1u << cfg_.btt_width_bits) - 1, 0, nullptr, nullptr};
  btt.on_write = [this](uint32_t stored, uint32_t) { on_btt_write(stored); };
  regs_.add(kBtt, btt);
}

bool AxiCdmaCore::irq() const {
  return (regs_.get(kCdmasr) & regs_.get(kCdmacr) & kSrIrqAll) != 0;
}

uint64_t AxiCdmaCore::addr(uint32_t lo, uint32_t hi) const {
  uint64_t a = regs_.get(lo);
  if (cfg_.addr_width_bits > 32) a |= uint64_t(regs_.get(hi)) << 32;
  return a;
}

void AxiCdmaCore::on_btt_write(uint32_t stored) {
  const uint32_t sr = regs_.get(kCdmasr);
  if (!(sr & kSrIdle) || (sr & kSrErrAll) || reset_pending_) return;  // busy or errored
  if (stored == 0) {
    raise_error(kSrDmaIntErr);
    return;
  }
  start_pending_ = true;
  regs_.clear_bits(kCdmasr, kSrIdle);
}

void AxiCdmaCore::raise_error(uint32_t bit) {
  ++errors;
  regs_.set_bits(kCdmasr, bit | kSrErrIrq);
  rd_.abort();
  wr_.abort();
  start_pending_ = false;
  stopping_ = true;  // Idle returns once the bursts in flight are answered
  busy_ = false;
}

void AxiCdmaCore::do_reset() {
  rd_.abort();
  wr_.abort();
  rd_.clear_error();
  wr_.clear_error();
  regs_.reset();
  start_pending_ = busy_ = stopping_ = reset_pending_ = false;
}

void AxiCdmaCore::tick(uint64_t cycle) {
  drain_responses(bus_, cycle);
  if (reset_pending_) {
    rd_.abort();
    wr_.abort();
    if (rd_.outstanding() == 0 && wr_.outstanding() == 0) do_reset();
    link_.commit();
    return;
  }
  if (start_pending_) {
    start_pending_ = false;
    const uint64_t sa = addr(kSa, kSaMsb), da = addr(kDa, kDaMsb);
    const unsigned w = cfg_.data_width_bits / 8;
    if (!cfg_.dre && (sa % w != 0 || da % w != 0)) {
      raise_error(kSrDmaIntErr);
    } else {
      const uint32_t n = regs_.get(kBtt);
      Mm2sMover::Cmd rc;
      rc.addr = sa;
      rc.len = n;
      rc.tlast = true;
      rd_.push_cmd(rc);
      S2mmMover::Cmd wc;
      wc.addr = da;
      wc.len = n;
      wr_.push_cmd(wc);
      busy_ = true;
    }
  }
  rd_.step(cycle);
  wr_.step(cycle);
  link_.commit();
  if (busy_) {
    ++busy_cycles;
    S2mmMover::Status st;
    if (rd_.error != BusResp::Okay || wr_.error != BusResp::Okay) {
      const BusResp e = rd_.error != BusResp::Okay ? rd_.error : wr_.error;
      rd_.clear_error();
      wr_.clear_error();
      raise_error(e == BusResp::DecErr ? kSrDmaDecErr : kSrDmaSlvErr);
    } else if (wr_.pop_status(st)) {
      busy_ = false;
      ++transfers;
      last_done_cycle = cycle;
      regs_.set_bits(kCdmasr, kSrIocIrq | kSrIdle);
    }
  }
  if (stopping_ && rd_.outstanding() == 0 && wr_.outstanding() == 0) {
    stopping_ = false;
    regs_.set_bits(kCdmasr, kSrIdle);  // the engine stopped; the error stays latched
  }
}

void AxiCdmaCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".transfers", &transfers, "transfers", "copies completed");
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles a copy was in progress");
  reg.counter(p + ".errors", &errors, "errors", "errors latched");
  rd_.register_stats(reg, p + ".read");
  wr_.register_stats(reg, p + ".write");
}

}  // namespace zvp
