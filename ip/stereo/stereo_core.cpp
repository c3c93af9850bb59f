// Disparity computation block of thesis section 3.3.1, Figures 3.6-3.13, cycle by cycle.
//
// The HLS main loop (Figure 3.7) runs n*m + latency iterations with II = h = dr / Pl. The model
// gives every iteration exactly h cycles (its body is h one-cycle stages), so a frame without
// stalls takes (n*m + latency) * h cycles from its first cycle to the push of its last beat:
//   cycle 0 of iteration i  - read one left and one right pixel (i < n*m; both streams at once,
//                             as an HLS pipeline stage with two blocking reads), shift them into
//                             the Image Buffers, transform the two WT x WT windows, shift the
//                             vectors into the MC buffers and the window centres into the
//                             Buffers for weights (Figure 3.6); from i = n*m on, zeros enter;
//   cycle k (0..h-1)        - Window Selection of partition k (Figure 3.10), Compute
//                             Dissimilarity of its Pl levels (Figure 3.12), SelectMin and the
//                             running minimum of Figure 3.13;
//   cycle h-1               - for i >= latency, write the disparity of pixel i - latency.
// A missing input beat holds the loop in cycle 0 (starve), a full m_axis holds it in cycle h-1
// (stall); nothing else moves, as in a stalled HLS pipeline.
//
// latency = m*sT + sT + m*s + s iterations: the Image Buffer centre lags the newest pixel by
// m*sT + sT positions and the aggregation-window centre lags the newest vector by m*s + s. The
// right-channel buffers are W + dmax columns wide so that the dr candidate windows of a pixel
// (columns dmin..dmax to its left) are already inside them: they add no latency.
//
// Borders (the same as stereo_algo): no border logic. Windows slide over the raster stream, so
// they wrap from one row into the next; before the frame the buffers hold their reset value
// (0) and after the last pixel zeros are shifted in. The Transformation output of a centre
// outside the frame is the zero vector (its valid bit is low).
//
// Simulation shortcut (results and timing unchanged): the matching cost (5) of a left vector
// against its dr candidates is computed once, when the vector enters the left MC buffer (its
// candidates are then in row 0 of the right MC buffer), and carried with it through the buffer;
// the hardware recomputes the same values from the same two buffered vectors in every one of
// the W*W windows that use them. Likewise the weights w(Q,C) of a candidate window are computed
// once, when its centre reaches column dmin of the right buffers, and serve the following dr
// pixels (level dd of a pixel is the window of column dmin dd iterations before).
#include "ip/stereo/stereo_core.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "platform/sim/simd_clones.h"
#include "platform/sim/stats.h"

namespace zvp {

namespace {

// Figure 3.9(a) as bit tests on diff_n = |diff| >> 2 (6 bits); the diff_n = 0 branch, absent
// from the printed listing, is the 16 of equation (4a).
unsigned fig39_magnitude(unsigned abs_diff) {
  const unsigned diff_n = (abs_diff >> 2) & 0x3Fu;
  if ((diff_n & 0x10u) || (diff_n & 0x20u)) return 0;
  if ((diff_n & 0x08u) && (diff_n & 0x04u)) return 1;
  if (diff_n & 0x08u) return 1u << 1;
  if (diff_n & 0x04u) return 1u << 2;
  if (diff_n & 0x02u) return 1u << 3;
  if (diff_n & 0x01u) return (1u << 4) - (1u << 2);
  return 1u << 4;
}

inline unsigned sad(const uint8_t* a, const uint8_t* b, unsigned n) {
  unsigned sum = 0;
  for (unsigned i = 0; i < n; ++i) sum += static_cast<unsigned>(std::abs(int(a[i]) - int(b[i])));
  return sum;
}


[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("stereo: " + what); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Config

uint64_t StereoCoreConfig::latency_for(unsigned m) const {
  const uint64_t st = (wt - 1) / 2, s = (w - 1) / 2;
  return m * st + st + m * s + s;
}

StereoParams StereoCoreConfig::algo() const {
  StereoParams p;
  p.wt = wt;
  p.w = w;
  p.dmin = dmin;
  p.dmax = dmax;
  p.diss_int_bits = diss_int_bits;
  p.diss_frac_bits = diss_frac_bits;
  return p;
}

void StereoCoreConfig::validate() const {
  algo().validate();
  if (pl == 0) bad("pl = 0, accepted a divisor of dr = " + std::to_string(dr()));
  if (dr() % pl != 0)
    bad("pl = " + std::to_string(pl) + " does not divide dr = dmax - dmin + 1 = " +
        std::to_string(dr()) + ", accepted divisors of dr");
  const unsigned min_width = std::max(wt, w + dmax) + 1;
  if (width < min_width)
    bad("width = " + std::to_string(width) + ", accepted " + std::to_string(min_width) +
        "..8192 (a row must be longer than WT and than W + dmax)");
  if (width > 8192) bad("width = " + std::to_string(width) + ", accepted up to 8192");
  const unsigned min_height = std::max(wt, w);
  if (height < min_height)
    bad("height = " + std::to_string(height) + ", accepted >= " + std::to_string(min_height) +
        " (the windows must fit in the frame)");
  if (max_width != 0 && (max_width < width || max_width > 8192))
    bad("max_width = " + std::to_string(max_width) + ", accepted 0 or width (" +
        std::to_string(width) + ")..8192");
}

// ---------------------------------------------------------------------------------------------
// Window buffer of Figure 3.8

void StereoWindowBuffer::configure(unsigned rows, unsigned cols, unsigned elem_bytes,
                                   unsigned max_row_period) {
  rows_ = rows;
  cols_ = cols;
  elem_ = elem_bytes;
  ring_.assign(2 * ((static_cast<size_t>(rows) - 1) * max_row_period + cols) * elem_, 0);
}

void StereoWindowBuffer::start(unsigned row_period, const uint8_t* fill) {
  period_ = row_period;
  len_ = (static_cast<size_t>(rows_) - 1) * row_period + cols_;
  for (size_t i = 0; i < 2 * len_; ++i) std::memcpy(&ring_[i * elem_], fill, elem_);
  head_ = 0;
}

void StereoWindowBuffer::push(const uint8_t* elem) {
  head_ = head_ == 0 ? len_ - 1 : head_ - 1;
  if (elem_ == 1) {
    ring_[head_] = ring_[head_ + len_] = *elem;
  } else {
    std::memcpy(&ring_[head_ * elem_], elem, elem_);
    std::memcpy(&ring_[(head_ + len_) * elem_], elem, elem_);
  }
}

// ---------------------------------------------------------------------------------------------
// Core

StereoCore::StereoCore(const StereoCoreConfig& cfg, AxisFifo& s_axis_left, AxisFifo& s_axis_right,
                       AxisFifo& m_axis)
    : cfg_(cfg), in_l_(s_axis_left), in_r_(s_axis_right), out_(m_axis), regs_("stereo") {
  cfg_.validate();
  if (cfg_.score_out && m_axis.width_bytes() < 4)
    throw std::invalid_argument("stereo: score_out needs a 4-byte m_axis, '" + m_axis.name() +
                                "' is " + std::to_string(m_axis.width_bytes()) + " byte(s) wide");
  st_ = (cfg_.wt - 1) / 2;
  s_ = (cfg_.w - 1) / 2;
  wt_ = cfg_.wt;
  w_ = cfg_.w;
  pl_ = cfg_.pl;
  dr_ = cfg_.dr();
  h_ = cfg_.h();
  vec_len_ = wt_ * wt_ + 6;
  vec_bytes_ = (vec_len_ + 15) & ~15u;
  costs_off_ = vec_bytes_;
  elem_l_ = vec_bytes_ + 2 * dr_;
  int_bits_ = cfg_.algo().int_bits();
  frac_bits_ = cfg_.diss_frac_bits;

  const unsigned line = cfg_.line_width();
  const unsigned right_cols = w_ + cfg_.dmax;
  img_l_.configure(wt_, wt_, 1, line);
  img_r_.configure(wt_, wt_, 1, line);
  mc_l_.configure(w_, w_, elem_l_, line);
  mc_r_.configure(w_, right_cols, vec_bytes_, line);
  wb_l_.configure(w_, w_, 1, line);
  wb_r_.configure(w_, right_cols, 1, line);

  for (int diff = -255; diff <= 255; ++diff) {
    const int sign = diff >= 0 ? 1 : -1;
    census_code_[diff + 255] =
        static_cast<uint8_t>(16 + sign * static_cast<int>(fig39_magnitude(std::abs(diff))));
  }
  for (unsigned a = 0; a < 256; ++a) weight_code_[a] = static_cast<uint8_t>(fig39_magnitude(a));
  // The if-chain of Figure 3.12 lines 36-56, decided on the bits of the weight.
  for (unsigned v = 0; v <= 16; ++v) {
    ShiftCode& c = shift_[v];
    c.keep_mask = ~0u;
    if (v & 16u)
      c.sh = 4;
    else if ((v & 8u) && (v & 4u))
      c.sh = 4, c.sub_sh = 2, c.sub_mask = ~0u;
    else if (v & 8u)
      c.sh = 3;
    else if (v & 4u)
      c.sh = 2;
    else if (v & 2u)
      c.sh = 1;
    else if (v & 1u)
      c.sh = 0;
    else
      c.keep_mask = 0;
  }
  for (unsigned a = 0; a < 256; ++a) shift_by_diff_[a] = shift_[weight_code_[a]];
  // The vectorised dissimilarity multiplies by the weight codes: valid when every shift code
  // is that multiplication and the threshold form equals the table.
  fast_ok_ = !cfg_.reference_eval;
  for (unsigned a = 0; a < 256; ++a) {
    const unsigned v = weight_code_[a];
    const unsigned thr = 16 - 4 * (a >= 4) - 4 * (a >= 8) - 4 * (a >= 16) - 2 * (a >= 32) -
                         (a >= 48) - (a >= 64);
    if (v != thr || shift_mul(1, shift_[v]) != v || shift_mul(65535u * 16u, shift_[v]) != 65535u * 16u * v)
      fast_ok_ = false;
  }
  // 32-bit sums hold W*W products of at most 16 x 16 x 65535 (W <= 15).
  if (uint64_t{w_} * w_ * 256u * 65535u > 0xFFFFFFFFull) fast_ok_ = false;
  // Regions of Figure 3.3 in window coordinates: register (r, c) holds the pixel sT - r rows
  // and sT - c columns from the centre, so r > sT is north and c > sT is west.
  region_.assign(wt_ * wt_, 6);
  const unsigned lanes = wt_ * wt_ <= 32 ? 32 : 256;  // of census_vector
  region_masks_.assign(6 * lanes, 0);
  for (unsigned r = 0; r < wt_; ++r)
    for (unsigned c = 0; c < wt_; ++c) {
      uint8_t g;
      if (r == st_ && c == st_)
        g = 6;
      else if (c == st_)
        g = 2;  // CC
      else if (r == st_)
        g = 3;  // CR
      else if (r > st_)
        g = c > st_ ? 0 : 1;  // NW, NE
      else
        g = c > st_ ? 4 : 5;  // SW, SE
      region_[r * wt_ + c] = g;
      if (g < 6) region_masks_[g * lanes + r * wt_ + c] = 1;
    }

  rec_l_.assign(elem_l_, 0);
  rec_r_.assign(vec_bytes_, 0);
  zero_l_.assign(elem_l_, 0);
  zero_r_.assign(vec_bytes_, 0);
  for (unsigned k = 0; k < wt_ * wt_; ++k) zero_l_[k] = zero_r_[k] = 16;  // census element 0
  w_ref_.assign(w_ * w_, 0);
  while (wc_ring_ < dr_) wc_ring_ *= 2;
  w_cand_.assign(static_cast<size_t>(w_) * w_ * 2 * wc_ring_, 0);

  using namespace stereo_regs;
  RegDef ctrl;
  ctrl.name = "CTRL";
  ctrl.rw_mask = kCtrlAutoRestart;
  ctrl.on_write = [this](uint32_t, uint32_t written) {
    if (written & kCtrlStart) {
      start_pending_ = true;
      done_ = false;
    }
  };
  ctrl.on_read = [this](uint32_t stored) {
    uint32_t v = stored & kCtrlAutoRestart;
    if (busy())
      v |= kCtrlStart;
    else
      v |= kCtrlIdle;
    if (done_) v |= kCtrlDone;
    return v;
  };
  regs_.add(kCtrl, std::move(ctrl));
  RegDef status;
  status.name = "STATUS";
  status.rw_mask = 0;
  status.w1c_mask = kStatusFrameDone | kStatusCfgError;
  regs_.add(kStatus, std::move(status));
  regs_.add(kIer, RegDef{"IER", 0, kIerFrameDone, 0, nullptr, nullptr});
  regs_.add(kWidth, RegDef{"WIDTH", cfg_.width, 0xFFFFu, 0, nullptr, nullptr});
  regs_.add(kHeight, RegDef{"HEIGHT", cfg_.height, 0xFFFFu, 0, nullptr, nullptr});
  regs_.add(kDmin, RegDef{"DMIN", cfg_.dmin, 0xFFu, 0, nullptr, nullptr});
  regs_.add(kDmax, RegDef{"DMAX", cfg_.dmax, 0xFFu, 0, nullptr, nullptr});
  regs_.add(kFrameCycles, RegDef{"FRAME_CYCLES", 0, 0, 0, nullptr, nullptr});
  const uint32_t config_word = (wt_ << kConfigWtShift) | (w_ << kConfigWShift) |
                               (pl_ << kConfigPlShift) | ((dr_ & 0xFFu) << kConfigDrShift);
  regs_.add(kConfig, RegDef{"CONFIG", config_word, 0, 0, nullptr, nullptr});
}

bool StereoCore::irq() const {
  using namespace stereo_regs;
  return (regs_.get(kStatus) & kStatusFrameDone) && (regs_.get(kIer) & kIerFrameDone);
}

bool StereoCore::begin_frame(uint64_t cycle) {
  using namespace stereo_regs;
  start_pending_ = false;
  const unsigned m = regs_.get(kWidth), n = regs_.get(kHeight);
  const unsigned dmin = regs_.get(kDmin), dmax = regs_.get(kDmax);
  const bool ok = m > std::max(wt_, w_ + cfg_.dmax) && m <= cfg_.line_width() &&
                  n >= std::max(wt_, w_) && dmax >= dmin && dmax - dmin + 1 == dr_ &&
                  dmax <= cfg_.dmax;
  if (!ok) {
    regs_.set_bits(kStatus, kStatusCfgError);
    return false;
  }
  m_ = m;
  n_ = n;
  dmin_ = dmin;
  n_pix_ = static_cast<uint64_t>(m) * n;
  latency_ = cfg_.latency_for(m);
  total_iters_ = n_pix_ + latency_;
  c_t_ = static_cast<uint64_t>(m) * st_ + st_;
  const uint8_t zero = 0;
  img_l_.start(m, &zero);
  img_r_.start(m, &zero);
  mc_l_.start(m, zero_l_.data());
  mc_r_.start(m, zero_r_.data());
  wb_l_.start(m, &zero);
  wb_r_.start(m, &zero);
  iter_ = 0;
  wc_iter_ = 0;
  phase_ = 0;
  fetched_ = computed_ = false;
  running_ = true;
  last_frame_start = cycle;
  return true;
}

void StereoCore::end_frame(uint64_t cycle) {
  using namespace stereo_regs;
  running_ = false;
  done_ = true;
  ++frames;
  last_frame_end = cycle;
  last_frame_cycles = cycle - last_frame_start + 1;
  regs_.set(kFrameCycles, static_cast<uint32_t>(last_frame_cycles));
  regs_.set_bits(kStatus, kStatusFrameDone);
  if (regs_.get(kCtrl) & kCtrlAutoRestart) start_pending_ = true;
}

void StereoCore::tick(uint64_t cycle) {
  if (!running_) {
    if (!start_pending_ || !begin_frame(cycle)) return;
  }
  ++busy_cycles;
  if (phase_ == 0 && !fetched_) {
    uint8_t left = 0, right = 0;
    if (iter_ < n_pix_) {
      if (!in_l_.can_pop() || !in_r_.can_pop()) {
        ++starve_cycles;
        return;
      }
      AxisBeat bl, br;
      in_l_.try_pop(bl);
      in_r_.try_pop(br);
      left = static_cast<uint8_t>(bl.data[0]);
      right = static_cast<uint8_t>(br.data[0]);
      last_id_ = br.id;
      last_dest_ = br.dest;
      ++pixels_in;
    }
    fetch_stage(left, right);
    fetched_ = true;
  }
  const bool producing = iter_ >= latency_;
  if (producing && !computed_) {
    compute_partition(phase_);
    computed_ = true;
  }
  if (phase_ + 1 < h_) {
    ++phase_;
    computed_ = false;
    return;
  }
  if (producing) {
    AxisBeat b;
    b.data[0] = cfg_.score_out ? stereo_stream::pack(dmin_ + min_idx_, min_d_) : dmin_ + min_idx_;
    b.keep = cfg_.score_out ? 0xF : 1;
    b.user = iter_ == latency_ ? 1 : 0;
    b.last = iter_ + 1 == total_iters_;
    b.id = last_id_;
    b.dest = last_dest_;
    if (!out_.try_push(b)) {
      ++stall_cycles;
      return;
    }
    ++pixels_out;
  }
  ++iterations;
  ++iter_;
  phase_ = 0;
  fetched_ = computed_ = false;
  if (iter_ == total_iters_) end_frame(cycle);
}

namespace {
// Transformation of a WT x WT window (wt2 = WT*WT pixels px, row-major from register (0, 0),
// zero-padded to N) with the census elements of Figure 3.9(a) as thresholds on |pixel - centre|
// (the same values as the table, checked at construction) and the region counts as sums over
// per-region masks (zero beyond wt2), over N lanes so that the compiler vectorises both.
template <unsigned N>
__attribute__((always_inline)) inline void census_body(const uint8_t* px, unsigned wt2, const uint8_t* region_masks,
                                                       uint8_t* vec) {
  const int16_t centre = px[wt2 / 2];
  uint8_t code[N], ge[N];
  for (unsigned k = 0; k < N; ++k) {
    const auto diff = static_cast<int16_t>(int16_t{px[k]} - centre);
    const auto a = static_cast<uint16_t>(diff < 0 ? -diff : diff);
    using U = uint16_t;
    const auto mag = static_cast<int16_t>(16 - 4 * U(a >= 4) - 4 * U(a >= 8) - 4 * U(a >= 16) - 2 * U(a >= 32) -
                                          U(a >= 48) - U(a >= 64));
    code[k] = static_cast<uint8_t>(16 + (diff >= 0 ? mag : -mag));
    ge[k] = diff >= 0;
  }
  std::memcpy(vec, code, wt2);
  for (unsigned g = 0; g < 6; ++g) {
    const uint8_t* mask = region_masks + g * N;
    uint8_t n = 0;  // at most 56 (WT = 15)
    for (unsigned k = 0; k < N; ++k) n = static_cast<uint8_t>(n + (ge[k] & mask[k]));
    vec[wt2 + g] = n;
  }
}
ZVP_SIMD_CLONES void census_vector(const uint8_t* px, unsigned wt2, const uint8_t* region_masks, uint8_t* vec) {
  if (wt2 <= 32)
    census_body<32>(px, wt2, region_masks, vec);
  else
    census_body<256>(px, wt2, region_masks, vec);
}
}  // namespace

void StereoCore::transform(const StereoWindowBuffer& win, bool in_frame, uint8_t* vec) const {
  std::memset(vec, 0, vec_bytes_);
  if (!in_frame) {
    std::memset(vec, 16, wt_ * wt_);
    return;
  }
  if (fast_ok_) {
    uint8_t px[256] = {};
    for (unsigned r = 0; r < wt_; ++r) std::memcpy(px + r * wt_, win.at(r, 0), wt_);
    census_vector(px, wt_ * wt_, region_masks_.data(), vec);
    return;
  }
  const int centre = *win.at(st_, st_);
  uint8_t* av = vec + wt_ * wt_;
  for (unsigned r = 0; r < wt_; ++r) {
    const uint8_t* row = win.at(r, 0);
    for (unsigned c = 0; c < wt_; ++c) {
      const int p = row[c];
      const unsigned k = r * wt_ + c;
      vec[k] = census_code_[p - centre + 255];
      if (p >= centre && region_[k] < 6) ++av[region_[k]];
    }
  }
}

void StereoCore::fetch_stage(uint8_t left, uint8_t right) {
  img_l_.push(&left);
  img_r_.push(&right);
  // Transformation of the windows centred c_T positions behind the newest pixel.
  const bool in_frame = iter_ >= c_t_ && iter_ - c_t_ < n_pix_;
  transform(img_l_, in_frame, rec_l_.data());
  transform(img_r_, in_frame, rec_r_.data());
  mc_r_.push(rec_r_.data());
  uint16_t costs[256];
  for (unsigned dd = 0; dd < dr_; ++dd)
    costs[dd] = static_cast<uint16_t>(sad(rec_l_.data(), mc_r_.at(0, dmin_ + dd), vec_bytes_));
  std::memcpy(rec_l_.data() + costs_off_, costs, 2 * dr_);
  mc_l_.push(rec_l_.data());
  wb_l_.push(img_l_.at(st_, st_));
  wb_r_.push(img_r_.at(st_, st_));
  if (fast_ok_) {
    // The candidate window at column dmin: at iteration i + dd it is the one of level dd (the
    // right buffers shift one column per iteration). Latency > dr: every level's window was
    // computed in this frame before the first output.
    const int centre = *wb_r_.at(s_, s_ + dmin_);
    uint8_t* slot = &w_cand_[(0 - wc_iter_) & (wc_ring_ - 1)];
    for (unsigned r = 0; r < w_; ++r) {
      const uint8_t* row = wb_r_.at(r, dmin_);
      for (unsigned c = 0; c < w_; ++c) {
        uint8_t* pos = slot + static_cast<size_t>(r * w_ + c) * 2 * wc_ring_;
        pos[0] = pos[wc_ring_] = weight_code_[std::abs(row[c] - centre)];
      }
    }
    ++wc_iter_;
  }
  if (iter_ >= latency_) {
    // Compute Weights of the reference window, shared by the h partitions of this pixel.
    const int centre = *wb_l_.at(s_, s_);
    for (unsigned r = 0; r < w_; ++r) {
      const uint8_t* row = wb_l_.at(r, 0);
      for (unsigned c = 0; c < w_; ++c)
        w_ref_[r * w_ + c] = weight_code_[std::abs(row[c] - centre)];
    }
  }
}

namespace {
// The dissimilarities of dr levels over a W x W window: window position i has the candidate
// pixels cand[i][dd], the weight wp[i] of the reference window and the memoised costs
// mc[i][dd]; the levels are the inner loop, so that the compiler vectorises it (DR: dr known
// at compile time, the sums then stay in registers).
template <unsigned DR>
__attribute__((always_inline)) inline void window_diss_body(const uint8_t* const* wq_levels,
                                                            const uint8_t* const* mc_bytes, const uint8_t* wp,
                                                            unsigned n_pos, unsigned dr_rt, const uint64_t* masks,
                                                            uint64_t* diss, bool* over) {
  const unsigned dr = DR ? DR : dr_rt;
  uint32_t num[256];
  uint16_t den[256];  // at most 15 x 15 x 256
  uint16_t mc[256];
  std::fill_n(num, dr, uint32_t{0});
  std::fill_n(den, dr, uint16_t{0});
  for (unsigned i = 0; i < n_pos; ++i) {
    const uint8_t* wqs = wq_levels[i];
    std::memcpy(mc, mc_bytes[i], 2 * dr);
    // 16-bit lanes where the values fit (weights <= 16, their product <= 256, MC < 2^16),
    // widened to 32 bits for the products with MC.
    const uint16_t w = wp[i];
    for (unsigned dd = 0; dd < dr; ++dd) {
      const uint16_t ww = static_cast<uint16_t>(wqs[dd] * w);  // w(Q,C) x w(P,R)
      num[dd] += uint32_t{ww} * mc[dd];                     // w(Q,C) x w(P,R) x MC
      den[dd] = static_cast<uint16_t>(den[dd] + ww);
    }
  }
  // ap_ufixed<I+F, I>(num) / ap_ufixed<I+F, I>(den), truncating, F fractional bits: the raw
  // quotient ((num' << F) << F) / (den' << F) is floor(x / den') with x = num' << F (num',
  // den': the integer bits), x below 2^43 (F <= 11). x and den' are exact doubles, and below
  // 2^53 the rounding error of the double quotient (at most x / den' / 2^53) is less than 1 /
  // den', the least distance of x / den' to a larger integer: truncating it is the floor.
  const uint64_t int_mask = masks[0], fix_mask = masks[1];
  const double scale = static_cast<double>(masks[2]);
  for (unsigned dd = 0; dd < dr; ++dd) {
    over[dd] = num[dd] > int_mask;
    const auto x = static_cast<uint32_t>(num[dd] & int_mask);
    const auto y = static_cast<uint32_t>(den[dd] & int_mask);
    const double q = static_cast<double>(x) * scale / static_cast<double>(y ? y : 1u);
    diss[dd] = y ? static_cast<uint64_t>(q) & fix_mask : fix_mask;
  }
}

ZVP_SIMD_CLONES void window_diss(const uint8_t* const* wq_levels, const uint8_t* const* mc, const uint8_t* wp,
                                 unsigned n_pos, unsigned dr, const uint64_t* masks, uint64_t* diss, bool* over) {
  if (dr == 32)
    window_diss_body<32>(wq_levels, mc, wp, n_pos, dr, masks, diss, over);
  else
    window_diss_body<0>(wq_levels, mc, wp, n_pos, dr, masks, diss, over);
}
}  // namespace

// The dissimilarity of every disparity level of the current pixel, computed together when the
// first partition runs (the buffers do not change during an iteration, so each partition
// selects from the same values the hardware computes in its own cycle). The candidate weights
// (w_cand_, from fetch_stage) and the memoised costs of one window position are contiguous
// across levels (window_diss).
void StereoCore::dissimilarities() {
  const uint64_t masks[3] = {(1ull << int_bits_) - 1, (1ull << (int_bits_ + frac_bits_)) - 1, 1ull << frac_bits_};
  const uint8_t* wq[15 * 15];
  const uint8_t* mc[15 * 15];
  // Level dd: the candidate window of dd iterations ago, one slot after the current one.
  const size_t base = (1 - wc_iter_) & (wc_ring_ - 1);
  unsigned i = 0;
  for (unsigned r = 0; r < w_; ++r)
    for (unsigned c = 0; c < w_; ++c, ++i) {
      wq[i] = &w_cand_[static_cast<size_t>(i) * 2 * wc_ring_ + base];
      mc[i] = mc_l_.at(r, c) + costs_off_;
    }
  window_diss(wq, mc, w_ref_.data(), w_ * w_, dr_, masks, diss_, over_);
}

void StereoCore::compute_partition(unsigned k) {
  if (k == 0) {
    if (fast_ok_) dissimilarities();
  }
  uint64_t curr_d = 0;
  unsigned curr_idx = 0;
  for (unsigned y = 0; y < pl_; ++y) {
    const unsigned dd = k * pl_ + y;
    uint64_t d;
    if (fast_ok_) {
      d = diss_[dd];
      if (over_[dd]) ++num_overflows;
    } else {
      d = dissimilarity_reference(dd);
    }
    // SelectMin: the first of equal minima wins.
    if (y == 0 || d < curr_d) {
      curr_d = d;
      curr_idx = y;
    }
  }
  // Figure 3.13 line 8: a later partition replaces the minimum only when strictly smaller.
  if (k == 0 || curr_d < min_d_) {
    min_d_ = curr_d;
    min_idx_ = k * pl_ + curr_idx;
  }
  ++partitions;
}

uint64_t StereoCore::dissimilarity_reference(unsigned dd) {
  const uint64_t int_mask = (1ull << int_bits_) - 1;
  const uint64_t fix_mask = (1ull << (int_bits_ + frac_bits_)) - 1;
  // Window Selection: candidate dd is column dmin + dd of the right buffers.
  const unsigned col = dmin_ + dd;
  const int centre = *wb_r_.at(s_, s_ + col);
  uint64_t num = 0, den = 0;
  for (unsigned r = 0; r < w_; ++r) {
    const uint8_t* cand = wb_r_.at(r, col);
    const uint8_t* left = mc_l_.at(r, 0) + costs_off_ + 2 * dd;
    const uint8_t* wref = &w_ref_[r * w_];
    for (unsigned c = 0; c < w_; ++c) {
      const ShiftCode& wq = shift_by_diff_[std::abs(cand[c] - centre)];
      const ShiftCode& wp = shift_[wref[c]];
      uint16_t mc;
      std::memcpy(&mc, left + static_cast<size_t>(c) * elem_l_, 2);
      const uint32_t par_den = shift_mul(wref[c], wq);  // w(Q,C) x w(P,R)
      const uint32_t par_num = shift_mul(mc, wq);       // w(Q,C) x MC
      num += shift_mul(par_num, wp);                    // w(Q,C) x w(P,R) x MC
      den += par_den;
    }
  }
  if (num > int_mask) ++num_overflows;
  // ap_ufixed<I+F, I>(num) / ap_ufixed<I+F, I>(den): truncating, F fractional bits.
  const uint64_t v_num = (num & int_mask) << frac_bits_;
  const uint64_t v_den = (den & int_mask) << frac_bits_;
  return v_den ? ((v_num << frac_bits_) / v_den) & fix_mask : fix_mask;
}

void StereoCore::register_stats(StatsRegistry& reg, const std::string& prefix) const {
  reg.counter(prefix + ".frames", &frames, "frames", "disparity maps completed");
  reg.counter(prefix + ".busy_cycles", &busy_cycles, "cycles",
              "cycles inside frames, first cycle to the push of the last disparity");
  reg.counter(prefix + ".starve_cycles", &starve_cycles, "cycles",
              "cycles the loop waited for a left/right pixel pair");
  reg.counter(prefix + ".stall_cycles", &stall_cycles, "cycles",
              "cycles the loop waited for room on m_axis");
  reg.counter(prefix + ".pixels_in", &pixels_in, "pixels", "left/right pixel pairs read");
  reg.counter(prefix + ".pixels_out", &pixels_out, "pixels", "disparities written");
  reg.counter(prefix + ".iterations", &iterations, "iterations",
              "main-loop iterations completed (n*m + latency per frame)");
  reg.counter(prefix + ".partitions", &partitions, "passes",
              "ComputeDissimilarity/SelectMin passes of Pl disparity levels");
  reg.counter(prefix + ".num_overflows", &num_overflows, "values",
              "dissimilarity numerators wider than the integer bits (wrapped)");
  reg.counter(prefix + ".last_frame_cycles", &last_frame_cycles, "cycles",
              "length of the last frame");
  const unsigned h = h_;
  reg.derived(
      prefix + ".utilisation",
      [this, h]() {
        return busy_cycles ? static_cast<double>(iterations) * h / static_cast<double>(busy_cycles)
                           : 0.0;
      },
      "ratio", "loop cycles doing work over busy cycles (1 = never stalled or starved)");
}

std::vector<StateProbe> StereoCore::probes() const {
  // 0 idle, 1 START written (the frame begins in the next cycle), 2 a frame: disparities.
  return {StateProbe{"", {"idle", "start", "disparity"},
                     [this] { return running_ ? 2u : start_pending_ ? 1u : 0u; },
                     [this] { return "{\"frame\":" + std::to_string(frames + 1) + "}"; }}};
}

}  // namespace zvp
