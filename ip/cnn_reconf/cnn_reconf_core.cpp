// Reconfigurable CNN accelerator core: thesis section 5.4.1 (Figures 5.14, 5.15, 5.16, Table 5.3).
#include "ip/cnn_reconf/cnn_reconf_core.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ip/cnn_reconf/cnn_reconf_dots.h"
#include "ip/cnn_simd/cnn_ref.h"
#include "platform/sim/stats.h"

namespace zvp {

namespace r = cnn_reconf_regs;
namespace cr = cnn_reconf;

namespace {
[[noreturn]] void bad(const std::string& what, unsigned v, const std::string& accepted) {
  throw std::invalid_argument("cnn_reconf: " + what + " = " + std::to_string(v) + ", accepted " +
                              accepted);
}
constexpr unsigned kOfmapsStoreLatency = 2;  // partial-sum memory read + accumulator DSP
constexpr unsigned kReluLatency = 1;         // ReLU + quantization register
unsigned ceil_div(uint64_t a, uint64_t b) { return static_cast<unsigned>((a + b - 1) / b); }
// n bytes (n >= 2, even) of distinct buffers as fixed-size moves, the last one ending at n
// (it may overlap the one before).
inline void copy_small(int16_t* dst, const int16_t* src, size_t n) {
  char* d = reinterpret_cast<char*>(dst);
  const char* s = reinterpret_cast<const char*>(src);
  auto mv = [&](size_t at, auto chunk) { std::memcpy(d + at, s + at, sizeof chunk); };
  struct B16 {
    char b[16];
  };
  if (n >= 16) {
    for (size_t at = 0; at + 16 < n; at += 16) mv(at, B16{});
    mv(n - 16, B16{});
  } else if (n >= 8) {
    mv(0, uint64_t{});
    mv(n - 8, uint64_t{});
  } else if (n >= 4) {
    mv(0, uint32_t{});
    mv(n - 4, uint32_t{});
  } else {
    mv(0, uint16_t{});
  }
}
}  // namespace

// ---- configuration ----

unsigned CnnReconfConfig::tm_for(unsigned k) const {
  switch (cr::pattern_for(k)) {
    case cr::Pattern::kK3:
      return t_m_k3;
    case cr::Pattern::kK5:
      return t_m_k5;
    case cr::Pattern::kK7:
      return t_m_k7;
  }
  return 0;
}

unsigned CnnReconfConfig::convmacs() const {
  unsigned c = 0;
  for (unsigned k : {3u, 5u, 7u})
    if (k <= k_max || k == 3) c = std::max(c, cr::convmacs_needed(cr::pattern_for(k), tm_for(k)));
  return c;
}

unsigned CnnReconfConfig::regarray_bytes() const {
  unsigned b = 0;
  for (unsigned k = 1; k <= k_max; ++k) b = std::max(b, k * k * tm_for(k));
  return b;
}

unsigned CnnReconfConfig::lsb_word_bytes() const {
  unsigned b = 0;
  for (unsigned k = 2; k <= k_max; ++k) b = std::max(b, (k - 1) * tm_for(k));
  return b;
}

unsigned CnnReconfConfig::dsps() const {
  const unsigned c = convmacs();
  return t_n * (c * cr::kDspsPerConvMac + cr::final_chain_dsps(c) + 1);
}

BramNeed CnnReconfConfig::bram() const {
  BramNeed b;
  b.add("Line Shift Buffer", ramb18_for(8ull * lsb_word_bytes(), w_max >= 2 ? w_max - 2 : 0));
  b.add("Ofmaps store", ramb18_for(32ull * t_n, uint64_t{h_max} * w_max));
  b.add("pooling line", ramb18_for(8ull * t_n, (w_max + 1) / 2));
  return b;
}

void CnnReconfConfig::validate() const {
  if (t_n < 1 || t_n > 8) bad("t_n", t_n, "1..8 (one byte per CE in the 64-bit ofmap stream)");
  const std::pair<const char*, unsigned> tms[] = {{"t_m_k3", t_m_k3}, {"t_m_k5", t_m_k5}, {"t_m_k7", t_m_k7}};
  for (const auto& x : tms)
    if (x.second != 1 && x.second != 2 && x.second != 4 && x.second != 8)
      bad(x.first, x.second, "1, 2, 4 or 8 (a position of T_M ifmaps is T_M bytes of the 64-bit ifmap beat)");
  if (k_max < 1 || k_max > 7) bad("k_max", k_max, "1..7 (the RegArray holds 7x7 words)");
  if (w_max < k_max || w_max > 4096) bad("w_max", w_max, "k_max..4096");
  if (h_max < 1 || h_max > 4096) bad("h_max", h_max, "1..4096");
  check_fabric_budget("cnn_reconf: T_N = " + std::to_string(t_n) + ", T_M = " + std::to_string(t_m_k3) + "/" +
                          std::to_string(t_m_k5) + "/" + std::to_string(t_m_k7) + " (K3/K5/K7)",
                      dsps(),
                      std::to_string(t_n) + " CEs of " + std::to_string(convmacs()) + " ConvMACs, " +
                          std::to_string(dsps() / t_n) + " per CE",
                      ", W_MAX = " + std::to_string(w_max) + ", H_MAX = " + std::to_string(h_max), bram(), part,
                      dsp_budget, bram36_budget);
}

unsigned CnnReconfLayer::tm(const CnnReconfConfig& c) const { return c.tm_for(k < 1 || k > 7 ? 3 : k); }

void CnnReconfLayer::validate(const CnnReconfConfig& c) const {
  if (k < 1 || k > c.k_max) bad("K", k, "1.." + std::to_string(c.k_max) + " (K_MAX)");
  if (m < 1 || m > 65535) bad("M", m, "1..65535");
  if (n < c.t_n || n % c.t_n || n > 65535)
    bad("N", n, "multiples of T_N = " + std::to_string(c.t_n));
  if (stride != 1 && stride != 2) bad("stride", stride, "1 or 2");
  if (pad > (k - 1) / 2) bad("pad", pad, "0.." + std::to_string((k - 1) / 2) + " (floor((K-1)/2))");
  if (w < k || w > c.w_max)
    bad("W", w,
        std::to_string(k) + "..W_MAX = " + std::to_string(c.w_max) +
            " (Line Shift Buffer depth W-K >= 0)");
  if (h < k || h > c.h_max) bad("H", h, std::to_string(k) + "..H_MAX = " + std::to_string(c.h_max));
  if (shift > 31) bad("shift", shift, "0..31");
}

// ---- Table 5.3 ----

LineBufferBram reconf_line_buffer_bram(unsigned k, unsigned w, unsigned k_max) {
  LineBufferBram b;
  if (k >= 2 && w >= k) b.bits = uint64_t{k - 1} * (w - k) * cr::tm_for(k) * 8;
  unsigned word_bits = 0;
  for (unsigned kk = 2; kk <= k_max; ++kk)
    word_bits = std::max(word_bits, (kk - 1) * cr::tm_for(kk) * 8);
  const unsigned depth = w >= 2 ? w - 2 : 0;  // K = 2 emulates the deepest lines
  if (word_bits && depth) b.units18 = ceil_div(word_bits, 36) * ceil_div(depth, 512);
  return b;
}

LineBufferBram traditional_line_buffer_bram(unsigned k, unsigned w) {
  LineBufferBram b;
  if (k < 2 || w <= k) return b;
  const unsigned width = cr::tm_for(k) * 8, depth = w - k;
  b.bits = uint64_t{k - 1} * depth * width;
  b.units18 = (k - 1) * ceil_div(width, 18) * ceil_div(depth, 1024);
  return b;
}

unsigned regarray_registers_used(unsigned k) { return k * k * cr::tm_for(k) / 2; }

// ---- core ----

CnnReconfCore::CnnReconfCore(const CnnReconfConfig& cfg, AxisFifo& s_axis_ifmap,
                             AxisFifo& s_axis_kernel, AxisFifo& m_axis_ofmap)
    : cfg_(cfg), in_(s_axis_ifmap), kin_(s_axis_kernel), out_(m_axis_ofmap), regs_("cnn_reconf") {
  cfg_.validate();
  if (in_.width_bytes() != 8) bad("s_axis_ifmap width (bytes)", in_.width_bytes(), "8");
  if (kin_.width_bytes() != 8) bad("s_axis_kernel width (bytes)", kin_.width_bytes(), "8");
  if (out_.width_bytes() < cfg_.t_n || out_.width_bytes() > 8)
    bad("m_axis_ofmap width (bytes)", out_.width_bytes(), "T_N .. 8 (one byte per CE)");
  cms_ = cfg_.convmacs();
  bank_slots_ = cms_ * cr::kSlotStride;
  lsbw_ = std::max(1u, cfg_.lsb_word_bytes());
  win_.assign(bank_slots_, 0);
  cm_out_.assign(static_cast<size_t>(cfg_.t_n) * cms_, 0);
  lsb_.assign(static_cast<size_t>(cfg_.w_max) * lsbw_, 0);
  ofm_.assign(static_cast<size_t>(cfg_.h_max) * cfg_.w_max * cfg_.t_n, 0);
  pool_line_.assign(static_cast<size_t>(cfg_.w_max) * cfg_.t_n, 0);
  for (auto& b : kbank_) b.assign(static_cast<size_t>(cfg_.t_n) * bank_slots_, 0);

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
  regs_.add(r::kN, {"N", 8, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kH, {"H", 12, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kW, {"W", 12, 0xFFFF, 0, nullptr, nullptr});
  regs_.add(r::kK, {"K", 3, 0xF, 0, nullptr, nullptr});
  regs_.add(r::kStride, {"STRIDE", 1, 0x3, 0, nullptr, nullptr});
  regs_.add(r::kPad, {"PAD", 1, 0x7, 0, nullptr, nullptr});
  regs_.add(r::kPool, {"POOL", 0, 0x1, 0, nullptr, nullptr});
  regs_.add(r::kShift, {"SHIFT", 8, 0x1F, 0, nullptr, nullptr});
  regs_.add(r::kTm, {"TM", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kSteps, {"STEPS", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kOutH, {"OUT_H", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kOutW, {"OUT_W", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kCycles, {"CYCLES", 0, 0, 0, nullptr, nullptr});
  regs_.add(r::kHwConfig,
            {"HWCONFIG", cfg_.t_n | cfg_.k_max << 8 | cfg_.w_max << 16, 0, 0, nullptr, nullptr});
  regs_.add(r::kHwTm, {"HWTM", cfg_.t_m_k3 | cfg_.t_m_k5 << 8 | cfg_.t_m_k7 << 16 | cfg_.t_n << 24, 0, 0, nullptr, nullptr});
}

bool CnnReconfCore::irq() const {
  return (regs_.get(r::kCtrl) & r::kCtrlIrqEn) &&
         (regs_.get(r::kStatus) & (r::kStatusDone | r::kStatusErr));
}

bool CnnReconfCore::done() const { return (regs_.get(r::kStatus) & r::kStatusDone) != 0; }

void CnnReconfCore::start(const CnnReconfLayer& l) {
  l.validate(cfg_);
  regs_.write(r::kM, l.m);
  regs_.write(r::kN, l.n);
  regs_.write(r::kH, l.h);
  regs_.write(r::kW, l.w);
  regs_.write(r::kK, l.k);
  regs_.write(r::kStride, l.stride);
  regs_.write(r::kPad, l.pad);
  regs_.write(r::kPool, l.pool ? r::kPoolMax2x2 : r::kPoolNone);
  regs_.write(r::kShift, l.shift);
  regs_.write(r::kCtrl, regs_.get(r::kCtrl) | r::kCtrlStart);
}

void CnnReconfCore::begin_layer(uint64_t cycle) {
  start_pending_ = false;
  CnnReconfLayer l;
  l.m = regs_.get(r::kM);
  l.n = regs_.get(r::kN);
  l.h = regs_.get(r::kH);
  l.w = regs_.get(r::kW);
  l.k = regs_.get(r::kK);
  l.stride = regs_.get(r::kStride);
  l.pad = regs_.get(r::kPad);
  l.pool = regs_.get(r::kPool) == r::kPoolMax2x2;
  l.shift = regs_.get(r::kShift);
  try {
    l.validate(cfg_);
  } catch (const std::invalid_argument&) {
    // Firmware-facing: a bad layer is refused with ERR (+ IRQ) and nothing runs.
    regs_.set_bits(r::kStatus, r::kStatusErr);
    return;
  }
  lp_ = l;
  // kSize reconfigures the RegArray packing, the Line Shift Buffer slicing and the CE pattern.
  const cr::Pattern pat = cr::pattern_for(l.k);
  tm_ = cfg_.tm_for(l.k);
  kk_ = l.k * l.k;
  ppb_ = 8 / tm_;
  mgs_ = l.m_groups(cfg_);
  steps_ = l.steps(cfg_);
  ho_ = l.conv_h();
  wo_ = l.conv_w();
  m_last_ = l.m - (mgs_ - 1) * tm_;
  frame_ = uint64_t{l.h} * l.w;
  positions_ = frame_ * steps_;
  windows_total_ = uint64_t{ho_} * wo_ * steps_;
  out_expected_ = uint64_t{l.out_h()} * l.out_w() * l.n_groups(cfg_);
  out_count_ = 0;

  // ConvMAC slot of every window value: linear index m*K*K + s*K + t over the pattern bounds.
  bounds_ = cr::convmac_bounds(pat, tm_, cms_);
  const unsigned len = tm_ * kk_;
  wdest_.assign(len, 0);
  segs_ = 0;
  for (unsigned i = 0; i < len; ++i) {
    unsigned seg = 0;
    while (seg + 1 < cms_ && i >= bounds_[seg + 1]) ++seg;
    wdest_[i] = static_cast<uint16_t>(seg * cr::kSlotStride + (i - bounds_[seg]));
    segs_ = std::max(segs_, seg + 1);
  }
  // Kernel stream block of a step: bytes in (n, s, t, m) order, m fastest (Figure 5.4 order).
  k_block_bytes_ = cfg_.t_n * len;
  kdest_.assign(k_block_bytes_, 0);
  for (unsigned b = 0; b < k_block_bytes_; ++b) {
    const unsigned n = b / len, rem = b % len, st = rem / tm_, m = rem % tm_;
    kdest_[b] = static_cast<uint16_t>(n * bank_slots_ + wdest_[m * kk_ + st]);
  }
  // Dot-product banks in RegArray order: coefficient (s, t, m) at line K-1-s, word K-1-t.
  ra_len_ = len;
  ra_pad_len_ = (len + 15) / 16 * 16;
  // The host's byte kernel for this shape takes its coefficients as int8 in the quad layout.
  dots_bytes_ = cfg_.plain_dots ? nullptr : cr::ce_dots_bytes_for(ra_pad_len_, cfg_.t_n);
  kdot_dest_.assign(k_block_bytes_, 0);
  kdot_m_.assign(k_block_bytes_, 0);
  for (unsigned b = 0; b < k_block_bytes_; ++b) {
    const unsigned n = b / len, rem = b % len, st = rem / tm_, m = rem % tm_, s = st / l.k, t = st % l.k;
    const unsigned i = ((l.k - 1 - s) * l.k + (l.k - 1 - t)) * tm_ + m;
    kdot_dest_[b] = static_cast<uint16_t>(dots_bytes_ ? cr::quad_index(n, i, cfg_.t_n) : n * ra_pad_len_ + i);
    kdot_m_[b] = static_cast<uint8_t>(m);
  }
  for (unsigned i = 0; i < 2; ++i) {
    kdot_[i].assign(dots_bytes_ ? 0 : size_t{cfg_.t_n} * ra_pad_len_, 0);
    kbytes_[i].assign(dots_bytes_ ? cr::quad_size(ra_pad_len_, cfg_.t_n) : 0, 0);
  }
  bord_.assign(ra_pad_len_, 0);
  for (auto& bank : kbank_) std::fill(bank.begin(), bank.end(), int16_t{0});
  kbank_full_[0] = kbank_full_[1] = false;
  kl_step_ = kl_bytes_ = 0;
  netlists_.clear();
  if (cfg_.netlist_eval)
    for (unsigned c = 0; c < cms_; ++c)  // K7: DSP17 idles in the first T_M ConvMACs
      netlists_.emplace_back(pat, pat == cr::Pattern::kK7 ? c >= tm_ : c >= cms_ / 2);

  // Reconfigurable buffer: room for 64 shifts between two copies back to the top, and the zero
  // padding of the dot products above the array.
  ra_top_ = 64 * tm_;
  ra_buf_.assign(ra_top_ + ra_pad_len_, 0);
  ra_off_ = ra_top_;
  lsb_depth_ = l.k >= 2 ? l.w - l.k : 0;
  lsb_ptr_ = lsb_wraps_ = 0;
  shifted_ = 0;
  cur_left_ = cur_idx_ = 0;
  pos_in_frame_ = 0;
  ws_ = ws_mg_ = ws_ng_ = wr_ = wc_ = 0;
  windows_issued_ = 0;
  update_window_need();
  // Output rows and columns whose windows lie inside the ifmap (no padding, no neighbouring frame).
  macs_per_window_ = uint64_t{tm_} * kk_ * cfg_.t_n;
  row_inside_.assign(ho_, 0);
  col_inside_.assign(wo_, 0);
  for (unsigned i = 0; i < ho_; ++i) {
    const int y0 = static_cast<int>(i * l.stride) - static_cast<int>(l.pad);
    row_inside_[i] = y0 >= 0 && y0 + static_cast<int>(l.k) <= static_cast<int>(l.h);
  }
  for (unsigned i = 0; i < wo_; ++i) {
    const int x0 = static_cast<int>(i * l.stride) - static_cast<int>(l.pad);
    col_inside_[i] = x0 >= 0 && x0 + static_cast<int>(l.k) <= static_cast<int>(l.w);
  }

  // Pipeline.
  lat_cm_ = cr::ConvMacNetlist(pat, false).latency();
  lat_tail_ = 2 * cr::final_chain_dsps(cms_) + kOfmapsStoreLatency + kReluLatency;
  ring_.assign(lat_cm_ + lat_tail_, Token{});
  vals_.assign(static_cast<size_t>(lat_cm_ + lat_tail_) * cfg_.t_n, 0);
  head_ = 0;
  advances_ = first_win_advance_ = 0;
  meas_taken_ = first_win_taken_ = false;
  out_valid_ = false;

  start_cycle_ = cycle;
  busy_ = true;
  regs_.set(r::kTm, tm_);
  regs_.set(r::kSteps, steps_);
  regs_.set(r::kOutH, l.out_h());
  regs_.set(r::kOutW, l.out_w());
  regs_.set(r::kStatus, regs_.get(r::kStatus) | r::kStatusBusy);
}

void CnnReconfCore::load_kernels() {
  const unsigned bank = kl_step_ & 1;
  if (!kin_.can_pop()) {
    kin_.note_starve();
    return;
  }
  const AxisBeat& b = kin_.pop_ref();
  ++kernel_beats;
  int16_t* dst = kbank_[bank].data();
  const unsigned n = std::min(8u, k_block_bytes_ - kl_bytes_);
  // Ifmaps beyond M in the last group read as zero: their coefficients count as zero.
  const unsigned mv = kl_step_ % mgs_ == mgs_ - 1 ? m_last_ : tm_;
  // Only the evaluation in use reads its bank: the ConvMAC slots (netlist_eval) or the dot
  // products' coefficients (int8 for the byte kernel).
  const uint64_t d = b.data[0];
  const uint16_t* kd = &kdot_dest_[kl_bytes_];
  const uint8_t* km = &kdot_m_[kl_bytes_];
  if (cfg_.netlist_eval) {
    for (unsigned i = 0; i < n; ++i) dst[kdest_[kl_bytes_ + i]] = static_cast<int8_t>(d >> (8 * i));
  } else if (dots_bytes_) {
    int8_t* kb = kbytes_[bank].data();
    for (unsigned i = 0; i < n; ++i) kb[kd[i]] = km[i] < mv ? static_cast<int8_t>(d >> (8 * i)) : int8_t{0};
  } else {
    int16_t* kp = kdot_[bank].data();
    for (unsigned i = 0; i < n; ++i) kp[kd[i]] = km[i] < mv ? int16_t{static_cast<int8_t>(d >> (8 * i))} : int16_t{0};
  }
  kl_bytes_ += 8;
  if (kl_bytes_ >= k_block_bytes_) {
    kbank_full_[bank] = true;
    ++kl_step_;
    kl_bytes_ = 0;
  }
}

template <unsigned TM>
void CnnReconfCore::take_position_tm(int16_t* dst) {
  if (cur_left_ == 0) {
    const AxisBeat& beat = in_.pop_ref();
    ++in_beats;
    // The beat's eight bytes, one int16 each: the position itself (T_M = 8) or cur_.
    const uint64_t d = beat.data[0];
    int16_t* bytes = TM == 8 ? dst : cur_;
#if defined(__SSE2__)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(bytes),
                     _mm_unpacklo_epi8(_mm_cvtsi64_si128(static_cast<long long>(d)), _mm_setzero_si128()));
#else
    for (unsigned i = 0; i < 8; ++i) bytes[i] = static_cast<uint8_t>(d >> (8 * i));
#endif
    if (TM == 8) {  // the beat is the position
      if (++pos_in_frame_ == frame_) pos_in_frame_ = 0;
      return;
    }
    cur_left_ = ppb_;
    cur_idx_ = 0;
  }
  // Position p of a beat: bytes p*T_M .. p*T_M + T_M-1, one per ifmap of the group.
  std::memcpy(dst, cur_ + cur_idx_ * TM, TM * sizeof(int16_t));
  ++cur_idx_;
  --cur_left_;
  if (++pos_in_frame_ == frame_) {  // a frame ends with its own (possibly partial) beat
    pos_in_frame_ = 0;
    cur_left_ = 0;
  }
}

bool CnnReconfCore::next_position(int16_t* dst) {
  if (cur_left_ == 0 && !in_.can_pop()) {
    in_.note_starve();
    return false;
  }
  switch (tm_) {
    case 8:
      take_position_tm<8>(dst);
      break;
    case 4:
      take_position_tm<4>(dst);
      break;
    case 2:
      take_position_tm<2>(dst);
      break;
    default:
      take_position_tm<1>(dst);
  }
  return true;
}

template <unsigned TM>
int16_t* CnnReconfCore::shift_room_tm() {
  const unsigned k = lp_.k, line = k * TM;
  if (ra_off_ < TM) {
    std::memmove(&ra_buf_[ra_top_], &ra_buf_[ra_off_], ra_len_ * sizeof(int16_t));
    ra_off_ = ra_top_;
  }
  // Every word moves one position up: word K-1 of line l (its line output) becomes word 0 of
  // line l+1, the last word of line K-1 leaves.
  ra_off_ -= TM;
  int16_t* ra = &ra_buf_[ra_off_];
  if (lsb_depth_ > 0) {
    // One read and one write at the pointer: the word read was written W-K shifts ago. The line
    // outputs, concatenated, are the write word; slice l-1 of the read word enters line l.
    int16_t* word = &lsb_[static_cast<size_t>(lsb_ptr_) * lsbw_];
    for (unsigned l = 1; l < k; ++l) {
      int16_t tmp[TM];
      std::memcpy(tmp, ra + l * line, sizeof tmp);
      std::memcpy(ra + l * line, word + (l - 1) * TM, sizeof tmp);
      std::memcpy(word + (l - 1) * TM, tmp, sizeof tmp);
    }
    if (++lsb_ptr_ == lsb_depth_) {
      lsb_ptr_ = 0;
      ++lsb_wraps_;
    }
  }  // W = K: the lines follow each other directly
  ++shifted_;
  return ra;
}

inline void CnnReconfCore::update_window_need() {
  // Newest position of the window of output (wr_, wc_): its bottom-right value, or the last
  // column of the row when the window reaches into the right padding.
  const unsigned k = lp_.k, s = lp_.stride, p = lp_.pad;
  const unsigned i = wr_ * s + k - 1 - p;
  const unsigned j = std::min(wc_ * s + k - 1 - p, lp_.w - 1);
  need_ = ws_ * frame_ + uint64_t{i} * lp_.w + j;
}

inline void CnnReconfCore::advance_window_pointer() {
  ++windows_issued_;
  if (++wc_ >= wo_) {
    wc_ = 0;
    if (++wr_ >= ho_) {
      wr_ = 0;
      kbank_full_[ws_ & 1] = false;  // the step's last window left: its bank may be reloaded
      ++ws_;
      if (++ws_mg_ == mgs_) {
        ws_mg_ = 0;
        ++ws_ng_;
      }
      ++steps_done;
    }
  }
  update_window_need();
}

// The same masking as convmac_window over the RegArray: window row s is line K-1-s, column t
// (inside the ifmap) word j-x0-t, and the coefficients sit at word K-1-t of the line, so a row's
// valid columns are one contiguous range of words in both, the coefficients d = x0+K-1-j words
// further (the right padding). A border window's valid words are copied to where their
// coefficients are, in a zeroed copy (bord_), and go through the kernel that runs the windows
// inside the ifmap over the RegArray as it stands. Each CE's total in out[n] (the
// sums are exact in 32 bits: see cnn_reconf_dots.h).
template <unsigned TM>
void CnnReconfCore::dot_window(int y0, int x0, int j, int32_t* out) {
  const int k = static_cast<int>(lp_.k), line = k * static_cast<int>(TM);
  const int h = static_cast<int>(lp_.h), w = static_cast<int>(lp_.w);
  const unsigned len = ra_pad_len_;
  const int16_t* ra = this->ra();
  const unsigned bank = ws_ & 1;
  const int s_lo = std::max(0, -y0), s_hi = std::min(k - 1, h - 1 - y0);
  const int t_lo = std::max(0, -x0), t_hi = std::min(k - 1, w - 1 - x0);
  // A window wholly inside the ifmap never comes here: issue_window_tm() runs it on the
  // RegArray directly (row_inside_, col_inside_ are the same test per output row and column).
  if (s_lo > s_hi || t_lo > t_hi) {
    std::fill_n(out, cfg_.t_n, int32_t{0});
    return;
  }
  int16_t* bd = bord_.data();
  for (unsigned i = 0; i < len; i += 16) std::memset(bd + i, 0, 16 * sizeof(int16_t));  // len: multiple of 16
  const int d = x0 + k - 1 - j, q_lo = k - 1 - t_hi, words = t_hi - t_lo + 1;
  for (int s = s_lo; s <= s_hi; ++s) {
    const int l = (k - 1 - s) * line;
    int16_t* dst = bd + l + q_lo * static_cast<int>(TM);
    const int16_t* src = ra + l + (q_lo - d) * static_cast<int>(TM);
    copy_small(dst, src, static_cast<size_t>(words) * TM * sizeof(int16_t));
  }
  ce_dots(bd, bank, out);
}

template <unsigned TM>
void CnnReconfCore::issue_window_tm(uint64_t cycle) {
  int32_t* out = &vals_[static_cast<size_t>(head_) * cfg_.t_n];
  if (!cfg_.netlist_eval && row_inside_[wr_] && col_inside_[wc_]) {
    ce_dots(ra(), ws_ & 1, out);  // one dot product over the RegArray as it stands
  } else {
    const int st = static_cast<int>(lp_.stride), pd = static_cast<int>(lp_.pad);
    const int w = static_cast<int>(lp_.w);
    const int y0 = static_cast<int>(wr_) * st - pd, x0 = static_cast<int>(wc_) * st - pd;
    const int j = std::min(x0 + static_cast<int>(lp_.k) - 1, w - 1);
    if (cfg_.netlist_eval)
      convmac_window(y0, x0, j, ws_mg_ == mgs_ - 1 ? m_last_ : tm_, out);
    else
      dot_window<TM>(y0, x0, j, out);
  }
  Token& t = ring_[head_];
  t.valid = true;
  t.mg = ws_mg_;
  t.ng = ws_ng_;
  t.r = wr_;
  t.c = wc_;
  if (!first_win_taken_) {
    first_win_taken_ = true;
    first_win_cycle_ = cycle;
    first_win_advance_ = advances_;
  }
  ++windows;
  macs += macs_per_window_;
  advance_window_pointer();
}

// Window values from the RegArray: line K-1-s holds window row s, word j-x holds column x.
// Recognize-borders masking: rows/columns outside the ifmap (padding, or the neighbouring frame)
// and ifmaps beyond M read as zero.
template <class F>
void CnnReconfCore::for_each_window_column(int y0, int x0, int j, F&& f) const {
  const unsigned k = lp_.k, tm = tm_, line = k * tm;
  const int h = static_cast<int>(lp_.h), w = static_cast<int>(lp_.w);
  const int16_t* ra = this->ra();
  for (unsigned s = 0; s < k; ++s) {
    const int y = y0 + static_cast<int>(s);
    if (y < 0 || y >= h) continue;
    const int16_t* lbase = ra + (k - 1 - s) * line;
    for (unsigned t = 0; t < k; ++t) {
      const int x = x0 + static_cast<int>(t);
      if (x < 0 || x >= w) continue;
      f(s, t, lbase + (j - x) * tm);
    }
  }
}

void CnnReconfCore::convmac_window(int y0, int x0, int j, unsigned mv, int32_t* out) {
  const unsigned k = lp_.k;
  std::fill(win_.begin(), win_.end(), int16_t{0});
  for_each_window_column(y0, x0, j, [&](unsigned s, unsigned t, const int16_t* src) {
    const uint16_t* dst = &wdest_[s * k + t];
    for (unsigned m = 0; m < mv; ++m) win_[dst[m * kk_]] = src[m];
  });
  // T_N CEs x ConvMACs, then the final chain's sum of each CE's ConvMAC outputs.
  const int16_t* bank = kbank_[ws_ & 1].data();
  for (unsigned n = 0; n < cfg_.t_n; ++n) {
    const int16_t* cf = bank + n * bank_slots_;
    int32_t* cm = &cm_out_[static_cast<size_t>(n) * cms_];
    for (unsigned c = 0; c < cms_; ++c) {
      cm[c] = c < segs_ ? static_cast<int32_t>(netlists_[c].evaluate(&win_[c * cr::kSlotStride],
                                                                      cf + c * cr::kSlotStride))
                        : 0;
    }
    int32_t sum = 0;
    for (unsigned c = 0; c < cms_; ++c) sum += cm[c];
    out[n] = sum;
  }
}


void CnnReconfCore::output_value(const uint8_t* v, unsigned rr, unsigned cc, unsigned ng) {
  const unsigned tn = cfg_.t_n;
  unsigned orow = rr, ocol = cc;
  const uint8_t* src = v;
  if (lp_.pool) {
    // 2x2 max pooling: a line of partial maxima, one entry per pooled column; a block is
    // complete on its second row and second column (or the last ones, for odd sizes).
    uint8_t* acc = &pool_line_[static_cast<size_t>(cc / 2) * tn];
    if ((rr & 1) == 0 && (cc & 1) == 0) {
      std::memcpy(acc, v, tn);
    } else {
      for (unsigned n = 0; n < tn; ++n) acc[n] = std::max(acc[n], v[n]);
    }
    const bool row_done = (rr & 1) || rr + 1 == ho_;
    const bool col_done = (cc & 1) || cc + 1 == wo_;
    if (!row_done || !col_done) return;
    orow = rr / 2;
    ocol = cc / 2;
    src = acc;
  }
  // Packing: byte n of the 64-bit beat = ofmap ng*T_N + n at this position.
  out_reg_ = AxisBeat{};
  for (unsigned n = 0; n < tn; ++n) out_reg_.data[0] |= uint64_t{src[n]} << (8 * n);
  out_reg_.keep = (1ull << tn) - 1;
  out_reg_.last = orow + 1 == lp_.out_h() && ocol + 1 == lp_.out_w();
  out_reg_.user = (orow == 0 && ocol == 0) ? 1u : 0u;
  out_reg_.dest = static_cast<uint8_t>(ng);
  out_valid_ = true;
}

#if defined(__SSE2__)
// T_N = 2, 4 or 8 totals in at most two 4-lane vectors; ReLU, shift and clamp by saturating packs
// (x <= 0 -> 0, above 255 -> 255).
template <unsigned TN>
void CnnReconfCore::finalize_tn(const Token& t, const int32_t* sums) {
  static_assert(TN == 2 || TN == 4 || TN == 8, "T_N of the vector path");
  auto load = [](const int32_t* p) {
    return TN == 2 ? _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))
                   : _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  };
  auto store = [](int32_t* p, __m128i v) {
    if (TN == 2)
      _mm_storel_epi64(reinterpret_cast<__m128i*>(p), v);
    else
      _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v);
  };
  int32_t* mem = &ofm_[(static_cast<size_t>(t.r) * wo_ + t.c) * TN];
  __m128i lo = load(sums), hi = TN == 8 ? load(sums + 4) : _mm_setzero_si128();
  if (t.mg != 0) {
    lo = _mm_add_epi32(lo, load(mem));
    if (TN == 8) hi = _mm_add_epi32(hi, load(mem + 4));
  }
  if (t.mg + 1 < mgs_) {
    store(mem, lo);
    if (TN == 8) store(mem + 4, hi);
    return;
  }
  const __m128i sh = _mm_cvtsi32_si128(static_cast<int>(lp_.shift));
  const __m128i q16 = _mm_packs_epi32(_mm_sra_epi32(lo, sh), _mm_sra_epi32(hi, sh));
  alignas(16) uint8_t q[16];
  _mm_store_si128(reinterpret_cast<__m128i*>(q), _mm_packus_epi16(q16, q16));
  output_value(q, t.r, t.c, t.ng);
}
#endif

void CnnReconfCore::finalize(const Token& t, const int32_t* sums) {
  // Ofmaps store: pixel-wise accumulation over the ifmap groups; the last group goes on to ReLU.
  const unsigned tn = cfg_.t_n, mg = t.mg, ng = t.ng;
#if defined(__SSE2__)
  switch (tn) {
    case 8:
      return finalize_tn<8>(t, sums);
    case 4:
      return finalize_tn<4>(t, sums);
    case 2:
      return finalize_tn<2>(t, sums);
    default:
      break;
  }
#endif
  int32_t* mem = &ofm_[(static_cast<size_t>(t.r) * wo_ + t.c) * tn];
  if (mg == 0) {
    std::memcpy(mem, sums, sizeof(int32_t) * tn);
  } else {
    for (unsigned n = 0; n < tn; ++n)
      mem[n] = static_cast<int32_t>(static_cast<uint32_t>(mem[n]) + static_cast<uint32_t>(sums[n]));
  }
  if (mg + 1 < mgs_) return;
  uint8_t q[8];
  for (unsigned n = 0; n < tn; ++n) q[n] = cnn_ref::relu_quant(mem[n], lp_.shift);
  output_value(q, t.r, t.c, ng);
}

inline void CnnReconfCore::pipeline_exit(uint64_t cycle) {
  // The window issued lat_cm_ + lat_tail_ advances ago leaves the Ofmaps store and ReLU; the
  // first window's ConvMAC outputs reach the final chain lat_cm_ advances after it was issued.
  Token& t = ring_[head_];
  if (t.valid) {
    finalize(t, &vals_[static_cast<size_t>(head_) * cfg_.t_n]);
    t.valid = false;
  }
  if (!meas_taken_ && first_win_taken_ && advances_ == first_win_advance_ + lat_cm_) {
    meas_taken_ = true;
    meas_cm_ = cycle - first_win_cycle_;
  }
}

void CnnReconfCore::tick(uint64_t cycle) {
  if (!busy_) {
    if (start_pending_) begin_layer(cycle);
    if (!busy_) return;
  }
  switch (tm_) {  // the layer's RegArray word: T_M values
    case 8:
      return tick_tm<8>(cycle);
    case 4:
      return tick_tm<4>(cycle);
    case 2:
      return tick_tm<2>(cycle);
    default:
      return tick_tm<1>(cycle);
  }
}

template <unsigned TM>
void CnnReconfCore::tick_tm(uint64_t cycle) {
  ++busy_cycles;
  // The Kernels store has its own port; it is not behind the clock enable. Bank kl_step_ % 2 is
  // free once every window of step kl_step_ - 2 has left the buffer.
  if (kl_step_ < steps_ && !(kl_step_ >= 2 && ws_ + 2 <= kl_step_) && !kbank_full_[kl_step_ & 1]) load_kernels();
  if (out_valid_) {
    if (!out_.try_push(out_reg_)) {
      ++out_stall_cycles;  // clock enable low: buffer and pipeline hold
      return;
    }
    out_valid_ = false;
    ++out_beats;
    ++out_count_;
  }
  // The layer ends once its ofmaps left and the whole last frame was taken: positions below the
  // last window (stride 2 leaves up to S-1 rows and columns unused) are read and dropped, so the
  // ifmap stream ends clean (its DMA transfer completes) for the next layer.
  if (out_count_ == out_expected_ && shifted_ >= positions_) {
    ++drain_cycles;
    busy_ = false;
    ++layers_done;
    regs_.set(r::kCycles, static_cast<uint32_t>(cycle + 1 - start_cycle_));
    regs_.set(r::kStatus, (regs_.get(r::kStatus) & ~r::kStatusBusy) | r::kStatusDone);
    return;
  }
  pipeline_exit(cycle);
  if (windows_issued_ < windows_total_) {
    bool issued = false, wait = false, shifted = false, starved = false;
    // WindowValid: the RegArray holds the newest value of the next window.
    if (shifted_ > 0 && shifted_ - 1 == need_) {
      if (kbank_full_[ws_ & 1]) {
        issue_window_tm<TM>(cycle);
        issued = true;
      } else {
        wait = true;  // the window stays in the RegArray until its weights are in
        ++kernel_wait_cycles;
      }
    }
    if (!wait && windows_issued_ < windows_total_ && shifted_ <= need_) {
      if (shifted_ < positions_) {
        if (cur_left_ > 0 || in_.can_pop()) {
          take_position_tm<TM>(shift_room_tm<TM>());  // the new position enters word 0 of line 0
          shifted = true;
        } else {
          in_.note_starve();
          ++in_starve_cycles;
          starved = true;
        }
      } else {
        static const int16_t kZero[8] = {};
        std::memcpy(shift_room_tm<TM>(), kZero, TM * sizeof(int16_t));  // after the last frame: padding rows enter without input
        shifted = true;
      }
    }
    // Exactly one bucket per cycle: shift, starve (a window may still have left), hold (a window
    // left and no new value was needed), kernel wait.
    if (shifted)
      ++shift_cycles;
    else if (issued && !starved)
      ++hold_cycles;
  } else {
    int16_t pos[8];
    if (shifted_ < positions_ && next_position(pos)) ++shifted_;  // unused tail of the last frame
    ++drain_cycles;
  }
  head_ = head_ + 1 == lat_cm_ + lat_tail_ ? 0 : head_ + 1;  // the ring's slots
  ++advances_;
}

void CnnReconfCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles with a layer running");
  reg.value(p + ".dsps", cfg_.dsps(), "DSPs", "DSP slices of the T_N CEs and their accumulators");
  reg.value(p + ".bram36", cfg_.bram().bram36(), "RAMB36", "block RAM of the Line Shift Buffer, Ofmaps store, pooling line");
  reg.counter(p + ".shift_cycles", &shift_cycles, "cycles", "cycles a position entered the buffer");
  reg.counter(p + ".hold_cycles", &hold_cycles, "cycles",
              "cycles a window left the RegArray without a shift (right border)");
  reg.counter(p + ".in_starve_cycles", &in_starve_cycles, "cycles",
              "cycles the buffer waited for an ifmap beat");
  reg.counter(p + ".kernel_wait_cycles", &kernel_wait_cycles, "cycles",
              "cycles a window waited for its Kernels store bank");
  reg.counter(p + ".out_stall_cycles", &out_stall_cycles, "cycles",
              "cycles the data path was frozen by a full ofmap stream");
  reg.counter(p + ".drain_cycles", &drain_cycles, "cycles",
              "cycles after the last window (pipeline and output draining)");
  reg.counter(p + ".in_beats", &in_beats, "beats", "64-bit ifmap beats accepted");
  reg.counter(p + ".kernel_beats", &kernel_beats, "beats", "64-bit weight beats accepted");
  reg.counter(p + ".out_beats", &out_beats, "beats", "64-bit ofmap beats sent");
  reg.counter(p + ".windows", &windows, "windows", "T_M-ifmap windows sent to the CEs");
  reg.counter(p + ".macs", &macs, "MACs", "DSP multiply-accumulates (T_M*K*K*T_N per window)");
  reg.counter(p + ".steps", &steps_done, "steps", "computational steps ceil(M/T_M) x N/T_N");
  reg.counter(p + ".layers", &layers_done, "layers", "layers completed");
}

std::vector<StateProbe> CnnReconfCore::probes() const {
  return layer_step_probes(busy_, layers_done, steps_, steps_done);
}

}  // namespace zvp
