// Cycle-stepped SIMD int8 CNN accelerator (thesis sections 5.2-5.3, Figures 5.2, 5.5, 5.7, 5.9,
// 5.10, 5.12; equations 16 and 17).
//
// One tick is one clock edge of the accelerator clock. Data path, in order:
//   s_axis_ifmap (T_M*16 bit: the T_M 16-bit IBuff streams side by side)
//   -> SIMD Buffer: T_M IBuffs, R_aux recoupling for odd nr, K-1 BRAM FIFOs of depth
//      FS-(K-1) behind an address generator, K rows of K-1 pair registers, Recognize Borders
//   -> SIMD CE: T_N PEs of N_DMAC DMACs (packed DSP48 multiplies of cnn_dsp.h, TWO24 adder chains)
//   -> Accumulate (local memory across the M/T_M steps) -> ReLU & Quantization -> Pooling
//   -> m_axis_ofmap (T_N*16 bit: T_N/2 Figure 5.3 words, split into 32-bit streams outside).
// Store Kernels loads the K*K*T_M*T_N coefficients of a step from s_axis_kernel (64-bit words of
// Figure 5.4) "in the meantime": two banks, the next step's coefficients load while the current
// step's windows use the other bank (kernel_banks = 1: one bank, reloaded after the last window). The data path has one clock enable: a full output register
// freezes it (back-pressure), a missing input beat only stops the buffer (bubbles go on).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ip/cnn_simd/cnn_ref.h"
#include "ip/cnn_simd/cnn_simd_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/bram.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"
#include "platform/sc/trace_probes.h"

namespace zvp {

class StatsRegistry;

struct CnnSimdConfig {
  unsigned t_m = 8;           // ifmaps in parallel (even: two per 32-bit word)
  unsigned t_n = 2;           // ofmaps in parallel (PEs; even)
  unsigned n_dmac = 2;        // DMACs per PE
  unsigned k_max = 3;         // largest kernel the buffer and the CE are built for
  unsigned fs_max = 112;      // largest FS the BRAM FIFOs are sized for (W = 224)
  unsigned h_max = 224;       // tallest ifmap the Accumulate memory holds (H_MAX x FS_MAX words)
  unsigned dsp_budget = 220;  // DSP slices of the device (XC7Z020: 220, XC7Z045: 900)
  unsigned bram36_budget = 140;  // 36 Kb block RAMs of the device (XC7Z020: 140, XC7Z045: 545)
  std::string part = "xc7z020";  // the device the two budgets are of
  // Store Kernels banks of K_MAX*K_MAX*T_M*T_N coefficients. 2: the next step's coefficients
  // load while the current step computes (the thesis's "in the meantime"); 1: a single bank,
  // reloaded once the last window of a step has left, so the fetch beyond the buffer latency
  // is exposed in every step.
  unsigned kernel_banks = 2;
  // How the SIMD CE is evaluated; the cycles are the same either way. true: every operand goes
  // through the packed DSP48 model of cnn_dsp.h (dsp48_guarded_product, TWO24 chains). false
  // (default): the lane sums are formed directly as 16-bit x 16-bit dot products. The two are
  // equal for every input validate() admits: each product field is exact (the exact correction
  // rule), and a DMAC chain of at most 2^(u/2-16) = 256 uint8 x int8 products (|p| <= 32640,
  // 256 x 32640 < 2^23) never wraps its 24-bit lane (tested against each other).
  bool bit_level_dsp = false;
  // The dot products with 256-bit vectors (AVX2) when the processor has them (K = 3, T_M = 8);
  // false: 128-bit ones. The same sums either way (tested against each other).
  bool wide_vectors = true;

  static CnnSimdConfig xc7z020() { return CnnSimdConfig{}; }
  static CnnSimdConfig xc7z045() {
    CnnSimdConfig c;
    c.t_n = 8;
    c.dsp_budget = 900;
    c.bram36_budget = 545;
    c.part = "xc7z045";
    return c;
  }
  // DSP slices: per PE, one multiplier per window pair (K*K*T_M), one TWO24 adder per two guarded
  // words in every DMAC chain, and two 32-bit accumulators.
  unsigned dsps() const;
  // Store Kernels storage: kernel_banks x K_MAX^2 x T_M x T_N coefficients of 8 bits, as a
  // memory of 64-bit words (eight coefficients, Figure 5.4) kernel_banks x K_MAX^2 x T_N deep.
  uint64_t kernel_store_bits() const {
    return uint64_t{kernel_banks} * k_max * k_max * t_m * t_n * 8;
  }
  // The same memory in 7-series block RAM: RAMB36 in 512 x 72 simple-dual-port mode, one per
  // 512 words (per T_M/8 64-bit lanes).
  unsigned kernel_store_bram36() const {
    const unsigned words = kernel_banks * k_max * k_max * t_n;
    return (words + 511) / 512 * ((t_m + 7) / 8);
  }
  // Block RAM of the memories: K_MAX-1 line FIFOs of FS_MAX words of T_M pairs (16 bits each),
  // Store Kernels (kernel_store_bram36), the Accumulate memory of H_MAX x FS_MAX words of 2 T_N
  // 32-bit partial sums, the pooling line of FS_MAX words of 2 T_N bytes.
  BramNeed bram() const;
  // Guarded words one DMAC chain sums for kernel size k.
  unsigned items_per_dmac(unsigned k) const { return (k * k * t_m + n_dmac - 1) / n_dmac; }
  // Pipeline stages from a window leaving the buffer to a value leaving ReLU & Quantization:
  // DSP A/B, M and P registers (3), INSERT GUARD BITS (1), the systolic adder chain
  // (items_per_dmac/2), DMAC combine (1), Accumulate memory read and write (2), R&Q (1).
  unsigned pipeline_depth(unsigned k) const { return 3 + 1 + (items_per_dmac(k) + 1) / 2 + 1 + 3; }
  void validate() const;
};

struct CnnLayerParams {
  unsigned m = 8, n = 2, h = 16, w = 16, k = 3;
  cnn_ref::Pool pool = cnn_ref::Pool::kNone;
  unsigned shift = 8;

  unsigned fs() const { return w / 2; }
  unsigned m_padded(const CnnSimdConfig& c) const { return (m + c.t_m - 1) / c.t_m * c.t_m; }
  unsigned steps(const CnnSimdConfig& c) const { return m_padded(c) / c.t_m * (n / c.t_n); }
  void validate(const CnnSimdConfig& c) const;
};

class CnnSimdCore final : public Tickable {
 public:
  CnnSimdCore(const CnnSimdConfig& cfg, AxisFifo& s_axis_ifmap, AxisFifo& s_axis_kernel,
              AxisFifo& m_axis_ofmap);

  void tick(uint64_t cycle) override;
  bool idle() const override { return !busy_ && !start_pending_; }

  RegBank& regs() { return regs_; }
  bool irq() const;
  // Writes the layer registers and START, as the driver does (validates first; throws).
  void start(const CnnLayerParams& p);
  bool busy() const { return busy_; }
  // Its state for the timeline and the VCD (platform/sc/trace_probes.h).
  std::vector<StateProbe> probes() const;
  bool done() const;
  const CnnSimdConfig& config() const { return cfg_; }

  // Measured on the running layer:
  uint64_t buffer_latency() const { return buffer_latency_; }  // first beat -> Window Ready
  uint64_t pool_latency() const { return pool_latency_; }      // first R&Q value -> first pool
  unsigned fifo_depth() const { return fifo_depth_; }          // address generator modulus
  uint64_t fifo_max_occupancy() const { return fifo_max_occ_; }
  unsigned pipeline_depth() const { return depth_; }

  // Statistics.
  uint64_t busy_cycles = 0;
  uint64_t in_beats = 0;
  uint64_t kernel_words = 0;
  uint64_t out_beats = 0;
  uint64_t windows = 0;
  uint64_t dsp_macs = 0;            // packed DSP operations (two MACs each)
  uint64_t out_stall_cycles = 0;    // data path frozen by the output stream
  uint64_t in_starve_cycles = 0;    // buffer waited for an ifmap beat
  uint64_t kernel_wait_cycles = 0;  // Window Ready held for Store Kernels
  uint64_t steps_done = 0;
  uint64_t layers_done = 0;
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  void begin_layer(uint64_t cycle);
  void load_kernels();
  void advance(uint64_t cycle);
  void buffer_shift(const AxisBeat* in);
  template <unsigned TM>
  void buffer_shift_tm(const AxisBeat* in);
  void compute_window(int32_t* res);
  void compute_window_packed(int32_t* res);
  void gather_window();
  void reset_buffer();
  void emit_token(const int32_t* res, unsigned q, unsigned mg, unsigned ng, uint64_t cycle);
  void output_value(const uint8_t* pairs, unsigned q, unsigned ng, uint64_t cycle);

  CnnSimdConfig cfg_;
  AxisFifo& in_;
  AxisFifo& kin_;
  AxisFifo& out_;
  RegBank regs_;

  // Layer (latched at START).
  CnnLayerParams lp_;
  unsigned fs_ = 0, nr_ = 0, lead_ = 0, frame_ = 0, mgs_ = 0, ngs_ = 0, steps_ = 0;
  unsigned m_valid_last_ = 0;  // valid lanes of the last ifmap group
  unsigned kkt_ = 0;           // K*K*T_M
  uint64_t out_expected_ = 0;
  bool busy_ = false, start_pending_ = false;

  // SIMD Buffer.
  unsigned fifo_depth_ = 0;
  std::vector<uint16_t> bram_;   // (K-1) FIFOs x fs_max x T_M pairs
  std::vector<unsigned> waddr_, raddr_, occ_;
  std::vector<uint16_t> rows_;   // K rows x (K-1) stages x T_M pairs; row 0 newest
  std::vector<uint16_t> raux_;   // T_M (the R_aux bytes, one per lane)
  std::vector<uint16_t> tmp_;    // T_M
  unsigned buf_step_ = 0, in_count_ = 0, shifted_ = 0, win_next_ = 0;
  uint64_t first_in_cycle_ = 0;
  uint64_t buffer_latency_ = 0, fifo_max_occ_ = 0;
  bool latency_taken_ = false;

  // Store Kernels: kernel_banks banks of K*K*T_M*T_N bytes in equation (15) order; step s uses
  // bank s % kernel_banks. kl_step_ is the step being loaded, kb_words_ its words so far.
  std::vector<int8_t> kbank_[2];
  std::vector<int16_t> kbank16_[2];  // the same coefficients widened (dot-product evaluation)
  std::vector<int16_t> kbank16t_[2];  // widened, in (window position, PE, lane) order
  bool kb_full_[2] = {false, false};
  unsigned kl_step_ = 0, kb_words_ = 0, kb_need_ = 0;
  unsigned kt_n_ = 0, kt_st_ = 0, kt_m_ = 0;  // the next coefficient's PE, position, lane

  // SIMD CE + Accumulate + R&Q pipeline: a ring of `depth_` stages.
  struct Token {
    bool valid = false;
    unsigned q = 0, mg = 0, ng = 0;
  };
  unsigned depth_ = 0, head_ = 0;
  std::vector<Token> pipe_;
  std::vector<int32_t> pipe_val_;  // depth_ x 2*T_N
  std::vector<uint32_t> ypack_;    // K*K*T_M packed operands of the current window
  std::vector<int16_t> win_;       // K rows x (K+1) columns x T_M values of the current window
  std::vector<int32_t> res_;       // 2*T_N
  std::vector<int32_t> accmem_;    // local memory: H*FS x 2*T_N partial sums
  std::vector<uint8_t> rq_;        // 2*T_N quantized values

  // Pooling: FS-deep line of row pairs (16-bit register + FIFO of depth FS-1), hold register.
  std::vector<uint8_t> pool_line_;  // FS x 2*T_N
  std::vector<uint8_t> pool_hold_;  // T_N
  uint64_t pool_first_in_ = 0, pool_latency_ = 0;
  bool pool_seen_ = false, pool_latency_taken_ = false;

  // Output register.
  AxisBeat out_reg_;
  bool out_valid_ = false;
  uint64_t out_count_layer_ = 0;
  uint64_t start_cycle_ = 0;
};

}  // namespace zvp
