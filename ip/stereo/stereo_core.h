// Cycle-stepped model of the Disparity computation block of thesis section 3.3.1
// (Figures 3.6-3.13): Image Buffers, Transformation, MC buffers, Buffers for weights,
// Compute Weights, Window Selection, Compute Dissimilarity and SelectMin, as one HLS loop
// pipelined with initiation interval h = dr / Pl.
//
// Streams (AXI4-Stream, one pixel per beat, TDATA[7:0]):
//   s_axis_left  - reference (left, R) luma, raster order
//   s_axis_right - candidate (right, C) luma, raster order
//   m_axis       - disparity dmin..dmax, TUSER=1 on the first and TLAST=1 on the last pixel
// Timing and border rules: README.md and stereo_core.cpp.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ip/stereo/stereo_algo.h"
#include "ip/stereo/stereo_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"
#include "platform/sc/trace_probes.h"

namespace zvp {

class StatsRegistry;

struct StereoCoreConfig {
  // Frame geometry: reset values of WIDTH (m) and HEIGHT (n).
  unsigned width = 640;
  unsigned height = 480;
  unsigned max_width = 0;      // pixels per row the line buffers are built for; 0: width
  unsigned wt = 5;             // support window WT
  unsigned w = 5;              // aggregation window W
  unsigned dmin = 0;           // reset value of DMIN
  unsigned dmax = 31;          // reset value of DMAX; also the reach of the right-channel buffers
  unsigned pl = 2;             // parallelism level Pl (disparities per cycle)
  unsigned diss_int_bits = 0;  // see StereoParams
  unsigned diss_frac_bits = 6;
  // m_axis format (stereo_regs.h, stereo_stream): false: one byte per pixel, the disparity;
  // true: 32-bit words, disparity | minD << 8 (minD saturated to 24 bits), for the keep_best
  // uniqueness check. The stream's width follows (1 or 4 bytes).
  bool score_out = false;
  // Simulation only (results and cycles identical): true evaluates every dissimilarity level
  // in its own partition with the shift codes of Figure 3.12, as written; false (default)
  // computes all levels of a pixel together as products, vectorised (tests hold both equal).
  bool reference_eval = false;

  unsigned dr() const { return dmax - dmin + 1; }
  unsigned h() const { return dr() / pl; }
  unsigned line_width() const { return max_width ? max_width : width; }
  // Loop iterations before the first output (Figure 3.7): m*(WT-1)/2 + (WT-1)/2 + m*(W-1)/2 +
  // (W-1)/2, the delay from a pixel entering to its aggregation window being complete.
  uint64_t latency() const { return latency_for(width); }
  uint64_t latency_for(unsigned m) const;
  // (n*m + latency) * h: the frame length without stalls.
  uint64_t frame_cycles() const {
    return (static_cast<uint64_t>(width) * height + latency()) * h();
  }
  StereoParams algo() const;
  void validate() const;  // throws std::invalid_argument naming parameter, value, accepted
};

// One buffer of Figure 3.8: `rows` x `cols` registers (element 0,0 is the newest) and a line
// buffer of m - cols words, each packing rows-1 elements, used as a FIFO (read-first: a word
// spends m - cols iterations in it). Elements are byte records of a fixed size (a pixel, or a
// census vector with its costs). Register (r, c) therefore holds the element pushed r*m + c
// iterations ago (or the reset value): the model keeps the buffer as that delay line, a ring of
// the last (rows-1)*m + cols elements in which a push writes one element (twice, so that a
// row's columns never wrap) instead of shifting every register and line word.
class StereoWindowBuffer {
 public:
  void configure(unsigned rows, unsigned cols, unsigned elem_bytes, unsigned max_row_period);
  // Starts a frame with rows `row_period` (m) elements apart; every register and line word
  // takes the reset value `fill` (elem_bytes bytes).
  void start(unsigned row_period, const uint8_t* fill);
  void push(const uint8_t* elem);  // one loop iteration
  // Register (r, c): row r (0 = newest row), column c (0 = newest). Columns of one row are
  // contiguous: at(r, c + k) == at(r, c) + k * elem_bytes.
  const uint8_t* at(unsigned r, unsigned c) const {
    return &ring_[(head_ + static_cast<size_t>(r) * period_ + c) * elem_];
  }
  unsigned rows() const { return rows_; }
  unsigned cols() const { return cols_; }

 private:
  unsigned rows_ = 0, cols_ = 0, elem_ = 0;
  size_t period_ = 0;  // m of the frame
  size_t len_ = 0;     // elements in the delay line: (rows - 1) * m + cols
  size_t head_ = 0;    // ring slot of the newest element; each is also stored at slot + len_
  std::vector<uint8_t> ring_;
};

class StereoCore final : public Tickable {
 public:
  StereoCore(const StereoCoreConfig& cfg, AxisFifo& s_axis_left, AxisFifo& s_axis_right,
             AxisFifo& m_axis);

  void tick(uint64_t cycle) override;
  bool idle() const override { return !running_ && !start_pending_; }

  RegBank& regs() { return regs_; }
  bool irq() const;
  // Firmware-equivalent helper: writes CTRL.START.
  void start() { regs_.write(stereo_regs::kCtrl, stereo_regs::kCtrlStart); }
  bool busy() const { return running_ || start_pending_; }
  // Its state for the timeline and the VCD (platform/sc/trace_probes.h).
  std::vector<StateProbe> probes() const;
  const StereoCoreConfig& config() const { return cfg_; }

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

  // Statistics.
  uint64_t frames = 0;
  uint64_t busy_cycles = 0;    // cycles inside a frame (first to last cycle, inclusive)
  uint64_t starve_cycles = 0;  // cycles the loop waited for a left or right pixel
  uint64_t stall_cycles = 0;   // cycles the loop waited for room on m_axis
  uint64_t pixels_in = 0;      // pixel pairs read
  uint64_t pixels_out = 0;     // disparities written
  uint64_t iterations = 0;     // loop iterations completed
  uint64_t partitions = 0;     // ComputeDissimilarity + SelectMin passes (Pl levels each)
  uint64_t num_overflows = 0;  // dissimilarity numerators that wrapped the integer bits
  uint64_t last_frame_cycles = 0;
  uint64_t last_frame_start = 0;  // cycle of the first cycle of the last frame
  uint64_t last_frame_end = 0;    // cycle in which the last disparity was pushed

 private:
  // A weight code of Figure 3.12 as shifts, (x << sh) - (x << sub_sh), without branches:
  // sub_mask selects the subtraction (code 12), keep_mask is 0 for the code 0.
  struct ShiftCode {
    uint8_t sh = 0, sub_sh = 0;
    uint32_t sub_mask = 0, keep_mask = 0;
  };
  static uint32_t shift_mul(uint32_t x, const ShiftCode& c) {
    return ((x << c.sh) - ((x << c.sub_sh) & c.sub_mask)) & c.keep_mask;
  }

  bool begin_frame(uint64_t cycle);
  void end_frame(uint64_t cycle);
  void fetch_stage(uint8_t left, uint8_t right);
  void transform(const StereoWindowBuffer& win, bool in_frame, uint8_t* vec) const;
  void compute_partition(unsigned k);
  void dissimilarities();
  uint64_t dissimilarity_reference(unsigned dd);

  StereoCoreConfig cfg_;
  AxisFifo& in_l_;
  AxisFifo& in_r_;
  AxisFifo& out_;
  RegBank regs_;

  // Synthesis-time sizes.
  unsigned st_, s_, wt_, w_, pl_, h_, dr_;
  unsigned vec_len_;    // WT*WT census elements + 6 region counts
  unsigned vec_bytes_;  // vec_len_ padded to 16
  unsigned costs_off_;  // offset of the memoised costs in a left MC buffer element
  unsigned elem_l_;     // bytes of a left MC buffer element: vector + dr 16-bit costs
  unsigned int_bits_, frac_bits_;

  // Frame parameters latched at START.
  unsigned m_ = 0, n_ = 0, dmin_ = 0;
  uint64_t n_pix_ = 0, latency_ = 0, total_iters_ = 0, c_t_ = 0;

  // Figure 3.6 buffers.
  StereoWindowBuffer img_l_, img_r_;  // Image Buffers, WT x WT
  StereoWindowBuffer mc_l_, mc_r_;    // MC buffers: W x W left, W x (W + dmax) right
  StereoWindowBuffer wb_l_, wb_r_;    // Buffers for weights, same shapes as the MC buffers

  // Lookup tables of the combinational logic.
  uint8_t census_code_[511];      // WCV element (+16 bias) by pixel - centre + 255
  uint8_t weight_code_[256];      // ComputeWeights by |pixel - centre|
  ShiftCode shift_[17];           // by weight code
  ShiftCode shift_by_diff_[256];  // ComputeWeights and its shift code by |pixel - centre|
  std::vector<uint8_t> region_;   // AV region of each window register, 6 = centre
  std::vector<uint8_t> region_masks_;  // [6][32 or 256]: 1 where a register is in the region

  // Loop state.
  bool start_pending_ = false, running_ = false, done_ = false;
  uint64_t iter_ = 0;
  unsigned phase_ = 0;
  bool fetched_ = false, computed_ = false;
  std::vector<uint8_t> rec_l_, rec_r_, zero_l_, zero_r_;
  std::vector<uint8_t> w_ref_;  // ComputeWeights over the left window of the current pixel
  // ComputeWeights of the candidate windows (fast path): the window at column dmin of the right
  // buffers, computed once per iteration; the one of level dd is that of dd iterations before.
  // Per window position, a ring of wc_ring_ slots in falling iteration order, each slot stored
  // twice so that the dr levels of a pixel are adjacent.
  std::vector<uint8_t> w_cand_;
  unsigned wc_ring_ = 1;
  uint64_t wc_iter_ = 0;  // iterations whose candidate weights are in the ring
  uint64_t min_d_ = 0;
  bool fast_ok_ = false;
  uint64_t diss_[256] = {};  // dissimilarity of each level of the current pixel
  bool over_[256] = {};      // its numerator wrapped the integer bits
  unsigned min_idx_ = 0;
  uint8_t last_id_ = 0, last_dest_ = 0;
};

}  // namespace zvp
