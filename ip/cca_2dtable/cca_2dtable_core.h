// One-scan connected component analysis with complete labeling (2D-table design).
// Thesis chapter 4, sections 4.3-4.4: Provisional Labeling (Figure 4.8), 2D binary table with
// updating capability and Translator LUT (Figure 4.9), Features extractor for bounding boxes
// (Figure 4.10) and the Slice module of the system of Figure 4.7.
//
// Pure C++, cycle-stepped: tick() is one rising edge of the accelerator clock. The core talks to
// the rest of the platform through four AXI4-Stream FIFOs (s_axis: binary pixels in, m_axis:
// provisionally labeled pixels out, s_axis_slice / m_axis_slice: the second pass through the
// Slice), its AXI4-Lite RegBank and irq().
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "ip/cca_2dtable/cca_2dtable_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"
#include "platform/sc/trace_probes.h"

namespace zvp {

class StatsRegistry;

struct Cca2dConfig {
  unsigned width = 640;      // m, pixels per row; sizes the (m-2)-deep line FIFO
  unsigned height = 480;     // n, rows per frame
  unsigned num_labels = 64;  // N_L: 2D table is N_L x N_L, labels 0..N_L-1
  // How the Update Row Controller of Figure 4.9 closes row i (see README):
  //  LeadingOne (the thesis's structure): the row's Leading-one module picks the lowest set
  //    column j of row i not transferred yet, and T[i][j] transfers row j into row i, one
  //    column per edge; the row is complete at the edge that finds no such column left.
  //  WholeRow: the AND-OR logic ORs every row j with T[i][j] = 1 into the Updating Row bus at
  //    once and the controller writes it back until it equals row i.
  enum class Update { LeadingOne, WholeRow };
  Update update = Update::LeadingOne;
  // WholeRow only: the Updating Row bus goes through a register before the comparator, 2 edges
  // per row evaluation. false: the AND-OR tree and the comparator settle in one edge.
  bool registered_update_row = true;

  static constexpr unsigned kMinWidth = 3;     // the line FIFO needs m-2 >= 1
  static constexpr unsigned kMaxDim = 4096;    // row/column fields of the feature banks
  static constexpr unsigned kMaxLabels = 256;  // a label travels in one byte of the stream

  // Throws std::invalid_argument naming the parameter, its value and what is accepted.
  void validate() const;
  // Checks a binary frame of w x h pixels (row-major) against this configuration: the size must
  // be the configured one and every pixel 0 or 1. Throws std::invalid_argument otherwise.
  void validate_frame(const std::vector<uint8_t>& pixels, unsigned w, unsigned h) const;
};

// The registered outputs of the Provisional Labeling circuit (Figure 4.8), as seen by the
// 2D table's Writing Controller and the Features extractor one edge after the decision.
struct CcaLabelSignals {
  bool strobe = false;     // a pixel (foreground or not) left the decision stage
  bool valid = false;      // Valid: the pixel is foreground and Label_A/Label_B hold its labels
  bool new_label = false;  // New_Label: Label_A = Label_B is a freshly assigned label
  bool last = false;       // Last: the last pixel of the frame
  uint8_t label_a = 0;
  uint8_t label_b = 0;
  uint16_t row = 0;
  uint16_t col = 0;
};

// Provisional Labeling (Figure 4.8): input register, Decision Logic with the modified
// 4-connected neighbourhood {left, up, up-right} and the window R_left -> FIFO(m-2) -> R_up.
class CcaProvisionalLabeling {
 public:
  explicit CcaProvisionalLabeling(const Cca2dConfig& cfg);
  void start_frame();  // clears the window, the line FIFO and the label counter

  // One edge. Takes the pixel in the input register through the Decision Logic when m_axis has
  // room (pushing the labeled beat), then refills the input register from s_axis.
  // Returns the signals registered at this edge (strobe = false when nothing was decided).
  CcaLabelSignals tick(AxisFifo& s_axis, AxisFifo& m_axis);

  bool frame_done() const { return decided_ == total_; }
  unsigned labels_used() const { return next_label_; }

  // Per-frame counters (reset by start_frame()).
  uint64_t stall_cycles = 0;   // a pixel waited in the input register because m_axis was full
  uint64_t starve_cycles = 0;  // a pixel was wanted from s_axis and none was there
  uint64_t fg_pixels = 0;
  uint64_t collisions = 0;    // Label_A != Label_B
  uint64_t overflows = 0;     // new-label requests with all N_L labels in use
  uint64_t frame_errors = 0;  // TLAST missing on the last pixel or present on another one
  uint64_t bad_pixels = 0;    // input values other than 0 and 1

 private:
  static constexpr uint16_t kFg = 0x100;  // window entry: foreground flag | label
  unsigned width_, num_labels_;
  uint64_t total_;
  std::vector<uint16_t> fifo_;  // (m-2)-deep line FIFO, circular
  unsigned head_ = 0;           // oldest entry = label of the up-right pixel
  uint16_t r_left_ = 0, r_up_ = 0;
  unsigned next_label_ = 0;
  // Input register.
  bool s1_valid_ = false;
  uint8_t s1_pixel_ = 0;
  uint64_t accepted_ = 0, decided_ = 0;
  unsigned row_ = 0, col_ = 0;  // position of the next pixel to decide
};

// 2D binary table (Figure 4.9): N_L x N_L flip-flops, Writing Controller, Update Row Controller
// with the AND-OR logic and a Leading-one module per row, and the Translator LUT.
class Cca2dTable {
 public:
  Cca2dTable(unsigned num_labels, Cca2dConfig::Update update, bool registered_update_row);
  void clear();                          // synchronous clear of the register file
  void write(const CcaLabelSignals& s);  // Writing Controller, one edge
  void start_update() {
    row_ = 0;
    upd_valid_ = false;
    std::fill(done_.begin(), done_.end(), 0);
  }
  // One edge of the Update Row Controller; true once the last row has been found updated.
  bool update_step();
  void start_lut_write() { row_ = 0; }
  // One edge of the Translator LUT write (row -> leading one); true after the last row.
  bool lut_write_step();

  // Asynchronous read; the address bus is log2(N_L) bits wide.
  uint8_t translate(uint8_t label) const { return lut_[label & (n_ - 1)]; }
  bool bit(unsigned i, unsigned j) const { return (t_[i * words_ + j / 64] >> (j % 64)) & 1u; }
  unsigned num_labels() const { return n_; }
  unsigned objects() const { return objects_; }  // rows with a leading one on the diagonal

 private:
  unsigned leading_one(unsigned row) const;  // lowest set column, 0 for an empty row
  bool update_step_leading_one();
  bool update_step_whole_row();
  unsigned n_, words_;
  std::vector<uint64_t> t_;  // row-major bit matrix, words_ words per row
  Cca2dConfig::Update mode_;
  bool registered_;
  std::vector<uint64_t> upd_;  // WholeRow: the Updating Row bus (or its register)
  bool upd_valid_ = false;     // WholeRow: the register holds the AND-OR result for row_
  std::vector<uint64_t> done_;  // LeadingOne: columns of row_ already transferred
  std::vector<uint8_t> lut_;   // Translator LUT, log2(N_L) bits per entry
  unsigned row_ = 0;
  unsigned objects_ = 0;
};

// Bounding box of one label, as held in the four LUT memory banks of Figure 4.10.
struct CcaBox {
  uint16_t min_row = 0, max_row = 0, min_col = 0, max_col = 0;
};

// Features extractor (Figure 4.10): four dual-port banks addressed by label, updated once per
// foreground pixel, then corrected through the Translator LUT by the Scanning Labels block.
class CcaFeatures {
 public:
  explicit CcaFeatures(unsigned num_labels) : banks_(num_labels) {}
  void pixel(const CcaLabelSignals& s);  // first phase, one edge per labeled pixel
  void start_scan() { scan_ = 0; }
  // One edge of Scanning Labels over labels 0..used-1; true after the last one.
  bool scan_step(const Cca2dTable& table, unsigned used);
  const CcaBox& box(unsigned label) const { return banks_[label]; }

 private:
  std::vector<CcaBox> banks_;
  unsigned scan_ = 0;
};

// Slice (Figure 4.7): splits each provisionally labeled beat of the second pass into pixel and
// label, translates the label through the Translator LUT and concatenates it again.
class CcaSlice {
 public:
  explicit CcaSlice(uint64_t frame_pixels) : frame_pixels_(frame_pixels) {}
  // One edge; true when the last beat of a frame left at this edge.
  bool tick(AxisFifo& in, AxisFifo& out, const Cca2dTable& table, bool lut_valid);
  bool in_frame() const { return pos_ != 0; }

  uint64_t beats = 0;
  uint64_t frames = 0;
  uint64_t stall_cycles = 0;  // a beat waited because m_axis_slice was full
  uint64_t wait_cycles = 0;   // a beat waited because no Translator LUT was valid yet

 private:
  uint64_t frame_pixels_;
  uint64_t pos_ = 0;
};

// The accelerator: Provisional Labeling + 2D table + Features extractor + Slice, the control
// unit sequencing the phases and the AXI4-Lite registers of cca_2dtable_regs.h.
class Cca2dTableCore final : public Tickable {
 public:
  enum class Phase { Idle, Labeling, Update, LutWrite, Scan };

  Cca2dTableCore(const Cca2dConfig& cfg, AxisFifo& s_axis, AxisFifo& m_axis, AxisFifo& s_axis_slice,
                 AxisFifo& m_axis_slice);
  Cca2dTableCore(const Cca2dTableCore&) = delete;
  Cca2dTableCore& operator=(const Cca2dTableCore&) = delete;

  void tick(uint64_t cycle) override;
  bool idle() const override;
  bool irq() const;

  RegBank& regs() { return regs_; }
  const Cca2dConfig& config() const { return cfg_; }
  Phase phase() const { return phase_; }
  // Its state for the timeline and the VCD (platform/sc/trace_probes.h).
  std::vector<StateProbe> probes() const;
  bool done() const { return phase_ == Phase::Idle && !start_req_; }
  const Cca2dTable& table() const { return table_; }
  const CcaFeatures& features() const { return feat_; }
  const CcaProvisionalLabeling& labeling() const { return pl_; }
  const CcaSlice& slice() const { return slice_; }

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

  // Per-frame counters of the last frame (also in the registers).
  uint64_t labels_used = 0;
  uint64_t objects = 0;
  uint64_t label_cycles = 0;     // START edge .. last 2D-table write = n*m + 2 + stall + starve
  uint64_t update_cycles = 0;    // Update Row Controller edges
  uint64_t lut_wait_cycles = 0;  // LUT write held while the Slice was inside the previous frame
  uint64_t lut_cycles = 0;       // Translator LUT write edges (N_L)
  uint64_t scan_cycles = 0;      // Scanning Labels edges (labels_used)
  uint64_t total_cycles = 0;     // START edge .. DONE edge
  uint64_t stall_cycles = 0;
  uint64_t starve_cycles = 0;
  uint64_t collisions = 0;
  uint64_t overflows = 0;
  // Cumulative.
  uint64_t frames = 0;
  uint64_t busy_cycles = 0;
  uint64_t work_cycles = 0;  // busy cycles neither stalled, starved nor waiting for the Slice
  uint64_t overflow_frames = 0;
  uint64_t frame_errors = 0;
  uint64_t bad_pixels = 0;

 private:
  void start_frame();
  void end_labeling();
  void finish_frame();
  void raise(uint32_t status_bits);

  Cca2dConfig cfg_;
  AxisFifo& s_axis_;
  AxisFifo& m_axis_;
  AxisFifo& s_axis_slice_;
  AxisFifo& m_axis_slice_;
  RegBank regs_;
  CcaProvisionalLabeling pl_;
  Cca2dTable table_;
  CcaFeatures feat_;
  CcaSlice slice_;
  CcaLabelSignals sig_;  // labeling outputs registered at the previous edge
  Phase phase_ = Phase::Idle;
  bool start_req_ = false;
  bool lut_valid_ = false;   // a complete Translator LUT, not yet used up by a Slice frame
  bool feat_valid_ = false;  // bounding boxes corrected
  bool irq_en_ = false;      // CTRL.IRQ_EN
  bool completion_ = false;  // STATUS.COMPLETION
};

// The artificial worst case of section 4.4.2 as a binary frame (row-major, 0/1): one object
// whose `labels` provisional labels form a single collision chain 0-1-...-(labels-1), every
// label k > 0 colliding with label k-1 only. Built from vertical bars at columns 0, 2, 4, ...
// (bar k gets label k in row 0) joined pairwise by one connector pixel at row labels-1-k, so
// bar k+1 ends where it meets bar k. Needs width >= 2*labels-1 and height >= labels.
std::vector<uint8_t> make_collision_chain_frame(unsigned width, unsigned height, unsigned labels);

}  // namespace zvp
