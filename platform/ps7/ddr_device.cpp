#include "ddr_device.h"

#include <algorithm>

#include "platform/sim/config.h"

namespace zvp {

namespace {
unsigned clocks(Config& c, const std::string& key, unsigned def, unsigned lo, unsigned hi,
                const std::string& desc) {
  return static_cast<unsigned>(c.get_int(key, def, lo, hi, desc));
}
}  // namespace

void DdrTiming::read(Config& c, const std::string& s) {
  const std::string p = s + ".";
  bl = clocks(c, p + "burst_length", bl, 4, 16, "DRAM burst length in beats (ddr.model = device)");
  if (bl != 4 && bl != 8 && bl != 16) c.fail(p + "burst_length", "accepted 4, 8 or 16");
  cl = clocks(c, p + "cl", cl, 1, 64, "CAS latency CL, DRAM clocks (ddr.model = device)");
  cwl = clocks(c, p + "cwl", cwl, 1, 64, "CAS write latency CWL, DRAM clocks");
  rcd = clocks(c, p + "trcd", rcd, 1, 128, "tRCD: ACT to RD/WR, DRAM clocks");
  rp = clocks(c, p + "trp", rp, 1, 128, "tRP: PRE to ACT, DRAM clocks");
  ras = clocks(c, p + "tras", ras, 1, 256, "tRAS: ACT to PRE, DRAM clocks");
  rc = clocks(c, p + "trc", rc, 1, 512, "tRC: ACT to ACT in one bank, DRAM clocks");
  wr = clocks(c, p + "twr", wr, 1, 128, "tWR: end of write data to PRE, DRAM clocks");
  wtr_s = clocks(c, p + "twtr", wtr_s, 1, 64,
                 "tWTR: end of write data to RD (DDR4: other bank group, tWTR_S), DRAM clocks");
  wtr_l = clocks(c, p + "twtr_l", wtr_l, 1, 64, "tWTR_L: as twtr, same bank group (DDR4 only)");
  rtp = clocks(c, p + "trtp", rtp, 1, 64, "tRTP: RD to PRE, DRAM clocks");
  rrd_s = clocks(c, p + "trrd", rrd_s, 1, 64,
                 "tRRD: ACT to ACT in another bank (DDR4: other bank group, tRRD_S), DRAM clocks");
  rrd_l = clocks(c, p + "trrd_l", rrd_l, 1, 64, "tRRD_L: as trrd, same bank group (DDR4 only)");
  faw = clocks(c, p + "tfaw", faw, 1, 256, "tFAW: window of at most four ACTs, DRAM clocks");
  ccd_s = clocks(c, p + "tccd", ccd_s, 1, 64,
                 "tCCD: column to column command (DDR4: other bank group, tCCD_S), DRAM clocks");
  ccd_l = clocks(c, p + "tccd_l", ccd_l, 1, 64, "tCCD_L: as tccd, same bank group (DDR4 only)");
  rfc = clocks(c, p + "trfc", rfc, 1, 4096, "tRFC: REF to ACT, DRAM clocks");
  refi = clocks(c, p + "trefi", refi, 16, 1u << 20, "tREFI: average refresh interval, DRAM clocks");
  if (rc < ras) c.fail(p + "trc", "must be at least tras");
  if (ccd_s < bl / 2) c.fail(p + "tccd", "must be at least burst_length / 2 (data bus)");
  if (ccd_l < ccd_s) c.fail(p + "tccd_l", "must be at least tccd");
  if (refi <= rfc + rp) c.fail(p + "trefi", "must exceed trfc + trp");
}

DramAddr DdrGeometry::decode(uint64_t addr) const {
  DramAddr a;
  uint64_t off = addr / bus_bytes;
  a.col = static_cast<uint32_t>(off % columns);
  off /= columns;
  if (map == kRowBankCol) {
    a.bank = static_cast<unsigned>(off % banks);
    off /= banks;
    a.row = static_cast<uint32_t>(off % rows);
  } else {
    a.row = static_cast<uint32_t>(off % rows);
    off /= rows;
    a.bank = static_cast<unsigned>(off % banks);
  }
  if (bank_xor) a.bank ^= static_cast<unsigned>(a.row % banks);
  return a;
}

DramDevice::DramDevice(const DdrTiming& t, const DdrGeometry& g) : t_(t), g_(g), bank_(g.banks) {}

int64_t DramDevice::earliest_act(unsigned bank, int64_t t) const {
  const Bank& b = bank_[bank];
  const bool same_bg = g_.bank_groups > 1 && bg(bank) == last_act_bg_;
  t = std::max(t, b.act_ok);
  t = std::max(t, b.act + t_.rc);
  t = std::max(t, last_act_ + (same_bg ? t_.rrd_l : t_.rrd_s));
  t = std::max(t, acts_[act_i_] + t_.faw);  // the oldest of the last four
  return t;
}

DramDevice::Plan DramDevice::plan(const DramAddr& a, bool write, unsigned n, int64_t from,
                                  int64_t cas_from) const {
  Plan p;
  p.n = n;
  p.write = write;
  const Bank& b = bank_[a.bank];
  const unsigned g = bg(a.bank);
  int64_t cas = from;
  if (b.open && b.row == a.row) {
    p.outcome = kHit;
    cas = std::max(cas, b.act + t_.rcd);
    p.row_cas = b.act + t_.rcd;
  } else {
    int64_t act_from = from;
    if (b.open) {
      p.outcome = kConflict;
      p.pre = std::max(from, b.pre_ok);
      act_from = p.pre + t_.rp;
    } else {
      p.outcome = kMiss;
    }
    p.act = earliest_act(a.bank, act_from);
    cas = p.act + t_.rcd;
    p.row_cas = cas;
  }
  const bool multi_bg = g_.bank_groups > 1;
  p.ccd_cas = last_cas_ + ((multi_bg && g == last_cas_bg_) ? t_.ccd_l : t_.ccd_s);
  if (write) {
    p.turn_cas = last_rd_ + t_.rd_to_wr();
  } else {
    const unsigned wtr = (multi_bg && g == last_wr_bg_) ? t_.wtr_l : t_.wtr_s;
    p.turn_cas = last_wr_ + t_.cwl + t_.bl / 2 + wtr;
  }
  p.data_cas = cas_from;
  cas = std::max(cas, std::max(std::max(p.ccd_cas, p.turn_cas), cas_from));
  const unsigned step = multi_bg ? t_.ccd_l : t_.ccd_s;  // the bursts of one access: one bank
  p.cas0 = cas;
  p.casn = cas + int64_t(n - 1) * step;
  const unsigned lat = write ? t_.cwl : t_.cl;
  p.data_start = p.cas0 + lat;
  p.data_end = p.casn + lat + t_.bl / 2;
  return p;
}

void DramDevice::commit(const DramAddr& a, const Plan& p) {
  Bank& b = bank_[a.bank];
  const unsigned g = bg(a.bank);
  if (p.pre >= 0) {
    b.open = false;
    b.act_ok = std::max(b.act_ok, p.pre + t_.rp);
  }
  if (p.act >= 0) {
    b.open = true;
    b.row = a.row;
    b.act = p.act;
    b.act_ok = std::max(b.act_ok, p.act + t_.rc);
    b.pre_ok = std::max(b.pre_ok, p.act + t_.ras);
    acts_[act_i_] = p.act;
    act_i_ = (act_i_ + 1) % 4;
    last_act_ = p.act;
    last_act_bg_ = g;
  }
  if (p.write) {
    b.pre_ok = std::max(b.pre_ok, p.casn + t_.cwl + t_.bl / 2 + t_.wr);
    last_wr_ = p.casn;
    last_wr_bg_ = g;
  } else {
    b.pre_ok = std::max(b.pre_ok, p.casn + t_.rtp);
    last_rd_ = p.casn;
  }
  last_cas_ = p.casn;
  last_cas_bg_ = g;
}

void DramDevice::precharge(unsigned bank, int64_t from) {
  Bank& b = bank_[bank];
  if (!b.open) return;
  const int64_t pre = std::max(from, b.pre_ok);
  b.open = false;
  b.act_ok = std::max(b.act_ok, pre + t_.rp);
}

int64_t DramDevice::refresh(int64_t from, int64_t* ref_at) {
  int64_t ready = from;
  for (auto& b : bank_) {
    if (b.open) ready = std::max(ready, std::max(from, b.pre_ok) + t_.rp);
    else ready = std::max(ready, b.act_ok);
    b.open = false;
  }
  const int64_t done = ready + t_.rfc;
  for (auto& b : bank_) b.act_ok = done;
  if (ref_at) *ref_at = ready;
  return done;
}

}  // namespace zvp
