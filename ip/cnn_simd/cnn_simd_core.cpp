// SIMD int8 CNN accelerator core: thesis sections 5.2-5.3 (Figures 5.2, 5.5, 5.7, 5.9, 5.10).
#include "ip/cnn_simd/cnn_simd_core.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define ZVP_CNN_AVX2 1
#endif

#include "ip/cnn_simd/cnn_dsp.h"
#include "platform/sim/stats.h"

namespace zvp {

namespace r = cnn_simd_regs;

namespace {
// One register row shifts by one stage: p[tm + i] = p[i] for the n oldest-but-one values
// (short, overlapping: an inlined backward loop instead of a memmove call).
inline void shift_stages(uint16_t* p, unsigned n, unsigned tm) {
  for (unsigned i = n; i-- > 0;) p[tm + i] = p[i];
}

#if defined(ZVP_CNN_AVX2)
// The T_N PE sums of a K = 3, T_M = 8 window with 256-bit vectors: two PEs per vector. w holds
// the 12 window vectors (row s, columns j = 0..3 at w[4s+j]), kt the coefficients in
// (s*3+t, PE, lane) order. Integer sums: the order of the additions changes no bit.
// Hi/lo lanes 0..3: PE 2g, lanes 4..7: PE 2g+1; two horizontal adds leave (hi, lo, hi, lo) per
// half, stored as hi 2g, lo 2g, hi 2g+1, lo 2g+1.
__attribute__((target("avx2"))) inline void store_pe_pair(__m256i h, __m256i l, int32_t* res) {
  const __m256i t = _mm256_hadd_epi32(h, l);
  const __m256i u = _mm256_hadd_epi32(t, t);
  const __m128i r = _mm_unpacklo_epi64(_mm256_castsi256_si128(u), _mm256_extracti128_si256(u, 1));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(res), r);
}
// G groups of two PEs known at compile time: the 2G sums stay in registers.
template <unsigned G>
__attribute__((target("avx2"))) void pe_sums_k3_tm8_avx2_g(const __m128i* w, const int16_t* kt,
                                                            int32_t* res) {
  __m256i h[G], l[G];
  for (unsigned g = 0; g < G; ++g) h[g] = l[g] = _mm256_setzero_si256();
  for (unsigned st = 0; st < 9; ++st) {
    const unsigned j = 4 * (st / 3) + st % 3;
    const __m256i a = _mm256_broadcastsi128_si256(w[j]), b = _mm256_broadcastsi128_si256(w[j + 1]);
    const int16_t* c = kt + st * 16 * G;
    for (unsigned g = 0; g < G; ++g) {
      const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + 16 * g));
      h[g] = _mm256_add_epi32(h[g], _mm256_madd_epi16(a, x));
      l[g] = _mm256_add_epi32(l[g], _mm256_madd_epi16(b, x));
    }
  }
  for (unsigned g = 0; g < G; ++g) store_pe_pair(h[g], l[g], res + 4 * g);
}
__attribute__((target("avx2"))) void pe_sums_k3_tm8_avx2(const __m128i* w, const int16_t* kt,
                                                          unsigned tn, int32_t* res) {
  switch (tn) {
    case 2: pe_sums_k3_tm8_avx2_g<1>(w, kt, res); return;
    case 4: pe_sums_k3_tm8_avx2_g<2>(w, kt, res); return;
    case 6: pe_sums_k3_tm8_avx2_g<3>(w, kt, res); return;
    case 8: pe_sums_k3_tm8_avx2_g<4>(w, kt, res); return;
    default: break;
  }
  __m256i a[9], b[9];
  for (unsigned s = 0; s < 3; ++s)
    for (unsigned t = 0; t < 3; ++t) {
      a[3 * s + t] = _mm256_broadcastsi128_si256(w[4 * s + t]);
      b[3 * s + t] = _mm256_broadcastsi128_si256(w[4 * s + t + 1]);
    }
  const size_t row = static_cast<size_t>(8) * tn;  // coefficients of one (s, t) for all PEs
  for (unsigned n = 0; n < tn; n += 2) {
    const int16_t* c = kt + static_cast<size_t>(8) * n;
    __m256i h = _mm256_setzero_si256(), l = h;
    for (unsigned st = 0; st < 9; ++st) {
      const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + st * row));
      h = _mm256_add_epi32(h, _mm256_madd_epi16(a[st], x));
      l = _mm256_add_epi32(l, _mm256_madd_epi16(b[st], x));
    }
    store_pe_pair(h, l, res + 2 * n);
  }
}
bool cpu_has_avx2() {
  static const bool v = __builtin_cpu_supports("avx2");
  return v;
}
#else
bool cpu_has_avx2() { return false; }
#endif

[[noreturn]] void bad(const std::string& what, unsigned v, const std::string& accepted) {
  throw std::invalid_argument("cnn_simd: " + what + " = " + std::to_string(v) + ", accepted " +
                              accepted);
}
}  // namespace

unsigned CnnSimdConfig::dsps() const {
  const unsigned mult = k_max * k_max * t_m;
  const unsigned adders = n_dmac * ((items_per_dmac(k_max) + 1) / 2);
  return t_n * (mult + adders + 2);
}

BramNeed CnnSimdConfig::bram() const {
  BramNeed b;
  b.add("line FIFOs", (k_max - 1) * ramb18_for(16ull * t_m, fs_max));
  b.add("Store Kernels", 2 * kernel_store_bram36());
  b.add("Accumulate", ramb18_for(64ull * t_n, uint64_t{h_max} * fs_max));
  b.add("pooling line", ramb18_for(16ull * t_n, fs_max));
  return b;
}

void CnnSimdConfig::validate() const {
  if (t_m < 2 || t_m > 32 || (t_m & 1)) bad("t_m", t_m, "even values 2..32 (stream <= 512 bit)");
  if (t_n < 2 || t_n > 32 || (t_n & 1)) bad("t_n", t_n, "even values 2..32 (stream <= 512 bit)");
  if (k_max < 3 || k_max > 15 || (k_max & 1) == 0) bad("k_max", k_max, "odd values 3..15");
  if (n_dmac < 1 || n_dmac > k_max * k_max * t_m)
    bad("n_dmac", n_dmac, "1..K_MAX*K_MAX*T_M = " + std::to_string(k_max * k_max * t_m));
  const cnn_dsp::DspGeometry g;
  if (items_per_dmac(k_max) > g.max_accumulations())
    bad("n_dmac", n_dmac,
        "values that keep K_MAX*K_MAX*T_M/N_DMAC <= " + std::to_string(g.max_accumulations()) +
            " guarded accumulations per DMAC (u = 48)");
  if (fs_max < k_max) bad("fs_max", fs_max, ">= k_max (FIFO depth FS-(K-1) >= 1)");
  if (kernel_banks < 1 || kernel_banks > 2)
    bad("kernel_banks", kernel_banks, "1 (reload after each step) or 2 (ping-pong)");
  if (h_max < 1 || h_max > 4096) bad("h_max", h_max, "1..4096");
  check_fabric_budget("cnn_simd: T_M = " + std::to_string(t_m) + ", T_N = " + std::to_string(t_n), dsps(),
                      std::to_string(t_n) + " PEs of " + std::to_string(dsps() / t_n),
                      ", FS_MAX = " + std::to_string(fs_max) + ", H_MAX = " + std::to_string(h_max), bram(), part,
                      dsp_budget, bram36_budget);
}

void CnnLayerParams::validate(const CnnSimdConfig& c) const {
  if (m < 1) bad("M", m, ">= 1");
  if (n < c.t_n || n % c.t_n) bad("N", n, "multiples of T_N = " + std::to_string(c.t_n));
  if (k < 3 || (k & 1) == 0) bad("K", k, "odd values 3.." + std::to_string(c.k_max));
  if (k > c.k_max) bad("K", k, "odd values 3.." + std::to_string(c.k_max) + " (K_MAX)");
  if (w < 2 || (w & 1)) bad("W", w, "even values (FS = W/2 pairs per row)");
  if (fs() < k) bad("W", w, "W/2 >= K so that the FIFO depth FS-(K-1) is >= 1");
  if (fs() > c.fs_max) bad("W", w, "W/2 <= FS_MAX = " + std::to_string(c.fs_max));
  if (h < 1 || h > c.h_max) bad("H", h, "1..H_MAX = " + std::to_string(c.h_max));
  if (shift > 31) bad("shift", shift, "0..31");
  if (pool == cnn_ref::Pool::kStochastic)
    bad("pool", static_cast<unsigned>(pool), "0 (none), 1 (max), 2 (average); stochastic pooling "
                                             "is not modelled");
  if (static_cast<unsigned>(pool) > 3) bad("pool", static_cast<unsigned>(pool), "0..2");
  if (pool != cnn_ref::Pool::kNone) {
    if (h & 1) bad("H", h, "even values when pooling");
    if (fs() & 1) bad("W", w, "multiples of 4 when pooling (pooled rows are packed in pairs)");
  }
}

CnnSimdCore::CnnSimdCore(const CnnSimdConfig& cfg, AxisFifo& s_axis_ifmap,
                         AxisFifo& s_axis_kernel, AxisFifo& m_axis_ofmap)
    : cfg_(cfg), in_(s_axis_ifmap), kin_(s_axis_kernel), out_(m_axis_ofmap), regs_("cnn_simd") {
  cfg_.validate();
  if (in_.width_bytes() != cfg_.t_m * 2)
    bad("s_axis_ifmap width (bytes)", in_.width_bytes(), std::to_string(cfg_.t_m * 2) + " (T_M*2)");
  if (kin_.width_bytes() != 8) bad("s_axis_kernel width (bytes)", kin_.width_bytes(), "8");
  if (out_.width_bytes() != cfg_.t_n * 2)
    bad("m_axis_ofmap width (bytes)", out_.width_bytes(), std::to_string(cfg_.t_n * 2) + " (T_N*2)");

  const unsigned tm = cfg_.t_m, tn = cfg_.t_n, km = cfg_.k_max;
  bram_.assign(static_cast<size_t>(km - 1) * cfg_.fs_max * tm, 0);
  waddr_.assign(km - 1, 0);
  raddr_.assign(km - 1, 0);
  occ_.assign(km - 1, 0);
  rows_.assign(static_cast<size_t>(km) * (km - 1) * tm, 0);
  raux_.assign(tm, 0);
  tmp_.assign(tm, 0);
  for (unsigned b = 0; b < 2; ++b) {
    kbank_[b].assign(b < cfg_.kernel_banks ? static_cast<size_t>(km) * km * tm * tn : 0, 0);
    kbank16_[b].assign(kbank_[b].size(), 0);
    kbank16t_[b].assign(kbank_[b].size(), 0);
  }
  win_.assign(static_cast<size_t>(km) * (km + 1) * tm, 0);
  ypack_.assign(static_cast<size_t>(km) * km * tm, 0);
  res_.assign(2 * tn, 0);
  rq_.assign(2 * tn, 0);
  pool_hold_.assign(tn, 0);
  pool_line_.assign(static_cast<size_t>(cfg_.fs_max) * 2 * tn, 0);

  regs_.add(r::kCtrl, {"CTRL", 0, r::kCtrlIrqEn | r::kCtrlStart, 0,
                       [this](uint32_t stored, uint32_t) {
                         if (stored & r::kCtrlStart) {
                           start_pending_ = true;
                           regs_.clear_bits(r::kCtrl, r::kCtrlStart);
                         }
                       },
                       nullptr});
  regs_.add(r::kStatus, {"STATUS", 0, 0, r::kStatusDone | r::kStatusErr, nullptr, nullptr});
  regs_.add(r::kM, {"M", 8, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kN, {"N", 2, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kH, {"H", 16, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kW, {"W", 16, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kK, {"K", 3, 0xFF, 0, nullptr, nullptr});
  regs_.add(r::kPool, {"POOL", 0, 0x3, 0, nullptr, nullptr});
  regs_.add(r::kShift, {"SHIFT", 8, 0x1F, 0, nullptr, nullptr});
  regs_.add(r::kMPadded, {"M_PADDED", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kSteps, {"STEPS", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kFs, {"FS", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kCycles, {"CYCLES", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kHwConfig, {"HWCONFIG", tm | tn << 8 | km << 16, 0, 0, nullptr, nullptr});
}

bool CnnSimdCore::irq() const {
  return (regs_.get(r::kCtrl) & r::kCtrlIrqEn) &&
         (regs_.get(r::kStatus) & (r::kStatusDone | r::kStatusErr));
}

bool CnnSimdCore::done() const { return (regs_.get(r::kStatus) & r::kStatusDone) != 0; }

void CnnSimdCore::start(const CnnLayerParams& p) {
  p.validate(cfg_);
  regs_.write(r::kM, p.m);
  regs_.write(r::kN, p.n);
  regs_.write(r::kH, p.h);
  regs_.write(r::kW, p.w);
  regs_.write(r::kK, p.k);
  regs_.write(r::kPool, static_cast<uint32_t>(p.pool));
  regs_.write(r::kShift, p.shift);
  regs_.write(r::kCtrl, regs_.get(r::kCtrl) | r::kCtrlStart);
}

void CnnSimdCore::begin_layer(uint64_t cycle) {
  start_pending_ = false;
  CnnLayerParams p;
  p.m = regs_.get(r::kM);
  p.n = regs_.get(r::kN);
  p.h = regs_.get(r::kH);
  p.w = regs_.get(r::kW);
  p.k = regs_.get(r::kK);
  p.pool = static_cast<cnn_ref::Pool>(regs_.get(r::kPool));
  p.shift = regs_.get(r::kShift);
  try {
    p.validate(cfg_);
  } catch (const std::invalid_argument&) {
    // Firmware-facing: a bad layer is refused with ERR (+ IRQ) and nothing runs.
    regs_.set_bits(r::kStatus, r::kStatusErr);
    return;
  }
  lp_ = p;
  fs_ = p.fs();
  nr_ = (p.k - 1) / 2;
  // Window Ready when the newest pair of the first window (row nr, the pair holding column
  // 1+nr, recoupled when nr is odd) has entered the buffer: see README.
  lead_ = nr_ * fs_ + (nr_ + 1) / 2;
  frame_ = p.h * fs_;
  mgs_ = p.m_padded(cfg_) / cfg_.t_m;
  ngs_ = p.n / cfg_.t_n;
  steps_ = mgs_ * ngs_;
  m_valid_last_ = p.m - (mgs_ - 1) * cfg_.t_m;
  kkt_ = p.k * p.k * cfg_.t_m;
  kb_need_ = static_cast<unsigned>((static_cast<size_t>(kkt_) * cfg_.t_n + 7) / 8);
  fifo_depth_ = fs_ - (p.k - 1);  // equation (16)
  depth_ = cfg_.pipeline_depth(p.k);
  pipe_.assign(depth_, Token{});
  pipe_val_.assign(static_cast<size_t>(depth_) * 2 * cfg_.t_n, 0);
  head_ = 0;
  accmem_.assign(static_cast<size_t>(frame_) * 2 * cfg_.t_n, 0);
  out_expected_ = static_cast<uint64_t>(ngs_) *
                  (p.pool == cnn_ref::Pool::kNone ? frame_ : (p.h / 2) * (fs_ / 2));
  out_count_layer_ = 0;
  buf_step_ = 0;
  kl_step_ = 0;
  kb_words_ = 0;
  kt_n_ = kt_st_ = kt_m_ = 0;
  kb_full_[0] = kb_full_[1] = false;
  reset_buffer();
  latency_taken_ = pool_latency_taken_ = pool_seen_ = false;
  fifo_max_occ_ = 0;
  out_valid_ = false;
  start_cycle_ = cycle;
  busy_ = true;
  regs_.set(r::kMPadded, p.m_padded(cfg_));
  regs_.set(r::kSteps, steps_);
  regs_.set(r::kFs, fs_);
  uint32_t st = regs_.get(r::kStatus) | r::kStatusBusy;
  st = p.m_padded(cfg_) != p.m ? (st | r::kStatusMPadded) : (st & ~r::kStatusMPadded);
  regs_.set(r::kStatus, st);
}

void CnnSimdCore::reset_buffer() {
  // Counters and address generator restart with every step; stale register contents are
  // masked by Recognize Borders (they lie above row 0).
  std::fill(waddr_.begin(), waddr_.end(), 0u);
  std::fill(raddr_.begin(), raddr_.end(), 0u);
  std::fill(occ_.begin(), occ_.end(), 0u);
  std::fill(raux_.begin(), raux_.end(), 0);
  in_count_ = shifted_ = win_next_ = 0;
}

void CnnSimdCore::load_kernels() {
  // Step kl_step_ loads into bank kl_step_ % kernel_banks once the step that used it last has
  // issued its last window.
  if (kl_step_ >= steps_) return;
  const unsigned bank = kl_step_ % cfg_.kernel_banks;
  if (kb_full_[bank]) return;
  AxisBeat b;
  if (!kin_.try_pop(b)) return;
  const size_t bytes = static_cast<size_t>(kkt_) * cfg_.t_n;
  int8_t* k8 = kbank_[bank].data();
  int16_t* k16 = kbank16_[bank].data();
  int16_t* k16t = kbank16t_[bank].data();
  const unsigned tm = cfg_.t_m, tn = cfg_.t_n, kk = lp_.k * lp_.k;
  for (unsigned i = 0; i < 8; ++i) {
    const size_t off = static_cast<size_t>(kb_words_) * 8 + i;
    if (off < bytes) {
      k8[off] = static_cast<int8_t>(b.data[0] >> (8 * i));
      k16[off] = k8[off];
      // Coefficient (PE kt_n_, position kt_st_, lane kt_m_) of equation (15) order.
      k16t[(static_cast<size_t>(kt_st_) * tn + kt_n_) * tm + kt_m_] = k8[off];
      if (++kt_m_ == tm) {
        kt_m_ = 0;
        if (++kt_st_ == kk) {
          kt_st_ = 0;
          ++kt_n_;
        }
      }
    }
  }
  ++kernel_words;
  if (++kb_words_ == kb_need_) {
    kb_full_[bank] = true;
    ++kl_step_;
    kb_words_ = 0;
    kt_n_ = kt_st_ = kt_m_ = 0;
  }
}

template <unsigned TM>
void CnnSimdCore::buffer_shift_tm(const AxisBeat* in) {
  // buffer_shift() for a T_M known at compile time: every stage is TM pairs moved as one block.
  constexpr size_t kB = 2 * TM;  // bytes of one stage
  const unsigned k = lp_.k, st = k - 1;
  const unsigned lanes_valid = (buf_step_ % mgs_ == mgs_ - 1) ? m_valid_last_ : TM;
  uint16_t pairs[TM];
  if (in) {
    for (unsigned m = 0; m < TM; ++m) {
      const unsigned byte = 2 * m;
      pairs[m] = m < lanes_valid ? static_cast<uint16_t>(in->data[byte / 8] >> (8 * (byte % 8)))
                                 : uint16_t{0};
    }
  } else {
    std::memset(pairs, 0, kB);
  }
  if (nr_ & 1) {
    uint16_t* ra = raux_.data();
    for (unsigned m = 0; m < TM; ++m) {
      const uint16_t p = pairs[m];
      pairs[m] = static_cast<uint16_t>(ra[m] | (p & 0xFF) << 8);
      ra[m] = static_cast<uint16_t>(p >> 8);
    }
  }
  for (unsigned row = k - 1; row >= 1; --row) {
    uint16_t* rr = &rows_[(static_cast<size_t>(row) * st) * TM];
    const uint16_t* prev_last = &rows_[(static_cast<size_t>(row - 1) * st + st - 1) * TM];
    const unsigned f = row - 1;
    uint16_t* ram = &bram_[static_cast<size_t>(f) * cfg_.fs_max * TM];
    for (unsigned i = st - 1; i >= 1; --i) std::memcpy(rr + i * TM, rr + (i - 1) * TM, kB);
    if (occ_[f] == fifo_depth_) {
      std::memcpy(rr, ram + static_cast<size_t>(raddr_[f]) * TM, kB);
      raddr_[f] = raddr_[f] + 1 == fifo_depth_ ? 0 : raddr_[f] + 1;
      --occ_[f];
    } else {
      std::memset(rr, 0, kB);
    }
    std::memcpy(ram + static_cast<size_t>(waddr_[f]) * TM, prev_last, kB);
    waddr_[f] = waddr_[f] + 1 == fifo_depth_ ? 0 : waddr_[f] + 1;
    ++occ_[f];
    if (occ_[f] > fifo_max_occ_) fifo_max_occ_ = occ_[f];
  }
  uint16_t* r0 = &rows_[0];
  for (unsigned i = st - 1; i >= 1; --i) std::memcpy(r0 + i * TM, r0 + (i - 1) * TM, kB);
  std::memcpy(r0, pairs, kB);
  ++shifted_;
}

void CnnSimdCore::buffer_shift(const AxisBeat* in) {
  if (cfg_.t_m == 8) {
    buffer_shift_tm<8>(in);
    return;
  }
  const unsigned tm = cfg_.t_m, k = lp_.k, st = k - 1;
  const bool odd = (nr_ & 1) != 0;
  const unsigned lanes_valid =
      (buf_step_ % mgs_ == mgs_ - 1) ? m_valid_last_ : tm;  // padded ifmaps read as zero
  // IBuff input: split the wide beat into T_M 16-bit pairs; recouple with R_aux when nr is odd.
  for (unsigned m = 0; m < tm; ++m) {
    uint16_t pair = 0;
    if (in && m < lanes_valid) {
      const unsigned byte = 2 * m;  // lane m = bytes 2m (column 2c) and 2m+1 (column 2c+1)
      pair = static_cast<uint16_t>(in->data[byte / 8] >> (8 * (byte % 8)));
    }
    if (odd) {
      const uint16_t rec = static_cast<uint16_t>(raux_[m] | (pair & 0xFF) << 8);
      raux_[m] = static_cast<uint16_t>(pair >> 8);
      pair = rec;
    }
    tmp_[m] = pair;
  }
  // Rows from the oldest to the newest, so that each FIFO takes the previous row's last stage
  // before that row shifts.
  for (unsigned row = k - 1; row >= 1; --row) {
    uint16_t* rr = &rows_[(static_cast<size_t>(row) * st) * tm];
    const uint16_t* prev_last = &rows_[(static_cast<size_t>(row - 1) * st + st - 1) * tm];
    const unsigned f = row - 1;
    uint16_t* ram = &bram_[static_cast<size_t>(f) * cfg_.fs_max * tm];
    shift_stages(rr, tm * (st - 1), tm);
    if (occ_[f] == fifo_depth_) {  // BRAM read port: the entry written FS-(K-1) shifts ago
      std::copy_n(ram + static_cast<size_t>(raddr_[f]) * tm, tm, rr);
      raddr_[f] = raddr_[f] + 1 == fifo_depth_ ? 0 : raddr_[f] + 1;
      --occ_[f];
    } else {
      std::fill_n(rr, tm, uint16_t{0});
    }
    std::copy_n(prev_last, tm, ram + static_cast<size_t>(waddr_[f]) * tm);
    waddr_[f] = waddr_[f] + 1 == fifo_depth_ ? 0 : waddr_[f] + 1;
    ++occ_[f];
    if (occ_[f] > fifo_max_occ_) fifo_max_occ_ = occ_[f];
  }
  uint16_t* r0 = &rows_[0];
  shift_stages(r0, tm * (st - 1), tm);
  std::copy_n(tmp_.data(), tm, r0);
  ++shifted_;
}

void CnnSimdCore::compute_window_packed(int32_t* res) {
  const unsigned tm = cfg_.t_m, tn = cfg_.t_n, k = lp_.k, st = k - 1;
  const int q = static_cast<int>(win_next_);
  const int rc = q / static_cast<int>(fs_), cc = q % static_cast<int>(fs_);
  const int nr = static_cast<int>(nr_), h = static_cast<int>(lp_.h), w = static_cast<int>(lp_.w);
  // Generate Out Stream + SEPARATE: K x (K+1) values per ifmap from the register taps, masked
  // by Recognize Borders, re-arranged as K*K packed b-bit operands (Figure 5.6).
  uint8_t v[16];  // K+1 values of one window row of one ifmap
  for (unsigned s = 0; s < k; ++s) {
    const unsigned row = k - 1 - s;  // register row 0 holds the newest (bottom) window row
    const int ir = rc + static_cast<int>(s) - nr;
    const bool row_ok = ir >= 0 && ir < h;
    for (unsigned m = 0; m < tm; ++m) {
      for (unsigned j = 0; j <= nr_; ++j) {
        const unsigned stage = nr_ - j;
        const uint16_t pr = rows_[(static_cast<size_t>(row) * st + stage) * tm + m];
        for (unsigned half = 0; half < 2; ++half) {
          const int col = 2 * cc - nr + static_cast<int>(2 * j + half);
          const bool ok = row_ok && col >= 0 && col < w;
          v[2 * j + half] = ok ? static_cast<uint8_t>(pr >> (8 * half)) : 0;
        }
      }
      for (unsigned t = 0; t < k; ++t)
        ypack_[(s * k + t) * tm + m] = cnn_dsp::pack_y(v[t], v[t + 1]);
    }
  }
  // T_N PEs; each DMAC sums its share of guarded products in a TWO24 chain, the DMAC lanes are
  // then sign-extended to 32 bit and added.
  const unsigned per = cfg_.items_per_dmac(k);
  for (unsigned n = 0; n < tn; ++n) {
    const int8_t* c = &kbank_[buf_step_ % cfg_.kernel_banks][static_cast<size_t>(n) * kkt_];
    int32_t hi = 0, lo = 0;
    for (unsigned d0 = 0; d0 < kkt_; d0 += per) {
      const unsigned d1 = std::min(d0 + per, kkt_);
      uint64_t acc = 0;
      for (unsigned i = d0; i < d1; ++i)
        acc = cnn_dsp::simd_add(acc, cnn_dsp::dsp48_guarded_product(ypack_[i], c[i]));
      hi += cnn_dsp::lane_hi(acc);
      lo += cnn_dsp::lane_lo(acc);
    }
    res[2 * n] = hi;      // column 2c
    res[2 * n + 1] = lo;  // column 2c+1
  }
  dsp_macs += static_cast<uint64_t>(kkt_) * tn;
}

void CnnSimdCore::gather_window() {
  // Generate Out Stream + SEPARATE as values: win_[s][j][m] is column j (0..K) of window row s
  // of ifmap lane m, masked by Recognize Borders. Operand (s, t) of Figure 5.6 is
  // (A, B) = (win_[s][t], win_[s][t+1]).
  const unsigned tm = cfg_.t_m, k = lp_.k, st = k - 1, kp = k + 1;
  const int q = static_cast<int>(win_next_);
  const int rc = q / static_cast<int>(fs_), cc = q % static_cast<int>(fs_);
  const int nr = static_cast<int>(nr_), h = static_cast<int>(lp_.h), w = static_cast<int>(lp_.w);
  for (unsigned s = 0; s < k; ++s) {
    int16_t* dst = &win_[static_cast<size_t>(s) * kp * tm];
    const unsigned row = k - 1 - s;  // register row 0 holds the newest (bottom) window row
    const int ir = rc + static_cast<int>(s) - nr;
    if (ir < 0 || ir >= h) {
      std::fill(dst, dst + static_cast<size_t>(kp) * tm, int16_t{0});
      continue;
    }
    for (unsigned j = 0; j <= nr_; ++j) {
      const uint16_t* pr = &rows_[(static_cast<size_t>(row) * st + (nr_ - j)) * tm];
      int16_t* d0 = dst + static_cast<size_t>(2 * j) * tm;
      int16_t* d1 = d0 + tm;
      const int col = 2 * cc - nr + static_cast<int>(2 * j);
      const bool ok0 = col >= 0 && col < w, ok1 = col + 1 >= 0 && col + 1 < w;
#if defined(__SSE2__)
      if (tm % 8 == 0) {
        const __m128i lo8 = _mm_set1_epi16(0xFF);
        const __m128i k0 = ok0 ? lo8 : _mm_setzero_si128();
        const __m128i k1 = ok1 ? _mm_set1_epi16(-1) : _mm_setzero_si128();
        for (unsigned m = 0; m < tm; m += 8) {
          const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pr + m));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(d0 + m), _mm_and_si128(x, k0));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(d1 + m), _mm_and_si128(_mm_srli_epi16(x, 8), k1));
        }
        continue;
      }
#endif
      for (unsigned m = 0; m < tm; ++m) {
        d0[m] = ok0 ? static_cast<int16_t>(pr[m] & 0xFF) : int16_t{0};
        d1[m] = ok1 ? static_cast<int16_t>(pr[m] >> 8) : int16_t{0};
      }
    }
  }
}

void CnnSimdCore::compute_window(int32_t* res) {
  if (cfg_.bit_level_dsp) {
    compute_window_packed(res);
    return;
  }
  // T_N PEs: lane hi (column 2c) sums A x C, lane lo (column 2c+1) sums B x C over the K*K*T_M
  // operands; see CnnSimdConfig::bit_level_dsp for why this equals the DMAC chains.
  const unsigned tm = cfg_.t_m, tn = cfg_.t_n, k = lp_.k, kp = k + 1;
#if defined(__SSE2__)
  if (k == 3 && tm == 8) {
    // The common case (every VGG-16 layer): the 12 window vectors of gather_window() are formed
    // in registers and stay there, two PEs share the horizontal sums.
    __m128i w[12];
    {
      const int q = static_cast<int>(win_next_);
      const int rc = q / static_cast<int>(fs_), cc = q % static_cast<int>(fs_);
      const int h = static_cast<int>(lp_.h), wd = static_cast<int>(lp_.w);
      const __m128i lo8 = _mm_set1_epi16(0xFF), zero = _mm_setzero_si128();
      // Columns 2cc-1 .. 2cc+2 (j = 0, 1; halves 0, 1), masked by Recognize Borders.
      const __m128i k00 = 2 * cc - 1 >= 0 ? lo8 : zero;  // column 2cc-1 (< W always)
      const __m128i k11 = 2 * cc + 2 < wd ? _mm_set1_epi16(-1) : zero;
      for (unsigned s = 0; s < 3; ++s) {
        const int ir = rc + static_cast<int>(s) - 1;
        __m128i* d = w + 4 * s;
        if (ir < 0 || ir >= h) {
          d[0] = d[1] = d[2] = d[3] = zero;
          continue;
        }
        const uint16_t* pr = &rows_[static_cast<size_t>(2 - s) * 2 * 8];  // row 2-s, stages 0, 1
        const __m128i x1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pr + 8));  // j = 0
        const __m128i x0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pr));      // j = 1
        d[0] = _mm_and_si128(x1, k00);
        d[1] = _mm_srli_epi16(x1, 8);  // column 2cc: always inside
        d[2] = _mm_and_si128(x0, lo8);  // column 2cc+1: always inside
        d[3] = _mm_and_si128(_mm_srli_epi16(x0, 8), k11);
      }
    }
#if defined(ZVP_CNN_AVX2)
    if (cfg_.wide_vectors && cpu_has_avx2()) {
      pe_sums_k3_tm8_avx2(w, kbank16t_[buf_step_ % cfg_.kernel_banks].data(), tn, res);
      dsp_macs += static_cast<uint64_t>(kkt_) * tn;
      return;
    }
#endif
    for (unsigned n = 0; n < tn; n += 2) {
      const int16_t* c0 = &kbank16_[buf_step_ % cfg_.kernel_banks][static_cast<size_t>(n) * kkt_];
      const int16_t* c1 = c0 + kkt_;
      __m128i h0 = _mm_setzero_si128(), l0 = h0, h1 = h0, l1 = h0;
      for (unsigned s = 0; s < 3; ++s)
        for (unsigned t = 0; t < 3; ++t) {
          const __m128i a = w[4 * s + t], b = w[4 * s + t + 1];
          const __m128i x0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c0 + 8 * (3 * s + t)));
          const __m128i x1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c1 + 8 * (3 * s + t)));
          h0 = _mm_add_epi32(h0, _mm_madd_epi16(a, x0));
          l0 = _mm_add_epi32(l0, _mm_madd_epi16(b, x0));
          h1 = _mm_add_epi32(h1, _mm_madd_epi16(a, x1));
          l1 = _mm_add_epi32(l1, _mm_madd_epi16(b, x1));
        }
      // 4x4 transpose-add: lanes (h0, l0, h1, l1).
      const __m128i t0 = _mm_add_epi32(_mm_unpacklo_epi32(h0, l0), _mm_unpackhi_epi32(h0, l0));
      const __m128i t1 = _mm_add_epi32(_mm_unpacklo_epi32(h1, l1), _mm_unpackhi_epi32(h1, l1));
      const __m128i r = _mm_add_epi32(_mm_unpacklo_epi64(t0, t1), _mm_unpackhi_epi64(t0, t1));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(res + 2 * n), r);  // hi0, lo0, hi1, lo1
    }
    dsp_macs += static_cast<uint64_t>(kkt_) * tn;
    return;
  }
#endif
  gather_window();
  const int16_t* v = win_.data();
  for (unsigned n = 0; n < tn; ++n) {
    const int16_t* c = &kbank16_[buf_step_ % cfg_.kernel_banks][static_cast<size_t>(n) * kkt_];
    int32_t hi = 0, lo = 0;
#if defined(__SSE2__)
    if (tm % 8 == 0) {
      __m128i vh = _mm_setzero_si128(), vl = _mm_setzero_si128();
      for (unsigned s = 0; s < k; ++s)
        for (unsigned t = 0; t < k; ++t) {
          const int16_t* a = v + (static_cast<size_t>(s) * kp + t) * tm;
          const int16_t* cs = c + (static_cast<size_t>(s) * k + t) * tm;
          for (unsigned m = 0; m < tm; m += 8) {
            const __m128i cv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cs + m));
            const __m128i av = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + m));
            const __m128i bv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + tm + m));
            vh = _mm_add_epi32(vh, _mm_madd_epi16(av, cv));
            vl = _mm_add_epi32(vl, _mm_madd_epi16(bv, cv));
          }
        }
      // Horizontal sums of the four 32-bit lanes.
      __m128i x = _mm_unpacklo_epi64(vh, vl);
      __m128i y = _mm_unpackhi_epi64(vh, vl);
      x = _mm_add_epi32(x, y);  // vh0+vh2, vh1+vh3, vl0+vl2, vl1+vl3
      y = _mm_shuffle_epi32(x, _MM_SHUFFLE(2, 3, 0, 1));
      x = _mm_add_epi32(x, y);
      hi = _mm_cvtsi128_si32(x);
      lo = _mm_cvtsi128_si32(_mm_shuffle_epi32(x, _MM_SHUFFLE(2, 2, 2, 2)));
    } else
#endif
    {
      for (unsigned s = 0; s < k; ++s)
        for (unsigned t = 0; t < k; ++t) {
          const int16_t* a = v + (static_cast<size_t>(s) * kp + t) * tm;
          const int16_t* cs = c + (static_cast<size_t>(s) * k + t) * tm;
          for (unsigned m = 0; m < tm; ++m) {
            hi += int32_t{a[m]} * cs[m];
            lo += int32_t{a[tm + m]} * cs[m];
          }
        }
    }
    res[2 * n] = hi;      // column 2c
    res[2 * n + 1] = lo;  // column 2c+1
  }
  dsp_macs += static_cast<uint64_t>(kkt_) * tn;
}

void CnnSimdCore::output_value(const uint8_t* pairs, unsigned q, unsigned ng, uint64_t cycle) {
  const unsigned tn = cfg_.t_n;
  auto put = [&](unsigned nl, uint8_t a, uint8_t b) {
    // ofmap nl of the group: word nl/2, half nl%2 (Figure 5.3)
    const unsigned byte = 4 * (nl / 2) + 2 * (nl % 2);
    for (unsigned i = 0; i < 2; ++i) {
      const unsigned bi = byte + i;
      out_reg_.data[bi / 8] |= uint64_t{i ? b : a} << (8 * (bi % 8));
    }
  };
  if (lp_.pool == cnn_ref::Pool::kNone) {
    out_reg_ = AxisBeat{};
    out_reg_.keep = tn * 2 >= 64 ? ~0ull : (1ull << (tn * 2)) - 1;
    for (unsigned nl = 0; nl < tn; ++nl) put(nl, pairs[2 * nl], pairs[2 * nl + 1]);
    out_reg_.last = (q + 1 == frame_);
    out_reg_.user = q == 0 ? 1u : 0u;
    out_reg_.dest = static_cast<uint8_t>(ng);
    out_valid_ = true;
    return;
  }
  // Pooling (Figure 5.10): even rows wait in the FS-deep line, odd rows meet them.
  const unsigned rr = q / fs_, c = q % fs_;
  uint8_t* line = &pool_line_[static_cast<size_t>(c) * 2 * tn];
  if (!pool_seen_) {
    pool_seen_ = true;
    pool_first_in_ = cycle;
  }
  if ((rr & 1) == 0) {
    std::memcpy(line, pairs, 2 * tn);
    return;
  }
  if (!pool_latency_taken_) {
    pool_latency_taken_ = true;
    pool_latency_ = cycle + 1 - pool_first_in_;  // the pooled value is registered
  }
  uint8_t pooled[32];
  for (unsigned nl = 0; nl < tn; ++nl) {
    const int a = line[2 * nl], b = line[2 * nl + 1], e = pairs[2 * nl], f = pairs[2 * nl + 1];
    pooled[nl] = static_cast<uint8_t>(lp_.pool == cnn_ref::Pool::kMax
                                          ? std::max(std::max(a, b), std::max(e, f))
                                          : (a + b + e + f) >> 2);
  }
  if ((c & 1) == 0) {
    std::memcpy(pool_hold_.data(), pooled, tn);
    return;
  }
  out_reg_ = AxisBeat{};
  out_reg_.keep = tn * 2 >= 64 ? ~0ull : (1ull << (tn * 2)) - 1;
  for (unsigned nl = 0; nl < tn; ++nl) put(nl, pool_hold_[nl], pooled[nl]);
  out_reg_.last = (q + 1 == frame_);
  out_reg_.user = (rr == 1 && c == 1) ? 1u : 0u;
  out_reg_.dest = static_cast<uint8_t>(ng);
  out_valid_ = true;
}

void CnnSimdCore::emit_token(const int32_t* res, unsigned q, unsigned mg, unsigned ng,
                             uint64_t cycle) {
  // Accumulate: the local memory holds the partial sums of the ofmap group across the M/T_M
  // steps; the last step sends them through ReLU & Quantization (Figure 5.9).
  const unsigned n2 = 2 * cfg_.t_n;
  int32_t* mem = &accmem_[static_cast<size_t>(q) * n2];
  if (mg == 0) {
    std::memcpy(mem, res, sizeof(int32_t) * n2);
  } else {
    for (unsigned i = 0; i < n2; ++i)
      mem[i] = static_cast<int32_t>(static_cast<uint32_t>(mem[i]) + static_cast<uint32_t>(res[i]));
  }
  if (mg + 1 < mgs_) return;
  for (unsigned i = 0; i < n2; ++i) rq_[i] = cnn_ref::relu_quant(mem[i], lp_.shift);
  output_value(rq_.data(), q, ng, cycle);
}

void CnnSimdCore::advance(uint64_t cycle) {
  const unsigned n2 = 2 * cfg_.t_n;
  // Pipeline exit (Accumulate -> R&Q -> Pooling -> output register).
  Token& tail = pipe_[head_];
  int32_t* tail_val = &pipe_val_[static_cast<size_t>(head_) * n2];
  if (tail.valid) {
    emit_token(tail_val, tail.q, tail.mg, tail.ng, cycle);
    tail.valid = false;
  }
  // SIMD Buffer: Window Ready when the newest pair of window win_next_ is in the registers.
  bool hold = false;
  if (buf_step_ < steps_) {
    const bool ready = win_next_ < frame_ && shifted_ > win_next_ + lead_;
    if (ready && !latency_taken_ && buf_step_ == 0 && win_next_ == 0) {
      latency_taken_ = true;
      buffer_latency_ = cycle - first_in_cycle_;
    }
    if (ready) {
      if (kb_full_[buf_step_ % cfg_.kernel_banks]) {
        compute_window(tail_val);
        tail.valid = true;
        tail.q = win_next_;
        tail.mg = buf_step_ % mgs_;
        tail.ng = buf_step_ / mgs_;
        ++windows;
        ++win_next_;
      } else {
        hold = true;  // Store Kernels not complete: the buffer keeps its window
        ++kernel_wait_cycles;
      }
    }
    if (!hold) {
      if (win_next_ == frame_) {
        // Last window of the step issued: its kernel bank is free for step buf_step_ + banks.
        kb_full_[buf_step_ % cfg_.kernel_banks] = false;
        ++steps_done;
        ++buf_step_;
        reset_buffer();
      } else if (in_count_ < frame_) {
        AxisBeat b;
        if (in_.try_pop(b)) {
          if (buf_step_ == 0 && in_count_ == 0) first_in_cycle_ = cycle;
          buffer_shift(&b);
          ++in_count_;
          ++in_beats;
        } else {
          ++in_starve_cycles;
        }
      } else if (shifted_ < frame_ + lead_) {
        buffer_shift(nullptr);  // bottom padding rows: nothing enters, the borders mask it
      }
    }
  }
  head_ = head_ + 1 == depth_ ? 0 : head_ + 1;
}

void CnnSimdCore::tick(uint64_t cycle) {
  if (!busy_) {
    if (start_pending_) begin_layer(cycle);
    if (!busy_) return;
  }
  ++busy_cycles;
  load_kernels();  // Store Kernels has its own port; it is not behind the data path enable
  if (out_valid_) {
    if (!out_.try_push(out_reg_)) {
      ++out_stall_cycles;  // clock enable low: the whole data path holds
      return;
    }
    out_valid_ = false;
    ++out_beats;
    ++out_count_layer_;
  }
  if (out_count_layer_ == out_expected_) {
    busy_ = false;
    ++layers_done;
    regs_.set(r::kCycles, static_cast<uint32_t>(cycle + 1 - start_cycle_));
    regs_.set(r::kStatus, (regs_.get(r::kStatus) & ~r::kStatusBusy) | r::kStatusDone);
    return;
  }
  advance(cycle);
}

void CnnSimdCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles with a layer running");
  reg.counter(p + ".in_beats", &in_beats, "beats", "ifmap beats (T_M pairs) accepted");
  reg.counter(p + ".kernel_words", &kernel_words, "words", "64-bit kernel words loaded");
  reg.counter(p + ".out_beats", &out_beats, "beats", "ofmap beats (T_N pairs) sent");
  reg.counter(p + ".windows", &windows, "windows", "T_M window pairs sent to the SIMD CE");
  reg.counter(p + ".dsp_macs", &dsp_macs, "ops", "packed DSP operations (two MACs each)");
  reg.counter(p + ".out_stall_cycles", &out_stall_cycles, "cycles",
              "cycles the data path was frozen by a full output stream");
  reg.counter(p + ".in_starve_cycles", &in_starve_cycles, "cycles",
              "cycles the SIMD buffer waited for an ifmap beat");
  reg.counter(p + ".kernel_wait_cycles", &kernel_wait_cycles, "cycles",
              "cycles Window Ready waited for Store Kernels");
  reg.counter(p + ".steps", &steps_done, "steps", "computational steps (M/T_M x N/T_N)");
  reg.counter(p + ".layers", &layers_done, "layers", "layers completed");
  reg.counter(p + ".buffer_latency", &buffer_latency_, "cycles",
              "first ifmap beat to Window Ready (equation 17 for K = 3)");
  reg.counter(p + ".fifo_max_occupancy", &fifo_max_occ_, "pairs",
              "highest BRAM FIFO occupancy (equation 16)");
  reg.value(p + ".dsps", cfg_.dsps(), "DSPs", "DSP48 slices of the SIMD CE (T_N PEs)");
  reg.value(p + ".bram36", cfg_.bram().bram36(), "RAMB36",
            "block RAM of the line FIFOs, Store Kernels, Accumulate memory and pooling line");
  reg.value(p + ".kernel_store_bits", static_cast<double>(cfg_.kernel_store_bits()), "bits",
            "Store Kernels: kernel_banks x K_MAX^2 x T_M x T_N x 8 bits");
  reg.value(p + ".kernel_store_bram36", cfg_.kernel_store_bram36(), "RAMB36",
            "Store Kernels as 512 x 72 block RAM (both banks)");
}

std::vector<StateProbe> CnnSimdCore::probes() const {
  return layer_step_probes(busy_, layers_done, steps_, steps_done);
}

}  // namespace zvp
