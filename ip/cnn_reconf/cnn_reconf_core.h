// Cycle-stepped run-time reconfigurable CNN accelerator for non-uniform kernel sizes (thesis
// section 5.4.1, Figures 5.14, 5.15 and 5.16; Table 5.3).
//
// One tick is one clock edge. Data path, in order:
//   s_axis_ifmap (64 bit, DMA0 MM2S) -> unpacker (64/(8*T_M) positions per beat)
//   -> Reconfigurable buffer (Figure 5.14): RegArray of 50 16-bit registers packed as K lines of
//      K words of T_M bytes, and the Line Shift Buffer, one BRAM whose (K-1)*T_M-byte words hold
//      the K-1 emulated line buffers of depth W-K behind one pointer counter
//   -> Reconfigurable PE: T_N CEs of four ConvMACs + a final two-DSP chain (Figure 5.15)
//   -> Ofmaps store (pixel-wise accumulation across the ifmap groups of T_M)
//   -> ReLU & quantization -> optional 2x2 max pooling -> packing
//   -> m_axis_ofmap (64 bit, DMA0 S2MM).
// The Kernels store loads the T_N x T_M x K x K coefficients of a step from s_axis_kernel
// (64 bit, DMA1 MM2S) into one of two banks while the other bank feeds the CEs, so the reads of
// the next ifmaps and weights go on while the last results of a step are still in the CE, the
// Ofmaps store and ReLU. The steps of a layer stream back to back: the rows of the next frame
// that enter the buffer below the current one are masked like padding.
// Clock enable: a full output register freezes the buffer and the pipeline (back-pressure); a
// missing ifmap beat only stops the buffer (bubbles go down the pipeline).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ip/cnn_reconf/cnn_reconf_convmac.h"
#include "ip/cnn_reconf/cnn_reconf_dots.h"
#include "ip/cnn_reconf/cnn_reconf_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/bram.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"
#include "platform/sc/trace_probes.h"

namespace zvp {

class StatsRegistry;

struct CnnReconfConfig {
  unsigned t_n = 8;      // CEs = ofmaps in parallel (one output byte each in the ofmap stream)
  // Ifmaps per window (T_M) of each CE pattern: K <= 3 (K3), K = 4, 5 (K5), K = 6, 7 (K7). Each
  // CE holds the ConvMACs of the largest need: ceil(T_M/2) for K3, T_M for K5, 2 T_M for K7
  // (four for the thesis's 8/4/2). A position of the T_M ifmaps is T_M bytes of the 64-bit
  // ifmap beat: 1, 2, 4 or 8.
  unsigned t_m_k3 = 8, t_m_k5 = 4, t_m_k7 = 2;
  unsigned k_max = 7;    // largest kernel (the 50-register RegArray holds 7x7x2 bytes)
  unsigned w_max = 224;  // widest ifmap the Line Shift Buffer is sized for
  unsigned h_max = 224;  // tallest ifmap (Ofmaps store capacity w_max*h_max positions)
  unsigned dsp_budget = 2520;    // DSP slices of the device (XCZU9EG: 2520)
  unsigned bram36_budget = 912;  // 36 Kb block RAMs of the device (XCZU9EG: 912)
  std::string part = "xczu9eg";  // the device the two budgets are of
  // Evaluate every ConvMAC through its DSP netlist (slow; the default computes the same sums
  // as plain dot products over the same slots).
  bool netlist_eval = false;
  // Dot products through the portable int16 CE kernel even where the host's byte kernel runs
  // (the same totals; the tests compare the two).
  bool plain_dots = false;

  // T_M of the pattern kernel size k runs on (k = 1..7).
  unsigned tm_for(unsigned k) const;
  // ConvMACs per CE: the largest need of the patterns up to k_max.
  unsigned convmacs() const;
  // RegArray bytes: K x K words of T_M bytes, the largest over the patterns (100 bytes = the
  // 50 16-bit registers of Figure 5.14 for 8/4/2).
  unsigned regarray_bytes() const;
  // Line Shift Buffer word: the widest (K-1) x T_M bytes over K = 2..k_max (128 bits for 8/4/2).
  unsigned lsb_word_bytes() const;
  // DSP slices: T_N x (ConvMACs x 32 + final chain + 1 Ofmaps store accumulator).
  unsigned dsps() const;
  // Block RAM: the Line Shift Buffer (lsb_word_bytes x (W_MAX-2) words), the Ofmaps store
  // (H_MAX x W_MAX words of T_N 32-bit partial sums), the pooling line (ceil(W_MAX/2) words of
  // T_N bytes). The Kernels store is registers: the CEs read all T_N x T_M x K x K coefficients
  // of a step in every cycle.
  BramNeed bram() const;
  void validate() const;
};

struct CnnReconfLayer {
  unsigned m = 8, n = 8, h = 12, w = 12, k = 3;
  unsigned stride = 1;
  unsigned pad = 1;   // zero padding on each side
  bool pool = false;  // 2x2 max pooling after ReLU (ceil: a partial last window is kept)
  unsigned shift = 8;

  unsigned tm(const CnnReconfConfig& c) const;
  unsigned conv_h() const { return (h + 2 * pad - k) / stride + 1; }
  unsigned conv_w() const { return (w + 2 * pad - k) / stride + 1; }
  unsigned out_h() const { return pool ? (conv_h() + 1) / 2 : conv_h(); }
  unsigned out_w() const { return pool ? (conv_w() + 1) / 2 : conv_w(); }
  unsigned m_groups(const CnnReconfConfig& c) const { return (m + tm(c) - 1) / tm(c); }
  unsigned n_groups(const CnnReconfConfig& c) const { return n / c.t_n; }
  unsigned steps(const CnnReconfConfig& c) const { return m_groups(c) * n_groups(c); }
  uint64_t macs() const {  // useful multiply-accumulates of the layer
    return uint64_t{m} * n * k * k * conv_h() * conv_w();
  }
  void validate(const CnnReconfConfig& c) const;
};

// Table 5.3: BRAM need of the input line buffers for kernel size k and ifmap width w.
struct LineBufferBram {
  uint64_t bits = 0;     // theoretical: (K-1) lines x (W-K) words x T_M x 8 bits
  unsigned units18 = 0;  // 18 Kb BRAM units implemented
  double kbits() const { return bits / 1024.0; }
  double actual_kbits() const { return units18 * 18.0; }
  double underutilization() const { return units18 ? 1.0 - kbits() / actual_kbits() : 0.0; }
};
// This design: one simple-dual-port memory (512 x 36 per 18 Kb unit) whose word is the widest
// concatenation of the K-1 line words over the kernel sizes 1..k_max (128 bits), W-2 deep (the
// deepest emulated line, K = 2), the same BRAMs whatever K the layer uses.
LineBufferBram reconf_line_buffer_bram(unsigned k, unsigned w, unsigned k_max = 7);
// The traditional design: K-1 separate FIFOs of T_M bytes x (W-K), each in true-dual-port 18 Kb
// units (1K x 18).
LineBufferBram traditional_line_buffer_bram(unsigned k, unsigned w);
// 16-bit RegArray registers a kernel size uses (of 50): K*K words of T_M bytes.
unsigned regarray_registers_used(unsigned k);
constexpr unsigned kRegArrayRegisters = 50;

class CnnReconfCore final : public Tickable {
 public:
  CnnReconfCore(const CnnReconfConfig& cfg, AxisFifo& s_axis_ifmap, AxisFifo& s_axis_kernel,
                AxisFifo& m_axis_ofmap);

  void tick(uint64_t cycle) override;
  bool idle() const override { return !busy_ && !start_pending_; }

  RegBank& regs() { return regs_; }
  bool irq() const;
  // Writes the layer registers and START, as the driver does (validates first; throws).
  void start(const CnnReconfLayer& l);
  bool busy() const { return busy_; }
  // Its state for the timeline and the VCD (platform/sc/trace_probes.h).
  std::vector<StateProbe> probes() const;
  bool done() const;
  const CnnReconfConfig& config() const { return cfg_; }

  // Micro-architecture of the running layer, and what the core measured on it.
  unsigned lsb_depth() const { return lsb_depth_; }  // W-K words per emulated line
  unsigned lsb_word_bytes() const { return (lp_.k - 1) * tm_; }  // used by this layer
  unsigned lsb_pointer_wraps() const { return lsb_wraps_; }
  unsigned convmac_latency() const { return lat_cm_; }  // from the netlist
  unsigned pipeline_depth() const { return lat_cm_ + lat_tail_; }
  uint64_t measured_convmac_latency() const { return meas_cm_; }  // first window, in cycles
  uint64_t first_window_cycle() const { return first_win_cycle_; }
  bool byte_dots() const { return dots_bytes_ != nullptr; }  // the layer runs the byte CE kernel

  // Statistics.
  uint64_t busy_cycles = 0;
  uint64_t shift_cycles = 0;        // a position entered the buffer (from the stream or padding)
  uint64_t hold_cycles = 0;         // a window left, no new value needed (right border, last)
  uint64_t in_starve_cycles = 0;    // the buffer wanted an ifmap position and had none
  uint64_t kernel_wait_cycles = 0;  // a window waited for its Kernels store bank
  uint64_t out_stall_cycles = 0;    // data path frozen by the output stream
  uint64_t drain_cycles = 0;        // after the last window: pipeline and output draining
  uint64_t in_beats = 0;
  uint64_t kernel_beats = 0;
  uint64_t out_beats = 0;
  uint64_t windows = 0;  // T_M windows sent to the T_N CEs
  uint64_t macs = 0;     // DSP multiplies done (slots x T_N per window)
  uint64_t steps_done = 0;
  uint64_t layers_done = 0;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  struct Token {
    bool valid = false;
    unsigned mg = 0, ng = 0, r = 0, c = 0;
  };

  void begin_layer(uint64_t cycle);
  void load_kernels();
  // One cycle of a running layer whose T_M is TM.
  template <unsigned TM>
  void tick_tm(uint64_t cycle);
  // Ifmap unpacker: the next position's T_M values into dst, when a beat is there or a packed
  // beat has positions left (take_position_tm: the caller checked).
  template <unsigned TM>
  void take_position_tm(int16_t* dst);
  bool next_position(int16_t* dst);  // false (a starve) when no beat is available
  // Shifts the RegArray and the Line Shift Buffer by one position and returns word 0 of line 0,
  // where the new position's T_M values go.
  template <unsigned TM>
  int16_t* shift_room_tm();
  template <unsigned TM>
  void issue_window_tm(uint64_t cycle);
  // Calls f(s, t, src) for each window position (row s, column t) inside the ifmap; src points
  // at that position's T_M ifmap words in the RegArray.
  template <class F>
  void for_each_window_column(int y0, int x0, int j, F&& f) const;
  // The T_N CE totals of the window at (y0, x0), newest column j, into `out` (T_N): through the
  // ConvMAC slots (netlist_eval, mv ifmaps valid) or as dense dot products.
  void convmac_window(int y0, int x0, int j, unsigned mv, int32_t* out);
  template <unsigned TM>
  void dot_window(int y0, int x0, int j, int32_t* out);
  void advance_window_pointer();
  void update_window_need();
  void pipeline_exit(uint64_t cycle);
  void finalize(const Token& t, const int32_t* sums);
  template <unsigned TN>
  void finalize_tn(const Token& t, const int32_t* sums);
  void output_value(const uint8_t* v, unsigned r, unsigned c, unsigned ng);

  CnnReconfConfig cfg_;
  AxisFifo& in_;
  AxisFifo& kin_;
  AxisFifo& out_;
  RegBank regs_;

  // Layer (latched at START).
  CnnReconfLayer lp_;
  unsigned tm_ = 8, kk_ = 9, ppb_ = 1, steps_ = 0, mgs_ = 0, segs_ = 1;
  unsigned ho_ = 0, wo_ = 0, m_last_ = 0;
  uint64_t frame_ = 0, positions_ = 0, out_expected_ = 0, out_count_ = 0;
  bool busy_ = false, start_pending_ = false;
  uint64_t start_cycle_ = 0;
  unsigned cms_ = 4, bank_slots_ = 0, lsbw_ = 16;  // ConvMACs per CE, bank slots per CE, LSB word
  std::vector<unsigned> bounds_;
  uint64_t macs_per_window_ = 0;
  std::vector<uint8_t> row_inside_, col_inside_;  // per output row / column: window inside the ifmap

  // Ifmap unpacker: the bytes of the current beat (and room for an eight-value copy from any).
  int16_t cur_[16] = {};
  unsigned cur_left_ = 0, cur_idx_ = 0;
  uint64_t pos_in_frame_ = 0;

  // RegArray (50 x 16 bit = 100 bytes for 8/4/2): word (line l, position p) at values
  // (l*K + p)*T_M from ra_off_ in ra_buf_, one int16 per byte. Every line shifts by one word per
  // position, so the whole array slides down by T_M values: ra_off_ decreases and the K*K*T_M
  // values are copied back to the top of the buffer only when it reaches the bottom.
  std::vector<int16_t> ra_buf_;
  unsigned ra_off_ = 0, ra_top_ = 0, ra_len_ = 0, ra_pad_len_ = 0;  // ra_len_ = K*K*T_M
  const int16_t* ra() const { return ra_buf_.data() + ra_off_; }
  // Line Shift Buffer: one memory of lsb_depth_ words of (K-1)*T_M bytes, one pointer.
  std::vector<int16_t> lsb_;
  unsigned lsb_depth_ = 0, lsb_ptr_ = 0, lsb_wraps_ = 0;
  uint64_t shifted_ = 0;  // positions shifted in during the layer

  // Window pointer: step (and its ifmap/ofmap group), output row/column; need_ is the newest
  // position the window needs (its WindowValid compares the positions shifted in with it).
  unsigned ws_ = 0, ws_mg_ = 0, ws_ng_ = 0, wr_ = 0, wc_ = 0;
  uint64_t windows_total_ = 0, windows_issued_ = 0, need_ = 0;

  // Kernels store: two banks [T_N][ConvMACs][kSlotStride] int16 in ConvMAC slot order.
  std::vector<int16_t> kbank_[2];
  unsigned kl_step_ = 0, kl_bytes_ = 0, k_block_bytes_ = 0;
  bool kbank_full_[2] = {false, false};
  std::vector<uint16_t> kdest_;  // byte of the stream block (n, s, t, m order) -> bank index
  std::vector<uint16_t> wdest_;  // window index m*K*K + s*K + t -> slot index
  std::vector<cnn_reconf::ConvMacNetlist> netlists_;
  // Dot-product evaluation (netlist_eval off). Only a CE's total, the sum of its ConvMACs, leaves
  // the ConvMAC stage, so each CE's coefficients are a dense vector in the RegArray's own order
  // (line K-1-s, word K-1-t, ifmap m), padded with zeros to ra_pad_len_ (a multiple of 16), and
  // the coefficients of ifmaps beyond M are stored as zeros: a window inside the ifmap is one dot
  // product over the RegArray as it stands, a border window one per valid row and column range.
  std::vector<int16_t> kdot_[2];     // [T_N][ra_pad_len_]
  std::vector<uint16_t> kdot_dest_;  // byte of the stream block -> kdot_ index
  std::vector<uint8_t> kdot_m_;      // byte of the stream block -> its ifmap m in the group
  std::vector<int16_t> bord_;        // a border window's valid words, zeros elsewhere (ra_pad_len_)
  std::vector<int8_t> kbytes_[2];    // the same banks for the byte kernel: int8, quad layout
  // The T_N CE totals of the window values `win` (ra_pad_len_) with the coefficients of `bank`:
  // the byte kernel of the layer's shape when the host has one (banks in its layout), else the
  // padded kernel on the plain layout.
  cnn_reconf::CeBytesFn dots_bytes_ = nullptr;
  void ce_dots(const int16_t* win, unsigned bank, int32_t* out) const {
    if (dots_bytes_)
      dots_bytes_(win, kbytes_[bank].data(), out);
    else
      cnn_reconf::ce_dots_padded(win, kdot_[bank].data(), ra_pad_len_, ra_pad_len_, cfg_.t_n, out);
  }
  // Pipeline: ConvMAC stage (lat_cm_) then final chain + Ofmaps store + ReLU (lat_tail_). Both
  // advance together, so a window is one token in a ring of lat_cm_ + lat_tail_ slots with the
  // T_N CE totals (the final chain's sum of the ConvMAC outputs).
  unsigned lat_cm_ = 0, lat_tail_ = 0, head_ = 0;
  uint64_t advances_ = 0, first_win_advance_ = 0;
  std::vector<Token> ring_;
  std::vector<int32_t> vals_;  // (lat_cm_ + lat_tail_) x T_N CE totals
  std::vector<int16_t> win_;   // ConvMACs x kSlotStride window operands
  std::vector<int32_t> cm_out_;  // netlist evaluation: T_N x ConvMACs outputs
  uint64_t meas_cm_ = 0, first_win_cycle_ = 0;
  bool meas_taken_ = false, first_win_taken_ = false;

  // Ofmaps store: conv_h x conv_w x T_N partial sums.
  std::vector<int32_t> ofm_;
  // Pooling: one line of partial 2x2 maxima (out_w x T_N).
  std::vector<uint8_t> pool_line_;

  // Output register.
  AxisBeat out_reg_{};
  bool out_valid_ = false;
};

}  // namespace zvp
