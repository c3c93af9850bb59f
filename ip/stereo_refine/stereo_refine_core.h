// Hardware refinement of the disparity stream, thesis section 3.2.3, for the all-hardware
// variants of Table 3.2 (section 3.4.2): asymmetric uniqueness check, hole filling with the
// larger of the nearest valid disparities in the row, 5x5 median (replicated borders).
// Golden model: stereo_refine() of ip/stereo/stereo_algo.h (bit-exact).
//
// Micro-architecture (row pipeline, one pixel per cycle in each stage):
//  - input: the disparities of a row enter a row slot while a table per candidate column y - d
//    is updated: discard_all counts the claimants (saturating at 2); keep_best (the check of
//    [78], input = the scored 32-bit stream of ip/stereo, stereo_regs.h) keeps the smallest word
//    score << 8 | d, i.e. the best score and, among equal scores, the first claimant of the row;
//  - check + fill: when the row is complete, a right-to-left pass marks the pixels whose
//    candidate was hit twice as holes and records the next valid value to the right, then a
//    left-to-right pass fills each hole with max(previous valid, next valid): 2*m cycles after
//    (keep_best: a pixel whose word is above its candidate's minimum is a hole)
//    the row's last pixel the filled row is ready (the check+fill stage handles one row at a time);
//  - median: a 5x5 window over the filled rows (line buffers, borders replicated) produces
//    output row r once filled row min(r+2, n-1) is ready, one pixel per cycle.
// `row_slots` filled rows are held (the five of the median window plus rows in flight); a row
// enters a slot only when the median no longer needs the row it held.
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "ip/stereo/stereo_regs.h"
#include "ip/stereo_rect/stereo_rect_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"
#include "platform/sc/trace_probes.h"

namespace zvp {

class StatsRegistry;

struct StereoRefineConfig {
  unsigned width = 640, height = 480;
  unsigned row_slots = 8;  // rows held (>= 6: five median rows + the row being received)
  uint8_t invalid = 255;   // marker of a discarded disparity (kStereoInvalid)
  StereoUniqueness uniqueness = StereoUniqueness::kDiscardAll;  // keep_best: 4-byte s_axis
  void validate() const;
};

class StereoRefineCore final : public Tickable {
 public:
  StereoRefineCore(const StereoRefineConfig& cfg, AxisFifo& s_axis, AxisFifo& m_axis);

  void tick(uint64_t cycle) override;
  bool idle() const override { return !running_ && !start_pending_; }
  RegBank& regs() { return regs_; }
  void start() { regs_.write(stereo_pp_regs::kCtrl, stereo_pp_regs::kCtrlStart); }
  bool busy() const { return running_ || start_pending_; }
  // Its state for the timeline and the VCD (platform/sc/trace_probes.h).
  std::vector<StateProbe> probes() const;
  const StereoRefineConfig& config() const { return cfg_; }

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

  uint64_t frames = 0, pixels_in = 0, pixels_out = 0, holes = 0;
  uint64_t busy_cycles = 0, out_stall_cycles = 0, slot_full_cycles = 0;

 private:
  void check_and_fill(uint8_t* row);
  uint8_t median_at(unsigned r, unsigned c);
  void median_row(unsigned r);
  const uint8_t* row_ptr(unsigned r) const {
    return &rows_[static_cast<size_t>(r % cfg_.row_slots) * cfg_.width];
  }

  StereoRefineConfig cfg_;
  AxisFifo& in_;
  AxisFifo& out_;
  RegBank regs_;
  std::vector<uint8_t> rows_;  // row_slots x width
  std::vector<uint8_t> hits_;
  std::vector<uint32_t> best_, words_;  // keep_best: minimum word per candidate, the row's words
  std::vector<uint64_t> ready_at_;  // per row: cycle from which the filled row is usable
  // Simulation shortcut (results and timing unchanged): the medians of an output row are
  // computed together when its first pixel leaves (its five filled rows are ready and stay in
  // their slots until the row is done), as a sorting network over all columns at once.
  std::vector<uint8_t> med_row_;    // medians of output row med_of_
  unsigned med_of_ = ~0u;
  std::vector<uint8_t> med_pad_;    // the five rows, borders replicated, 2 + width + 2 + 64 each
  std::vector<uint8_t> med_net_;    // comparators (lower, upper wire) of the network
  bool start_pending_ = false, running_ = false;
  unsigned in_row_ = 0, in_col_ = 0, out_row_ = 0, out_col_ = 0;
  uint64_t fill_free_ = 0;  // cycle the check+fill stage is free again
};

}  // namespace zvp
