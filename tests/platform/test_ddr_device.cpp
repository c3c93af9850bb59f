// ddr.model = device: the DRAM device timing and the controller's queues, with expectations
// worked by hand from the JEDEC rules and the DDR3-1066 timing of the default config
// (MT41J256M16 -187E: CL 7, CWL 6, tRCD 7, tRP 7, tRAS 20, tRC 27, tWR 8, tWTR 4, tRTP 4,
// tRRD 6, tFAW 27, tCCD 4, tRFC 139, tREFI 4160 clocks; BL8 = 4 clocks of data).
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tlm_utils/simple_initiator_socket.h>

#include "platform/ps7/ddr_controller.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sc/traffic_gen.h"
#include "platform/sim/config.h"

using namespace zvp;
using sc_core::sc_time;
using sc_core::SC_PS;

namespace {

// Records what the scheduler decided for each transaction (tag = its index).
struct Rec : DdrScheduler::Listener {
  struct Ev {
    int64_t accepted = -1, decided = -1;
    DramDevice::Plan p;
  };
  std::map<long, Ev> ev;
  std::vector<long> order;     // in the order of decision
  std::vector<long> accepts;   // in the order the DDRI granted them
  void accepted(const DdrTxn& t, int64_t c) override {
    ev[reinterpret_cast<long>(t.tag)].accepted = c;
    accepts.push_back(reinterpret_cast<long>(t.tag));
  }
  void scheduled(const DdrTxn& t, const DramDevice::Plan& p, int64_t c) override {
    const long id = reinterpret_cast<long>(t.tag);
    ev[id].decided = c;
    ev[id].p = p;
    order.push_back(id);
  }
};

DdrTxn txn(long id, bool write, unsigned bank, uint32_t row, unsigned n, int64_t ready,
           unsigned port = 2) {
  DdrTxn t;
  t.tag = reinterpret_cast<void*>(id);
  t.port = port;
  t.src = DdrController::kHp0;
  t.write = write;
  t.a.bank = bank;
  t.a.row = row;
  t.n = n;
  t.ready = ready;
  return t;
}

struct Core {
  DdrTiming t;
  DdrGeometry g;
  DdrSchedParams p;
  Rec rec;
  std::unique_ptr<DdrScheduler> s;
  void make() { s = std::make_unique<DdrScheduler>(p, t, g, &rec); }
  void run() { s->run(1000000); }
};

}  // namespace

// Row closed: ACT at arrival, RD tRCD later, data CL after it for BL/2 clocks per burst.
TEST(DdrDevice, IdleReadClosedRowIsTrcdPlusClPlusBurst) {
  Core c;
  c.make();
  c.s->push(txn(1, false, 0, 5, 1, 100));  // one 32-byte DRAM burst
  c.s->push(txn(2, false, 3, 9, 4, 500));  // a 16-beat 64-bit AXI burst: four DRAM bursts
  c.run();
  const auto& a = c.rec.ev[1].p;
  EXPECT_EQ(a.outcome, DramDevice::kMiss);
  EXPECT_EQ(a.act, 100);
  EXPECT_EQ(a.cas0, 107);               // tRCD 7
  EXPECT_EQ(a.data_end - 100, 7 + 7 + 4);  // tRCD + CL + BL/2 = 18
  const auto& b = c.rec.ev[2].p;
  EXPECT_EQ(b.casn, 500 + 7 + 3 * 4);      // four RDs tCCD apart
  EXPECT_EQ(b.data_end - 500, 7 + 7 + 4 * 4);  // 30
}

// Row open: no ACT, RD at once, data CL + BL/2 later.
TEST(DdrDevice, IdleReadOpenRowIsClPlusBurst) {
  Core c;
  c.make();
  c.s->push(txn(1, false, 2, 7, 1, 100));
  c.s->push(txn(2, false, 2, 7, 1, 1000));  // same bank and row, long after
  c.run();
  const auto& b = c.rec.ev[2].p;
  EXPECT_EQ(b.outcome, DramDevice::kHit);
  EXPECT_EQ(b.act, -1);
  EXPECT_EQ(b.cas0, 1000);
  EXPECT_EQ(b.data_end - 1000, 7 + 4);  // CL + BL/2 = 11
}

// Eight one-burst reads queued at once.
//  - one row: RD every tCCD from 7: 7, 11, ..., 35; last data ends 35 + 11 = 46.
//  - two banks alternating (same row index): the controller serves the open bank's hits
//    first (bank 0 at 7, 11, 15, 19), bank 1's ACT goes out at 15 (the third decision) and
//    its RDs follow without a gap (23, 27, 31, 35): the same end, 46.
//  - two rows of one bank alternating: row 0's hits first (7 ... 19), then PRE at
//    max(ACT 0 + tRAS 20, RD 19 + tRTP 4) = 23, ACT at max(23 + tRP 7, 0 + tRC 27) = 30,
//    RDs at 37, 41, 45, 49; last data ends 49 + 11 = 60.
TEST(DdrDevice, BackToBackReadsOneRowVsBanksVsRows) {
  auto end_of = [](int mode) {
    Core c;
    c.make();
    for (long i = 0; i < 8; ++i) {
      unsigned bank = mode == 1 ? unsigned(i % 2) : 0;
      uint32_t row = mode == 2 ? uint32_t(i % 2) : 0;
      c.s->push(txn(i, false, bank, row, 1, 0));
    }
    c.run();
    int64_t end = 0;
    std::vector<int64_t> cas;
    for (long id : c.rec.order) cas.push_back(c.rec.ev[id].p.cas0);
    for (auto& e : c.rec.ev) end = std::max(end, e.second.p.data_end);
    return std::make_pair(end, cas);
  };
  auto row = end_of(0), banks = end_of(1), rows = end_of(2);
  EXPECT_EQ(row.first, 46);
  EXPECT_EQ(row.second, (std::vector<int64_t>{7, 11, 15, 19, 23, 27, 31, 35}));
  EXPECT_EQ(banks.first, 46);
  EXPECT_EQ(banks.second, (std::vector<int64_t>{7, 11, 15, 19, 23, 27, 31, 35}));
  EXPECT_EQ(rows.first, 60);
  EXPECT_EQ(rows.second, (std::vector<int64_t>{7, 11, 15, 19, 37, 41, 45, 49}));
}

// Strict order (each read queued after the previous one was decided): alternating rows of
// one bank pay a full row cycle each time: RD n at 7 + 27 n (tRC bounds ACT to ACT).
TEST(DdrDevice, AlternatingRowsInOrderCostTrcEach) {
  Core c;
  c.make();
  std::vector<int64_t> cas;
  int64_t ready = 0;
  for (long i = 0; i < 4; ++i) {
    c.s->push(txn(i, false, 0, uint32_t(i % 2), 1, ready));
    c.s->run(ready);
    cas.push_back(c.rec.ev[i].p.cas0);
    ready = c.rec.ev[i].p.cas0;  // the next one arrives as this one's RD goes out
  }
  // RD 7; PRE max(0+20, 7+4) = 20, ACT max(27, 0+27) = 27, RD 34; PRE max(27+20, 38) = 47,
  // ACT 54, RD 61; PRE 74, ACT 81, RD 88.
  EXPECT_EQ(cas, (std::vector<int64_t>{7, 34, 61, 88}));
}

// A refresh due in the middle of a stream of row hits: the REF waits for the reads already
// planned, the row closes, and the next RD comes tRTP + tRP + tRFC + tRCD after the last one.
// With tREFI = 200: RD k goes out at 7 + 4k and is decided at the RD of k - 2 (two planned
// ahead); the first decision at or after 200 is at 203 (k = 51), when RDs up to 207 are
// planned: PRE 211, REF 218, banks usable at 357, ACT 357, RD 364 (gap 157 after 207).
TEST(DdrDevice, RefreshInTheMiddleOfAStream) {
  Core c;
  c.t.refi = 200;
  c.make();
  for (long i = 0; i < 64; ++i) c.s->push(txn(i, false, 0, 0, 1, 0));
  c.s->run(300);  // the first refresh only
  c.s->run(1000000);
  std::vector<int64_t> cas;
  for (long id : c.rec.order) cas.push_back(c.rec.ev[id].p.cas0);
  ASSERT_GE(cas.size(), 52u);
  EXPECT_EQ(cas[50], 207);
  EXPECT_EQ(cas[51], 364);
  EXPECT_EQ(cas[51] - cas[50], 4 + 7 + 139 + 7);
  EXPECT_EQ(c.rec.ev[c.rec.order[51]].p.outcome, DramDevice::kMiss);
  for (size_t i = 1; i < 51; ++i) EXPECT_EQ(cas[i] - cas[i - 1], 4) << i;
  EXPECT_GE(c.s->stats().refreshes, 1u);
}

// A read right after a write to the same open row: RD no earlier than the write's last data
// plus tWTR: WR at 7 (ACT 0 + tRCD), data 13..17, RD at 7 + CWL 6 + BL/2 4 + tWTR 4 = 21,
// read data end 21 + CL 7 + 4 = 32.
TEST(DdrDevice, WriteThenReadWaitsTwtr) {
  Core c;
  c.p.rdwr_idle_gap = 0;  // the write goes at once (see IdleGapLetsALateReadGoFirst)
  c.make();
  c.s->push(txn(1, true, 0, 0, 1, 0));
  c.s->push(txn(2, false, 0, 0, 1, 1));
  c.run();
  EXPECT_EQ(c.rec.ev[1].p.cas0, 7);
  EXPECT_EQ(c.rec.ev[2].p.outcome, DramDevice::kHit);
  EXPECT_EQ(c.rec.ev[2].p.cas0, 7 + 6 + 4 + 4);
  EXPECT_EQ(c.rec.ev[2].p.data_end, 32);
  EXPECT_EQ(c.s->stats().switches, 1u);
}

// With ps7_init's rdwr_idle_gap of one DDRC clock (one DRAM clock) the controller stays in read
// mode that long before it serves a lone write: a read arriving at 1 goes first (ACT 1, RD 8),
// the write follows after tRTW (RD 8 + 7 = 15).
TEST(DdrDevice, IdleGapLetsALateReadGoFirst) {
  Core c;
  c.make();
  c.s->push(txn(1, true, 0, 0, 1, 0));
  c.s->push(txn(2, false, 0, 0, 1, 1));
  c.run();
  EXPECT_EQ(c.rec.ev[2].p.cas0, 8);
  EXPECT_EQ(c.rec.ev[1].p.cas0, 8 + 7);
  EXPECT_EQ(c.s->stats().switches, 1u);
}

// The opposite direction costs less: WR after RD waits CL + BL/2 + 2 - CWL = 7 clocks.
TEST(DdrDevice, ReadThenWriteWaitsTrtw) {
  Core c;
  c.make();
  c.s->push(txn(1, false, 0, 0, 1, 0));
  c.s->push(txn(2, true, 0, 0, 1, 1));
  c.run();
  EXPECT_EQ(c.rec.ev[2].p.cas0, 7 + 7);
}

// tRRD and tFAW: five ACTs to five banks queued at once go out at 0, 6, 12, 18 (tRRD 6)
// and 27 (the fifth waits for the first + tFAW 27).
TEST(DdrDevice, ActivatesRespectTrrdAndTfaw) {
  Core c;
  c.make();
  for (long i = 0; i < 5; ++i) c.s->push(txn(i, false, unsigned(i), 0, 1, 0));
  c.run();
  std::vector<int64_t> act;
  for (long id : c.rec.order) act.push_back(c.rec.ev[id].p.act);
  EXPECT_EQ(act, (std::vector<int64_t>{0, 6, 12, 18, 27}));
}

// Page policy: with page_close a row nobody else wants is precharged after the access, so a
// later read of it is a miss (tRCD + CL + BL/2), not a hit (CL + BL/2).
TEST(DdrDevice, ClosePagePolicyPrechargesUnwantedRows) {
  Core c;
  c.p.page_close = true;
  c.make();
  c.s->push(txn(1, false, 2, 7, 1, 100));
  c.s->push(txn(2, false, 2, 7, 1, 1000));
  c.run();
  EXPECT_EQ(c.rec.ev[2].p.outcome, DramDevice::kMiss);
  EXPECT_EQ(c.rec.ev[2].p.data_end - 1000, 18);
}

// Order within a store, bank_ready and its search window (store entries). Read 0 (bank 0, row 0, four bursts)
// goes first: ACT 0, RDs 7 ... 19. Reads 1 and 2 (bank 0, rows 1 and 2) and 3 (bank 1) arrive
// at 10, when read 0's RDs are under way and the next decision is taken: bank 0's PRE must wait
// for max(ACT 0 + tRAS 20, RD 19 + tRTP 4) = 23, bank 1's ACT may go at once (tRRD: 0 + 6).
// Age order (frfcfs) takes read 1; bank_ready over all entries takes read 3; over the oldest
// two entries (sched_search_entries 2; one burst each) reads 1 and 2 both wait for bank 0, so
// the oldest, read 1, goes; over the oldest three, read 3.
TEST(DdrDevice, BankReadySearchWindowBoundsWhoMayOvertake) {
  auto second = [](bool bank_ready, unsigned entries) {
    Core c;
    c.p.bank_ready = bank_ready;
    c.p.search_entries = entries;
    c.make();
    c.s->push(txn(0, false, 0, 0, 4, 0));
    c.s->push(txn(1, false, 0, 1, 1, 10));
    c.s->push(txn(2, false, 0, 2, 1, 10));
    c.s->push(txn(3, false, 1, 0, 1, 10));
    c.run();
    EXPECT_EQ(c.rec.order.size(), 4u);
    return c.rec.order.size() > 1 ? c.rec.order[1] : -1L;
  };
  EXPECT_EQ(second(false, 0), 1);
  EXPECT_EQ(second(true, 0), 3);
  EXPECT_EQ(second(true, 1), 1);  // one entry: age order
  EXPECT_EQ(second(true, 2), 1);
  EXPECT_EQ(second(true, 3), 3);
}

// The write data path (ddr.wr_path): two writes of four DRAM bursts, A from port 2 (bank 0)
// and B from port 3 (bank 1), both ready at 100 and decided at 100 (two planned ahead). At 8
// bytes per DDRI clock and 1.5 DRAM clocks per DDRI clock a 32-byte burst crosses in 6 clocks;
// burst i of a write goes on the bus at cas0 + 4 i + CWL 6 and must have crossed by then.
// A: path 100 ... 124, cas0 >= 100 + 24 - 12 - 6 = 106, its ACT (100) + tRCD = 107 binds.
// B without a path bound: after A's last WR (107 + 12) + tCCD = 123. One path per port: B's
// own path starts at 100, no later than that. One shared path: B's data cross 124 ... 148,
// cas0 >= 124 + 24 - 12 - 6 = 130.
TEST(DdrDevice, WriteDataPathBoundsTheFirstWr) {
  auto cas_b = [](DdrSchedParams::WrPath path) {
    Core c;
    c.p.ctrl_ratio = 1.5;
    c.p.wr_path = path;
    c.p.wr_path_bytes = 8;
    c.make();
    c.s->push(txn(1, true, 0, 0, 4, 100, 2));
    c.s->push(txn(2, true, 1, 0, 4, 100, 3));
    c.run();
    EXPECT_EQ(c.rec.ev[1].p.cas0, 107);
    return c.rec.ev[2].p.cas0;
  };
  EXPECT_EQ(cas_b(DdrSchedParams::kWrPathNone), 123);
  EXPECT_EQ(cas_b(DdrSchedParams::kWrPathPort), 123);
  EXPECT_EQ(cas_b(DdrSchedParams::kWrPathShared), 130);
}

// A write queued beside a stream of reads is served only when the write store starves: it
// goes critical after wr_max_starve_x32 x 32 clocks of the DDRC core, which runs at the DRAM
// clock (ps7_init's 2 x 32 = 64 DRAM clocks), while reads keep coming. The DDRI's clock ratio
// (1.5 here) does not enter.
TEST(DdrDevice, StarvedWritesGoCritical) {
  Core c;
  c.p.ctrl_ratio = 1.5;
  c.make();
  c.s->push(txn(1000, true, 1, 0, 1, 0));
  // A read stream to one row, queued at once: the read store never empties.
  for (long i = 0; i < 400; ++i) c.s->push(txn(i, false, 0, 0, 1, 0));
  c.run();
  const auto& w = c.rec.ev[1000];
  EXPECT_GE(w.decided, 64);
  EXPECT_LT(w.decided, 64 + 16);
  EXPECT_EQ(c.s->stats().critical[DdrScheduler::kWr], 1u);
}

// DDRI stage 2 (UG585 10.4.5): with a read and a write both able to enter their stores and
// neither aged to priority 0, the type granted last keeps the grant. Port 0's reads come first
// (round-robin starts at port 0); a write of port 1 and a read of port 2 arrive together at 2:
// the read is granted first although the write's port comes first in round-robin order.
TEST(DdrDevice, DdriStage2StaysWithTheTypeGrantedLast) {
  Core c;
  c.make();
  c.s->push(txn(1, false, 0, 0, 1, 0, 0));
  c.s->push(txn(2, true, 1, 0, 1, 2, 1));
  c.s->push(txn(3, false, 2, 0, 1, 2, 2));
  c.run();
  EXPECT_EQ(c.rec.ev[2].accepted, 2);  // both in the same cycle ...
  EXPECT_EQ(c.rec.ev[3].accepted, 2);
  EXPECT_EQ(c.rec.accepts, (std::vector<long>{1, 3, 2}));  // ... the read first
}

// DDR4 (zu9eg.ini: DDR4-2400, CL 16, tRCD 16, tRRD_S 7, tCCD_S 4, tCCD_L 6) with two bank
// groups (bank % 2): bank 0 opens at 0 (RD 16), bank 1 (other group) at tRRD_S = 7 (RD 23);
// a hit in bank 0 after bank 1's RD waits tCCD_S (27), the next one in the same group tCCD_L
// (33).
TEST(DdrDevice, Ddr4BankGroupsSpaceColumnCommands) {
  Core c;
  c.t.cl = 16;
  c.t.cwl = 12;
  c.t.rcd = c.t.rp = 16;
  c.t.ras = 39;
  c.t.rc = 55;
  c.t.rrd_s = 7;
  c.t.rrd_l = 8;
  c.t.ccd_s = 4;
  c.t.ccd_l = 6;
  c.t.faw = 36;
  c.t.refi = 9360;
  c.t.rfc = 420;
  c.g.bus_bytes = 8;
  c.g.bank_groups = 2;
  c.make();
  c.s->push(txn(0, false, 0, 0, 1, 0));
  c.s->push(txn(1, false, 1, 0, 1, 0));
  c.s->run(0);
  c.s->push(txn(2, false, 0, 0, 1, 16));
  c.s->run(16);
  c.s->push(txn(3, false, 0, 0, 1, 23));
  c.s->run(1000);
  EXPECT_EQ(c.rec.ev[1].p.act, 7);
  std::vector<int64_t> cas;
  for (long i = 0; i < 4; ++i) cas.push_back(c.rec.ev[i].p.cas0);
  EXPECT_EQ(cas, (std::vector<int64_t>{16, 23, 27, 33}));
}

// ---- where the DRAM's clocks go ----------------------------------------------------------

namespace {
using Cycles = std::array<uint64_t, DdrScheduler::kCauses>;
Cycles cycles(std::initializer_list<std::pair<DdrScheduler::Cause, uint64_t>> l) {
  Cycles c{};
  for (auto& e : l) c[e.first] = e.second;
  return c;
}
}  // namespace

// One read of a closed row at 100: the bus idles until the read's CL could have begun (no
// request, 100 + CL = 107), then tRCD (row, 7), then 4 data clocks; the rest of the 200 clocks
// is no request again.
TEST(DdrCycles, IdleReadIsNoRequestThenRowThenData) {
  Core c;
  c.make();
  c.s->push(txn(1, false, 0, 5, 1, 100));
  c.run();
  EXPECT_EQ(c.s->stats().bus_end, 118);
  using S = DdrScheduler;
  EXPECT_EQ(c.s->cycle_breakdown(200), cycles({{S::kNoRequest, 107 + 82}, {S::kRow, 7}, {S::kData, 4}}));
}

// Write then read of one open row (as WriteThenReadWaitsTwtr): the write's data 13..17 after
// CWL (no request, 6) and tRCD (row, 7); the read's RD waits for tWTR, at 21, data 28..32: the
// 11 clocks between the two data go to the turnaround.
TEST(DdrCycles, ReadAfterWriteLosesTheTurnaround) {
  Core c;
  c.p.rdwr_idle_gap = 0;
  c.make();
  c.s->push(txn(1, true, 0, 0, 1, 0));
  c.s->push(txn(2, false, 0, 0, 1, 1));
  c.run();
  using S = DdrScheduler;
  EXPECT_EQ(c.s->cycle_breakdown(32),
            cycles({{S::kNoRequest, 6}, {S::kRow, 7}, {S::kData, 8}, {S::kTurnaround, 11}}));
}

// The stream of RefreshInTheMiddleOfAStream, 52 reads: data 13..14 after the ACT, 51 reads
// back to back, the refresh due at 200 holds the 52nd read's data from 218 (end of the 51st)
// to 371 (REF done at 357 + tRCD + CL): 153 clocks of refresh.
TEST(DdrCycles, RefreshInAStreamIsRefreshTime) {
  Core c;
  c.t.refi = 200;
  c.make();
  for (long i = 0; i < 52; ++i) c.s->push(txn(i, false, 0, 0, 1, 0));
  c.run();
  using S = DdrScheduler;
  EXPECT_EQ(c.s->stats().bus_end, 375);
  EXPECT_EQ(c.s->cycle_breakdown(375),
            cycles({{S::kNoRequest, 7}, {S::kRow, 7}, {S::kData, 52 * 4}, {S::kRefresh, 153}}));
}

// Any mix of reads and writes, banks and rows, arrival times and sizes: the causes add up to
// exactly the elapsed clocks, and the data clocks are the data bus's.
TEST(DdrCycles, CausesSumToTheElapsedClocks) {
  Core c;
  c.t.refi = 700;
  c.make();
  uint32_t x = 12345;
  auto rnd = [&x](uint32_t n) {
    x = x * 1103515245u + 12345u;
    return (x >> 8) % n;
  };
  int64_t t = 0;
  for (long i = 0; i < 2000; ++i) {
    t += rnd(12);
    c.s->push(txn(i, rnd(3) == 0, rnd(8), rnd(4), 1 + rnd(4), t, rnd(4)));
    if (i % 50 == 49) c.s->run(t);
  }
  c.run();
  const auto& st = c.s->stats();
  const int64_t end = st.bus_end + 1000;
  const Cycles b = c.s->cycle_breakdown(end);
  uint64_t sum = 0;
  for (uint64_t v : b) sum += v;
  EXPECT_EQ(sum, uint64_t(end));
  EXPECT_EQ(b[DdrScheduler::kData], st.data_cycles);
  for (unsigned k : {DdrScheduler::kRow, DdrScheduler::kTurnaround, DdrScheduler::kRefresh, DdrScheduler::kNoRequest})
    EXPECT_GT(b[k], 0u) << DdrScheduler::cause_name(k);
}

// ---- through the SystemC shell --------------------------------------------------------

namespace {

struct Probe : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Probe> m_axi{"m_axi"};
  struct Op {
    uint64_t addr;
    bool write;
    sc_time at, latency;
  };
  std::vector<Op> ops;
  sc_core::sc_event ev;
  sc_time delay;
  SC_HAS_PROCESS(Probe);
  explicit Probe(sc_core::sc_module_name n) : sc_module(n) {
    m_axi.register_nb_transport_bw(this, &Probe::bw);
    SC_THREAD(run);
  }
  tlm::tlm_sync_enum bw(tlm::tlm_generic_payload&, tlm::tlm_phase&, sc_time& d) {
    delay = d;
    ev.notify(sc_core::SC_ZERO_TIME);
    return tlm::TLM_COMPLETED;
  }
  void run() {
    std::vector<uint8_t> buf(128);
    for (auto& op : ops) {
      wait(op.at - sc_core::sc_time_stamp());
      tlm::tlm_generic_payload p;
      auto* e = new AxiExt;
      e->beats = 16;
      e->beat_bytes = 8;
      p.set_extension(e);
      p.set_address(op.addr);
      p.set_command(op.write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
      p.set_data_ptr(buf.data());
      p.set_data_length(128);
      p.set_streaming_width(128);
      tlm::tlm_phase ph = tlm::BEGIN_REQ;
      sc_time d = sc_core::SC_ZERO_TIME;
      const sc_time t0 = sc_core::sc_time_stamp();
      if (m_axi->nb_transport_fw(p, ph, d) == tlm::TLM_COMPLETED) {
        wait(d);
      } else {
        wait(ev);
        wait(delay);
      }
      op.latency = sc_core::sc_time_stamp() - t0;
    }
  }
};

}  // namespace

// A posted write is answered once the controller holds its data: 128 bytes over the 64-bit
// controller port at 355 MHz (45.07 ns), rounded up to the DRAM clock, then the pipeline
// (26 clocks = latency_cycles 40 - tRCD - CL). A read of a closed row is answered when its
// last beat has left the controller port: data from ACT + tRCD + CL, through the pipeline,
// 128 bytes at the port rate.
TEST(DdrDevice, PostedWriteIsAnsweredWhenTheDataIsIn) {
  DdrParams dp;
  dp.device = true;
  DdrController ddr("ddr", dp);
  Probe probe("probe");
  probe.m_axi.bind(ddr.s_axi[DdrController::kHp0]);
  const sc_time t0(1, sc_core::SC_US), t1(3, sc_core::SC_US);
  probe.ops.push_back({0x10000000, true, t0, {}});
  probe.ops.push_back({0x20001000, false, t1, {}});  // bank 1: closed (the write opened bank 0)
  sc_core::sc_start();
  const double T = 1e6 / dp.clock_mhz;                 // ps per DRAM clock
  const double xfer = 128 * 1e6 / (dp.port_clock_mhz * dp.port_bits / 8);  // ps
  const double pipe = dp.pipeline_cycles * T;
  ASSERT_EQ(dp.pipeline_cycles, 26u);
  const double w0 = t0.to_seconds() * 1e12;
  const double w_ready = std::ceil((w0 + xfer) / T - 1e-6) * T;
  EXPECT_NEAR(probe.ops[0].latency.to_seconds() * 1e12, w_ready + pipe - w0, 1.0);
  const double r0 = t1.to_seconds() * 1e12;
  const double c0 = std::ceil(r0 / T - 1e-6);           // ACT
  const double first = (c0 + 7 + 7) * T + pipe;          // first data out of the pipeline
  const double last = (c0 + 7 + 12 + 7 + 4) * T + pipe;  // last data
  const double expect = std::max(last, first + xfer) - r0;
  EXPECT_NEAR(probe.ops[1].latency.to_seconds() * 1e12, expect, 1.0);
  EXPECT_LT(probe.ops[0].latency, probe.ops[1].latency);
}

// Both models move the same data through the same sockets.
TEST(DdrDevice, DataIsStoredAndStatsNamedAsBefore) {
  Config cfg;
  cfg.add_override("ddr.model=device");
  ZynqParams zp;
  zp.read(cfg);
  ZynqPs ps("ps", zp);
  TrafficParams tp;
  tp.enable = true;
  tp.read_fraction = 0.5;
  tp.total_bytes = 64 << 10;
  tp.base = 0x10000000;
  TrafficGen tg("tg", tp, 0);
  tg.m_axi.bind(ps.s_axi_hp[0].s_axi);
  sc_core::sc_start();
  EXPECT_TRUE(tg.done());
  EXPECT_EQ(tg.bytes(), 64u << 10);
  EXPECT_EQ(tg.errors, 0u);
  const auto& st = ps.ddr.port_stats(2);
  EXPECT_EQ(st.read_bytes + st.write_bytes, 64u << 10);
  ASSERT_NE(ps.ddr.scheduler(), nullptr);
  const auto& s = ps.ddr.scheduler()->stats();
  EXPECT_EQ(s.hits + s.misses + s.conflicts, (64u << 10) / 128);
  EXPECT_GT(s.hits, s.misses);  // a sequential stream stays in its rows
}

// ---- UG585's efficiencies, from the access patterns alone ------------------------------

namespace {

struct Pattern {
  const char* name;
  double ug585;     // UG585 ch. 10 "DDR Efficiency", four HP masters, percent
  double expect;    // what the device model gives (percent)
  double tol;       // points
};

// The UG585 set-up (ddr_bw_ug585.ini): four HP masters at 150 MHz saturating DDR3-1050.
// Efficiency = bytes moved / (time x peak). Where the model meets UG585 within 3 points the
// expectation is UG585's figure; elsewhere it is the model's own, with UG585 beside it (see
// docs/DDR.md for why they differ).
double efficiency(const std::string& cfg_name, unsigned kb_per_master, const std::string& over = "") {
  Config cfg;
  const std::string dir = std::string(ZVP_TEST_DATA) + "/../../scenarios/configs/";
  cfg.load_file(dir + cfg_name);
  if (!over.empty()) cfg.load_file(dir + over);
  ZynqParams zp;
  zp.read(cfg);
  ZynqPs ps("ps", zp);
  std::vector<std::unique_ptr<TrafficGen>> tgs;
  for (unsigned i = 0; i < 4; ++i) {
    TrafficParams tp;
    tp.clock_mhz = zp.hp[i].clock_mhz;
    tp.seed = i + 1;
    tp.read(cfg, "tg.hp" + std::to_string(i), true);
    tp.total_bytes = uint64_t(kb_per_master) << 10;
    tgs.push_back(std::make_unique<TrafficGen>(("tg" + std::to_string(i)).c_str(), tp, int(i)));
    tgs.back()->m_axi.bind(ps.s_axi_hp[i].s_axi);
  }
  sc_core::sc_start();
  double bytes = 0, end = 0;
  for (auto& t : tgs) {
    bytes += double(t->bytes());
    end = std::max(end, t->finish_time().to_seconds());
  }
  return 100.0 * bytes / end / zp.ddr.peak_bytes_per_s();
}

void PrintTo(const Pattern& p, std::ostream* os) { *os << p.name; }

class DdrEfficiency : public ::testing::TestWithParam<Pattern> {};
class DdrEfficiencyWindow : public ::testing::TestWithParam<Pattern> {};

}  // namespace

TEST_P(DdrEfficiency, EmergesFromThePattern) {
  const Pattern& p = GetParam();
  const double e = efficiency(std::string("ddr_bw_eff_") + p.name + ".ini", 2048);
  EXPECT_NEAR(e, p.expect, p.tol) << p.name << " (UG585 " << p.ug585 << " %)";
  // Refresh alone bounds every pattern: 1 - tRFC / tREFI = 96.7 %.
  EXPECT_LT(e, 100.0 * (1.0 - 139.0 / 4160.0) + 0.05);
}

INSTANTIATE_TEST_SUITE_P(Ug585, DdrEfficiency,
                         ::testing::Values(Pattern{"seq_rd", 97, 97, 3},      // meets UG585
                                           Pattern{"rand_rd", 92, 86.8, 1.5},
                                           Pattern{"seq_wr", 90, 96.0, 1.5},
                                           Pattern{"rand_wr", 87, 74.4, 1.5},
                                           Pattern{"seq_mix", 87, 87, 3},     // meets UG585
                                           Pattern{"rand_mix", 79, 74.1, 1.5}),
                         [](const ::testing::TestParamInfo<Pattern>& i) { return std::string(i.param.name); });

// The same patterns with ddr_device_window.ini (bank_ready over the oldest 8 store entries,
// calibrated to the random reads; one write data path per port). Sequential writes stay above
// UG585 (docs/DDR.md).
TEST_P(DdrEfficiencyWindow, EmergesFromThePattern) {
  const Pattern& p = GetParam();
  const double e = efficiency(std::string("ddr_bw_eff_") + p.name + ".ini", 2048, "ddr_device_window.ini");
  EXPECT_NEAR(e, p.expect, p.tol) << p.name << " (UG585 " << p.ug585 << " %)";
}

INSTANTIATE_TEST_SUITE_P(Ug585, DdrEfficiencyWindow,
                         ::testing::Values(Pattern{"seq_rd", 97, 97, 3},      // meets UG585
                                           Pattern{"rand_rd", 92, 92, 3},     // calibrated
                                           Pattern{"seq_wr", 90, 94.7, 1.5},
                                           Pattern{"rand_wr", 87, 87, 3},     // meets UG585
                                           Pattern{"seq_mix", 87, 87, 3},     // meets UG585
                                           Pattern{"rand_mix", 79, 79, 3}),   // meets UG585
                         [](const ::testing::TestParamInfo<Pattern>& i) { return std::string(i.param.name); });
