#include "ip/stereo_rect/stereo_rect_core.h"

#include <algorithm>
#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

using namespace stereo_pp_regs;

void StereoRectConfig::validate() const {
  if (line_rows < 2 || line_rows > 1024)
    throw std::invalid_argument("line_rows = " + std::to_string(line_rows) + ", accepted 2..1024");
}

StereoRectCore::StereoRectCore(const StereoRectConfig& cfg, RectifyLut map, AxisFifo& s_axis,
                               AxisFifo& m_axis)
    : in_(s_axis), out_(m_axis), cfg_(cfg), map_(std::move(map)), regs_("stereo_rect") {
  cfg_.validate();
  w_ = map_.width, h_ = map_.height;
  n_ = static_cast<uint64_t>(w_) * h_;
  if (w_ < 2 || h_ < 2 || map_.entries.size() != n_)
    throw std::invalid_argument("rectification map does not match its size");
  ready_.assign(n_, 0);
  minrow_.assign(n_ + 1, h_);
  const int64_t w = w_;
  std::vector<uint32_t> lo(n_, h_);
  for (uint64_t i = 0; i < n_; ++i) {
    const RectifyLutEntry& e = map_.entries[i];
    if (!e.inside) continue;
    const int64_t off[4] = {0, 1, w, w + 1};
    int64_t hi = -1, low = static_cast<int64_t>(n_);
    for (int k = 0; k < 4; ++k)
      if (e.inside & (1u << k)) {
        const int64_t idx = e.offset + off[k];
        hi = std::max(hi, idx), low = std::min(low, idx);
      }
    ready_[i] = static_cast<uint64_t>(hi + 1);
    lo[i] = static_cast<uint32_t>(low / w);
  }
  for (uint64_t i = n_; i-- > 0;) minrow_[i] = std::min(minrow_[i + 1], lo[i]);
  // Rows held at once when output i is produced: from the lowest row still needed to the row of
  // its last neighbour.
  for (uint64_t i = 0; i < n_; ++i) {
    if (!ready_[i]) continue;
    const uint64_t top = (ready_[i] - 1) / w_;
    rows_needed_ = std::max<unsigned>(rows_needed_, static_cast<unsigned>(top - minrow_[i] + 1));
  }
  if (rows_needed_ > cfg_.line_rows)
    throw std::invalid_argument("line_rows = " + std::to_string(cfg_.line_rows) +
                                " is too small for this calibration: it needs " +
                                std::to_string(rows_needed_) + " raw rows at once");
  line_.assign(static_cast<size_t>(cfg_.line_rows) * w_, 0);

  RegDef ctrl;
  ctrl.name = "CTRL";
  ctrl.rw_mask = kCtrlAutoRestart;
  ctrl.on_write = [this](uint32_t, uint32_t v) {
    if (v & kCtrlStart) start_pending_ = true;
  };
  ctrl.on_read = [this](uint32_t s) {
    return s | (busy() ? kCtrlStart : 0) | (busy() ? 0 : kCtrlIdle) |
           ((regs_.get(kStatus) & kStatusFrameDone) ? kCtrlDone : 0);
  };
  regs_.add(kCtrl, std::move(ctrl));
  regs_.add(kStatus, RegDef{"STATUS", 0, 0, kStatusFrameDone, nullptr, nullptr});
  RegDef fr{"FRAMES", 0, 0, 0, nullptr, nullptr};
  fr.on_read = [this](uint32_t) { return static_cast<uint32_t>(frames); };
  regs_.add(kFrames, std::move(fr));
  regs_.add(kWidth, RegDef{"WIDTH", w_, 0, 0, nullptr, nullptr});
  regs_.add(kHeight, RegDef{"HEIGHT", h_, 0, 0, nullptr, nullptr});
}

void StereoRectCore::tick(uint64_t) {
  if (!running_) {
    if (!start_pending_) return;
    start_pending_ = false;
    running_ = true;
    in_k_ = out_i_ = 0;
  }
  ++busy_cycles;
  // Output side: one rectified pixel per cycle once its neighbours are in the line buffer.
  const uint64_t need_row = minrow_[out_i_];
  if (out_i_ < n_) {
    if (in_k_ < ready_[out_i_]) {
      ++in_wait_cycles;
    } else if (!out_.can_push()) {
      ++out_stall_cycles;
    } else {
      const RectifyLutEntry& e = map_.entries[out_i_];
      unsigned v = 0;
      if (e.inside) {
        // Neighbour k at raw index offset + {0, 1, w, w + 1}: row and column of the first from
        // one (floor) division, the others by stepping; their line-buffer slots (row modulo
        // line_rows) likewise from the first one's.
        const int64_t w = w_;
        const int64_t r0 = e.offset >= 0 ? e.offset / w : -((w - 1 - e.offset) / w);
        const int64_t c0 = e.offset - r0 * w;
        const bool wrap = c0 + 1 == w;  // the right neighbour starts the next row
        const auto rows = static_cast<int64_t>(cfg_.line_rows);
        const int64_t s0 = ((r0 % rows) + rows) % rows;
        const int64_t s1 = s0 + 1 == rows ? 0 : s0 + 1, s2 = s1 + 1 == rows ? 0 : s1 + 1;
        const int64_t slot[4] = {s0, wrap ? s1 : s0, s1, wrap ? s2 : s1};
        const int64_t col[4] = {c0, wrap ? 0 : c0 + 1, c0, wrap ? 0 : c0 + 1};
        unsigned p[4];
        for (int k = 0; k < 4; ++k)
          p[k] = (e.inside & (1u << k)) ? line_[static_cast<size_t>(slot[k]) * w_ + static_cast<size_t>(col[k])] : 0u;
        const unsigned fc = e.frac_col, fr = e.frac_row;
        const unsigned top = p[0] * (256 - fc) + p[1] * fc;
        const unsigned bot = p[2] * (256 - fc) + p[3] * fc;
        v = (top * (256 - fr) + bot * fr + 32768u) >> 16;
      }
      AxisBeat b;
      b.data[0] = v;
      b.keep = 1;
      b.user = out_i_ == 0;
      b.last = out_i_ + 1 == n_;
      out_.try_push(b);
      ++out_i_, ++pixels_out;
    }
  }
  // Input side: a raw pixel enters when its row slot no longer holds a row still needed.
  if (in_k_ < n_ && in_.can_pop()) {
    const uint64_t row = in_k_ / w_;
    if (row >= need_row + cfg_.line_rows && need_row < h_) {
      ++buffer_full_cycles;
    } else {
      AxisBeat b;
      in_.try_pop(b);
      line_[static_cast<size_t>(row % cfg_.line_rows) * w_ + in_k_ % w_] =
          static_cast<uint8_t>(b.data[0]);
      ++in_k_, ++pixels_in;
    }
  }
  if (out_i_ == n_ && in_k_ == n_) {
    running_ = false;
    ++frames;
    regs_.set_bits(kStatus, kStatusFrameDone);
    if (regs_.get(kCtrl) & kCtrlAutoRestart) start_pending_ = true;
  }
}

void StereoRectCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".frames", &frames, "frames", "rectified frames");
  reg.counter(p + ".pixels_in", &pixels_in, "pixels", "raw pixels accepted");
  reg.counter(p + ".pixels_out", &pixels_out, "pixels", "rectified pixels produced");
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles inside frames");
  reg.counter(p + ".in_wait_cycles", &in_wait_cycles, "cycles",
              "output waited for raw pixels not yet received");
  reg.counter(p + ".out_stall_cycles", &out_stall_cycles, "cycles", "output stream full");
  reg.counter(p + ".buffer_full_cycles", &buffer_full_cycles, "cycles",
              "raw input held back: line buffer full");
  reg.value(p + ".rows_needed", rows_needed_, "rows", "raw rows the calibration needs at once");
  reg.value(p + ".line_rows", cfg_.line_rows, "rows", "line buffer rows");
}

std::vector<StateProbe> StereoRectCore::probes() const {
  return {StateProbe{"", {"idle", "start", "rectification"},
                     [this] { return running_ ? 2u : start_pending_ ? 1u : 0u; },
                     [this] { return "{\"frame\":" + std::to_string(frames + 1) + "}"; }}};
}

}  // namespace zvp
