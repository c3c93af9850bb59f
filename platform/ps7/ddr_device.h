// DRAM device timing under the DDR controller (ddr.model = device): one rank of banks (and,
// for DDR4, bank groups), the row each bank has open, and the JEDEC constraints between the
// commands the controller issues (ACT, PRE, RD, WR, REF). Pure C++, no SystemC: time is in
// DRAM clock cycles. The controller asks plan() when a transaction's commands could go out
// and commit()s the plan it chose; the device only checks and records timing, the data lives
// in the controller's SparseMemory (timing apart from storage, as in DRAMSys).
//
// Values: JEDEC JESD79-3 (DDR3) / JESD79-4 (DDR4) rules; the numbers of the part in use come
// from the config (scenarios/configs/platform/*.ini name the datasheet and speed bin).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace zvp {

class Config;

// Timing parameters in DRAM clocks (datasheet ns / tCK, rounded up, and at least the nCK
// minimums). Where DDR4 distinguishes the same bank group (_l) from another (_s), DDR3 has
// one value and bank_groups = 1 makes the two equal.
struct DdrTiming {
  unsigned bl = 8;       // burst length (beats); a column command holds the data bus bl/2 clocks
  unsigned cl = 7;       // CAS (read) latency
  unsigned cwl = 6;      // CAS write latency
  unsigned rcd = 7;      // ACT to RD/WR
  unsigned rp = 7;       // PRE to ACT
  unsigned ras = 20;     // ACT to PRE
  unsigned rc = 27;      // ACT to ACT, same bank
  unsigned wr = 8;       // end of write data to PRE (write recovery)
  unsigned wtr_s = 4;    // end of write data to RD, other bank group (DDR3: any)
  unsigned wtr_l = 4;    // end of write data to RD, same bank group
  unsigned rtp = 4;      // RD to PRE
  unsigned rrd_s = 6;    // ACT to ACT, other bank group (DDR3: any other bank)
  unsigned rrd_l = 6;    // ACT to ACT, same bank group
  unsigned faw = 27;     // window holding at most four ACTs
  unsigned ccd_s = 4;    // column command to column command, other bank group
  unsigned ccd_l = 4;    // same bank group
  unsigned rfc = 139;    // REF to ACT
  unsigned refi = 4160;  // average refresh interval

  void read(Config& cfg, const std::string& section);
  unsigned rd_to_wr() const { return cl + bl / 2 + 2 - cwl; }  // RD to WR command (tRTW)
};

struct DramAddr {
  unsigned bank = 0;  // 0..banks-1; its bank group is bank % bank_groups
  uint32_t row = 0;
  uint32_t col = 0;
};

// Geometry and the mapping of a physical byte address onto bank, row and column.
struct DdrGeometry {
  enum Map { kRowBankCol, kBankRowCol };
  unsigned bus_bytes = 4;
  unsigned banks = 8;
  unsigned bank_groups = 1;
  unsigned columns = 1024;
  uint64_t rows = 32768;
  Map map = kRowBankCol;
  bool bank_xor = false;  // bank ^= low row bits (permutation interleaving)

  uint64_t page_bytes() const { return uint64_t(columns) * bus_bytes; }
  DramAddr decode(uint64_t addr) const;
};

// One rank: bank states and the timing of the command history that matters.
class DramDevice {
 public:
  enum Outcome : uint8_t { kHit = 0, kMiss = 1, kConflict = 2 };  // row open / closed / other row
  struct Plan {
    int64_t pre = -1, act = -1;  // -1: not needed
    int64_t cas0 = 0, casn = 0;  // first and last column command
    unsigned n = 1;
    bool write = false;
    Outcome outcome = kHit;
    int64_t data_start = 0;      // first data clock on the bus
    int64_t data_end = 0;        // clock after the last data
    // What bounded the first column command (for the attribution of the DRAM's clocks): the
    // row (ACT + tRCD, the ACT after tRP, tRAS, tRC, tRRD, tFAW or tRFC), the previous column
    // command (tCCD) and the bus direction (tWTR after a write, tRTW after a read).
    int64_t row_cas = 0, ccd_cas = 0, turn_cas = 0;
    int64_t data_cas = 0;  // the write data reach the controller's data path (0: no bound)
  };

  DramDevice(const DdrTiming& t, const DdrGeometry& g);

  // Earliest commands for n column accesses (bursts of bl) to a, none before `from`, the first
  // column command not before `cas_from`.
  Plan plan(const DramAddr& a, bool write, unsigned n, int64_t from, int64_t cas_from = 0) const;
  void commit(const DramAddr& a, const Plan& p);
  // Closes the bank's row at the earliest legal cycle at or after `from` (auto-precharge).
  void precharge(unsigned bank, int64_t from);
  // All-bank refresh starting no earlier than `from`: precharge all, REF, tRFC.
  // Returns the cycle the banks can be activated again; *ref_at is the REF command's cycle.
  int64_t refresh(int64_t from, int64_t* ref_at = nullptr);

  bool row_open(unsigned bank, uint32_t row) const { return bank_[bank].open && bank_[bank].row == row; }
  const DdrTiming& timing() const { return t_; }
  const DdrGeometry& geometry() const { return g_; }

 private:
  struct Bank {
    bool open = false;
    uint32_t row = 0;
    int64_t act = -1000000;   // last ACT
    int64_t pre_ok = 0;       // earliest PRE (tRAS, tRTP, tWR)
    int64_t act_ok = 0;       // earliest ACT (tRP, tRC, tRFC)
  };
  unsigned bg(unsigned bank) const { return bank % g_.bank_groups; }
  int64_t earliest_act(unsigned bank, int64_t t) const;

  DdrTiming t_;
  DdrGeometry g_;
  std::vector<Bank> bank_;
  std::array<int64_t, 4> acts_{{-1000000, -1000000, -1000000, -1000000}};  // last four ACTs
  unsigned act_i_ = 0;
  int64_t last_act_ = -1000000;
  unsigned last_act_bg_ = 0;
  int64_t last_cas_ = -1000000;
  unsigned last_cas_bg_ = 0;
  int64_t last_rd_ = -1000000;      // last RD command
  int64_t last_wr_ = -1000000;      // last WR command
  unsigned last_wr_bg_ = 0;
};

}  // namespace zvp
