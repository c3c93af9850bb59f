// The Zynq-7000 DDR controller's queues and arbitration as UG585 ch. 10.4 describes them
// (ddr.model = device), over a DramDevice. Pure C++, time in DRAM clock cycles.
//
//  - DDRI, stage 1: eight requesters (four ports x read/write), each with the AXI bursts of its
//    port in arrival order. A request enters the DDRC when its transaction store has room for
//    all of its DRAM bursts (credit). Among the reads that can go, and separately among the
//    writes, the one whose aging counter has the lowest upper five bits wins (the counter loads
//    the port's 10-bit priority at each grant and counts down, in DDRI clocks, while the request
//    waits), then a request to the page of the previous grant (page match, when enabled), then
//    round-robin over the ports.
//  - DDRI, stage 2 (UG585 10.4.5): of the read and the write winner, one of the type granted
//    last with priority 0 (upper bits 0) wins, else one of the other type with priority 0, else
//    the type stays as it was as long as it has a request that can go.
//  - DDRC: three transaction stores (CAMs) - high- and low-priority reads (one 32-entry read
//    CAM split by lpr_entries) and writes (32 entries); an entry is one DRAM burst. Each store
//    goes critical when it has waited *_max_starve_x32 x 32 DDRC clocks without service,
//    stays critical for *_xact_run_length bursts, then cannot go critical again for
//    *_min_non_critical_x32 x 32 clocks. Read mode (the default) goes to write mode on a
//    critical write store or when only writes wait; write mode goes back on a critical read
//    store or when only reads wait (stage 3). Within the chosen store: the oldest entry whose
//    row is open (page hit), else the oldest entry (first-ready, first-come); bank_ready puts
//    before the oldest the oldest entry whose bank can take its PRE/ACT at once.
//  - Commands of up to `lookahead` transactions are planned ahead of their first column
//    command, so the ACT/PRE of the next one overlap the current one's data.
//  - Page policy: open page, or close-page (auto-precharge unless another entry hits the row).
//  - Refresh: an all-bank REF every tREFI; it waits for the in-flight commands and blocks
//    every bank for tRFC.
// A write is "accepted" (and its response may go out) when it enters the write store.
//
// Where the DRAM's clocks go: every clock of the data bus, from cycle 0 on, is counted once,
// as data or as lost to one cause. A transaction's data follows the previous data after a gap;
// the gap's clocks go, in turn, to the transaction not being there yet (no request), waiting
// at the DDRI for room in its store (store full), not yet decided (turnaround when the
// direction changes, else other: the commands planned ahead), then to the device constraints
// on its first column command: the rest of the gap to the one that bound it (refresh, row:
// PRE/ACT timing, turnaround: tWTR/tRTW, other: tCCD). Bounds are taken at the data bus
// (command + CL or CWL). After the last data the bus is idle: no request. See docs/DDR.md.
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "platform/ps7/ddr_device.h"

namespace zvp {

struct DdrSchedParams {
  struct Store {
    unsigned max_starve_x32 = 15;
    unsigned xact_run_length = 15;
    unsigned min_non_critical_x32 = 15;
  };
  unsigned rd_cam = 32;       // read CAM entries (HPR + LPR)
  unsigned wr_cam = 32;       // write CAM entries
  unsigned lpr_entries = 32;  // reg_ddrc_lpr_num_entries + 1 (all reads low priority)
  std::array<unsigned, 4> rd_priority{{1023, 1023, 1023, 1023}};  // axi_priority_rd_port<n>
  std::array<unsigned, 4> wr_priority{{1023, 1023, 1023, 1023}};  // axi_priority_wr_port<n>
  std::array<bool, 4> hpr_port{{false, false, false, false}};
  bool aging = true;
  bool page_match = false;  // PAGE_MASK = 0 after reset: page-match step off
  // The values the Xilinx ps7_init writes: hpr_reg 0x03C0780F (15 / 15 / 15), lpr_reg
  // 0x02001001 and wr_reg 0x00014001 (max_starve_x32 2, xact_run_length 8,
  // min_non_critical_x32 1).
  Store hpr{15, 15, 15};
  Store lpr{2, 8, 1};
  Store wr{2, 8, 1};
  bool page_close = false;  // reg_ddrc_pageclose
  bool bank_ready = false;  // reorder misses by bank readiness (not only by age)
  // bank_ready: only the transactions that begin within the oldest this many store entries (DRAM
  // bursts) may overtake the oldest (0: all).
  unsigned search_entries = 0;
  unsigned lookahead = 2;
  // The write data path from the DDRI ports' write data RAM to the DRAM (ddr.wr_path): none (the
  // data keep up with the DRAM), one path per port, or one path shared by the ports. The data of
  // a write move when the DDRC decides it (the write data pointer), wr_path_bytes per DDRI clock,
  // and the path rests wr_path_gap DDRI clocks after each transaction; each DRAM burst's data
  // must have crossed before its WR's data go on the bus.
  enum WrPath { kWrPathNone, kWrPathPort, kWrPathShared };
  WrPath wr_path = kWrPathNone;
  double wr_path_bytes = 8;  // per DDRI clock (the 64-bit port)
  double wr_path_gap = 0;    // DDRI clocks
  unsigned rdwr_idle_gap = 1;  // DDRC clocks the preferred store stays empty before the
                               // other direction is served (reg_ddrc_rdwr_idle_gap, ps7_init 1)
  double ctrl_ratio = 1.5;  // DRAM clocks per DDRI clock (DDR_2x): the ports' aging counters
  // DRAM clocks per DDRC core clock: the stores' 32-cycle starvation timer and the idle gap. The
  // core keeps DRAM time in its own clocks (reg_ddrc_t_rfc_nom_x32 = 0x82 in ps7_init: 130 x 32
  // = 4160 clocks = 7.8 us = tREFI only at the DRAM clock), so it runs at the DRAM clock, DDR_3x.
  double core_ratio = 1.0;
};

struct DdrTxn {
  void* tag = nullptr;
  unsigned port = 0, src = 0;
  bool write = false;
  DramAddr a;
  unsigned n = 1;       // DRAM bursts
  int64_t ready = 0;    // cycle it may be arbitrated (reads: arrival; writes: all data in)
  int64_t granted = -1;
};

class DdrScheduler {
 public:
  static constexpr int64_t kNever = std::numeric_limits<int64_t>::max();
  enum StoreId : unsigned { kHpr = 0, kLpr = 1, kWr = 2 };

  // Causes of the DRAM's clocks (Stats::cycles).
  enum Cause : unsigned { kData = 0, kRow, kTurnaround, kRefresh, kNoRequest, kStoreFull, kOther, kCauses };
  static const char* cause_name(unsigned c);

  // Told every change of a store's occupancy.
  struct OccupancyWatch {
    virtual ~OccupancyWatch() = default;
    virtual void occupancy(unsigned store, unsigned bursts, int64_t cycle) = 0;
  };

  struct Listener {
    virtual ~Listener() = default;
    // The transaction entered its store at `cycle` (a write's data is accepted then).
    virtual void accepted(const DdrTxn& t, int64_t cycle) = 0;
    // Its commands were planned at `cycle`.
    virtual void scheduled(const DdrTxn& t, const DramDevice::Plan& p, int64_t cycle) = 0;
  };

  struct Stats {
    uint64_t hits = 0, misses = 0, conflicts = 0;  // by transaction: row open / closed / other
    uint64_t switches = 0;                         // read/write direction changes on the bus
    uint64_t refreshes = 0, refresh_cycles = 0;    // from REF due to banks usable again
    uint64_t data_cycles = 0;                      // DRAM clocks the data bus carried data
    std::array<uint64_t, 3> max_occ{{0, 0, 0}};    // store occupancy, bursts
    std::array<double, 3> occ_area{{0, 0, 0}};     // occupancy x cycles
    uint64_t rd_full_cycles = 0, wr_full_cycles = 0;  // a ready request waited for store room
    uint64_t critical[3] = {0, 0, 0};                 // times each store went critical
    std::array<uint64_t, kCauses> cycles{};  // DRAM clocks by cause, up to bus_end
    int64_t bus_end = 0;                     // the clock after the last planned data
  };
  // The clocks up to `elapsed` (at least stats().bus_end) by cause: the clocks after the last
  // data are no request. They sum to max(elapsed, bus_end).
  std::array<uint64_t, kCauses> cycle_breakdown(int64_t elapsed) const;
  // Store occupancy x cycles up to cycle c.
  double occupancy_area(unsigned s, int64_t c) const {
    return st_.occ_area[s] + (c > occ_t_[s] ? double(occ_[s]) * double(c - occ_t_[s]) : 0.0);
  }
  void set_occupancy_watch(OccupancyWatch* w) { watch_ = w; }

  DdrScheduler(const DdrSchedParams& p, const DdrTiming& t, const DdrGeometry& g, Listener* l);

  void push(const DdrTxn& t);
  // Processes every grant, decision and refresh at cycles up to `now`; returns next_event().
  int64_t run(int64_t now);
  // The next cycle at which run() would do something (kNever when idle).
  int64_t next_event() const;
  bool idle() const;
  const Stats& stats() const { return st_; }
  int64_t cycle() const { return cur_; }
  unsigned occupancy(unsigned store) const { return occ_[store]; }
  unsigned capacity(unsigned store) const { return cap(store); }
  const DramDevice& device() const { return dev_; }

 private:
  enum Mode { kRead, kWrite };
  enum StState { kNormal, kCritical, kHardNonCritical };
  struct StoreState {
    StState state = kNormal;
    int64_t since = 0;        // entered the current state
    int64_t starve_from = 0;  // last service, or when it became non-empty
    unsigned run = 0;         // bursts served while critical
  };
  struct Free {
    int64_t at;
    unsigned store, n;
  };

  unsigned store_of(const DdrTxn& t) const { return t.write ? kWr : (p_.hpr_port[t.port] ? kHpr : kLpr); }
  unsigned cap(unsigned s) const;
  bool fits(unsigned s, unsigned n) const { return occ_[s] == 0 || occ_[s] + n <= cap(s); }
  int64_t fits_at(unsigned s, unsigned n) const;
  int64_t decide_at() const;
  int64_t idle_gap() const;
  void step(int64_t c);
  void apply_frees(int64_t c);
  void grant(int64_t c);
  void decide(int64_t c);
  void refresh_until(int64_t c);
  void attribute(const DdrTxn& t, const DramDevice::Plan& p, int64_t c);
  void occ_add(unsigned s, int delta, int64_t c);
  void update_store(unsigned s, int64_t c);
  int64_t starve_limit(unsigned s) const;
  const DdrSchedParams::Store& sp(unsigned s) const { return s == kHpr ? p_.hpr : s == kLpr ? p_.lpr : p_.wr; }

  DdrSchedParams p_;
  DramDevice dev_;
  Listener* l_;
  std::array<std::deque<DdrTxn>, 8> req_;  // port * 2 + write
  std::array<int64_t, 8> last_grant_{};
  std::array<double, 4> wr_path_free_{{0, 0, 0, 0}};  // per port, or [0] when shared
  std::array<unsigned, 2> rr_{{0, 0}};  // next port in round-robin order, reads / writes
  bool grant_write_ = false;            // the type of the last grant (stage 2)
  bool have_last_grant_ = false;
  DramAddr last_grant_addr_;
  std::array<std::vector<DdrTxn>, 3> store_;
  std::array<unsigned, 3> occ_{{0, 0, 0}};
  std::array<int64_t, 3> occ_t_{{0, 0, 0}};
  std::array<StoreState, 3> ss_;
  std::deque<Free> frees_;        // in cycle order (column commands go out in commit order)
  std::deque<int64_t> inflight_;  // first column command of planned transactions
  Mode mode_ = kRead;
  std::array<int64_t, 2> idle_from_{{0, 0}};  // read / write stores last became empty
  bool have_dir_ = false, last_write_ = false;
  int64_t cur_ = 0;
  int64_t next_ref_;
  int64_t rd_full_from_ = -1, wr_full_from_ = -1;
  int64_t ref_done_ = -1000000;  // the last refresh's banks usable again
  OccupancyWatch* watch_ = nullptr;
  Stats st_;
};

}  // namespace zvp
