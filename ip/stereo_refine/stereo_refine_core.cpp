#include "ip/stereo_refine/stereo_refine_core.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "platform/sim/simd_clones.h"
#include "platform/sim/stats.h"

namespace zvp {

using namespace stereo_pp_regs;

namespace {
constexpr unsigned kLanes = 64;  // columns per pass of the median network

// Batcher's odd-even merge sort of 32 wires, reduced to the comparators wire 12 (the 13th
// smallest) depends on; 25 values and 7 wires at 255 give the median of the 25.
std::vector<uint8_t> median25_network() {
  std::vector<std::pair<unsigned, unsigned>> net;
  const unsigned n = 32;
  for (unsigned p = 1; p < n; p <<= 1)
    for (unsigned k = p; k >= 1; k >>= 1)
      for (unsigned j = k % p; j + k < n; j += 2 * k)
        for (unsigned i = 0; i < k && i + j + k < n; ++i)
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) net.emplace_back(i + j, i + j + k);
  bool need[32] = {};
  need[12] = true;
  std::vector<uint8_t> out;
  for (size_t q = net.size(); q-- > 0;) {
    const auto [a, b] = net[q];
    if (!need[a] && !need[b]) continue;
    need[a] = need[b] = true;
    out.insert(out.begin(), {static_cast<uint8_t>(a), static_cast<uint8_t>(b)});
  }
  return out;
}

// The comparators in order on kLanes columns at once: wire a takes the minimum, b the maximum.
ZVP_SIMD_CLONES void median25_lanes(uint8_t (*x)[kLanes], const uint8_t* net, size_t comparators) {
  for (size_t q = 0; q < comparators; ++q) {
    uint8_t* a = x[net[2 * q]];
    uint8_t* b = x[net[2 * q + 1]];
    for (unsigned c = 0; c < kLanes; ++c) {
      const uint8_t lo = std::min(a[c], b[c]), hi = std::max(a[c], b[c]);
      a[c] = lo;
      b[c] = hi;
    }
  }
}
}  // namespace

void StereoRefineConfig::validate() const {
  if (width < 5 || width > 8192)
    throw std::invalid_argument("width = " + std::to_string(width) + ", accepted 5..8192");
  if (height < 5 || height > 8192)
    throw std::invalid_argument("height = " + std::to_string(height) + ", accepted 5..8192");
  if (row_slots < 6 || row_slots > 64)
    throw std::invalid_argument("row_slots = " + std::to_string(row_slots) + ", accepted 6..64");
}

StereoRefineCore::StereoRefineCore(const StereoRefineConfig& cfg, AxisFifo& s_axis,
                                   AxisFifo& m_axis)
    : cfg_(cfg), in_(s_axis), out_(m_axis), regs_("stereo_refine") {
  cfg_.validate();
  if (cfg_.uniqueness == StereoUniqueness::kKeepBest && s_axis.width_bytes() < 4)
    throw std::invalid_argument("stereo_refine: keep_best reads the scored stream, '" +
                                s_axis.name() + "' is " + std::to_string(s_axis.width_bytes()) +
                                " byte(s) wide (4 needed)");
  rows_.assign(static_cast<size_t>(cfg_.row_slots) * cfg_.width, 0);
  hits_.assign(cfg_.width, 0);
  best_.assign(cfg_.width, ~0u);
  words_.assign(cfg_.width, 0);
  ready_at_.assign(cfg_.height, kNever);
  med_row_.assign(cfg_.width, 0);
  med_pad_.assign(5 * (cfg_.width + 4 + kLanes), 0);
  med_net_ = median25_network();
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
  regs_.add(kWidth, RegDef{"WIDTH", cfg_.width, 0, 0, nullptr, nullptr});
  regs_.add(kHeight, RegDef{"HEIGHT", cfg_.height, 0, 0, nullptr, nullptr});
}

// Uniqueness check (discard_all: candidate column c - d hit more than once, every such pixel is
// a hole; keep_best: every claimant but the one holding the candidate's minimum word is a hole)
// and filling, as stereo_uniqueness_check / stereo_uniqueness_keep_best + stereo_fill_holes.
void StereoRefineCore::check_and_fill(uint8_t* row) {
  const unsigned m = cfg_.width;
  const uint8_t inv = cfg_.invalid;
  const bool best = cfg_.uniqueness == StereoUniqueness::kKeepBest;
  for (unsigned c = 0; c < m; ++c) {
    if (row[c] == inv) continue;
    const int cand = static_cast<int>(c) - row[c];
    if (cand >= 0 && (best ? words_[c] > best_[cand] : hits_[cand] > 1)) row[c] = inv;
  }
  int prev = -1;
  unsigned c = 0;
  while (c < m) {
    if (row[c] != inv) {
      prev = row[c++];
      continue;
    }
    unsigned e = c;
    while (e < m && row[e] == inv) ++e;
    const int next = e < m ? row[e] : -1;
    const int v = std::max(prev, next);
    for (unsigned k = c; k < e; ++k) row[k] = static_cast<uint8_t>(v < 0 ? 0 : v);
    holes += e - c;
    c = e;
  }
}

uint8_t StereoRefineCore::median_at(unsigned r, unsigned c) {
  if (r != med_of_) median_row(r);
  return med_row_[c];
}

// The 5x5 medians of output row r: for each column, the 13th smallest of the 25 values
// (replicated borders), through the sorting network on lanes of kLanes columns.
void StereoRefineCore::median_row(unsigned r) {
  const unsigned m = cfg_.width, n = cfg_.height, stride = m + 4 + kLanes;
  for (int dy = -2; dy <= 2; ++dy) {
    const int rr = std::min(std::max(static_cast<int>(r) + dy, 0), static_cast<int>(n) - 1);
    const uint8_t* p = row_ptr(static_cast<unsigned>(rr));
    uint8_t* q = &med_pad_[static_cast<size_t>(dy + 2) * stride];
    q[0] = q[1] = p[0];
    std::memcpy(q + 2, p, m);
    q[m + 2] = q[m + 3] = p[m - 1];
  }
  uint8_t x[32][kLanes];
  for (unsigned i = 25; i < 32; ++i) std::memset(x[i], 255, kLanes);  // above every value
  for (unsigned c0 = 0; c0 < m; c0 += kLanes) {
    for (unsigned i = 0; i < 25; ++i)  // value (dy, dx) of column c: padded row dy, c + dx
      std::memcpy(x[i], &med_pad_[static_cast<size_t>(i / 5) * stride + c0 + i % 5], kLanes);
    median25_lanes(x, med_net_.data(), med_net_.size() / 2);
    std::memcpy(&med_row_[c0], x[12], std::min(kLanes, m - c0));
  }
  med_of_ = r;
}

void StereoRefineCore::tick(uint64_t cycle) {
  if (!running_) {
    if (!start_pending_) return;
    start_pending_ = false;
    running_ = true;
    in_row_ = in_col_ = out_row_ = out_col_ = 0;
    med_of_ = ~0u;
    std::fill(ready_at_.begin(), ready_at_.end(), kNever);
    std::fill(hits_.begin(), hits_.end(), 0);
    std::fill(best_.begin(), best_.end(), ~0u);
    fill_free_ = 0;
  }
  ++busy_cycles;
  const unsigned m = cfg_.width, n = cfg_.height;
  // Median output: row r needs filled rows up to min(r+2, n-1).
  if (out_row_ < n) {
    const unsigned need = std::min(out_row_ + 2, n - 1);
    if (ready_at_[need] <= cycle) {
      if (!out_.can_push()) {
        ++out_stall_cycles;
      } else {
        AxisBeat b;
        b.data[0] = median_at(out_row_, out_col_);
        b.keep = 1;
        b.user = out_row_ == 0 && out_col_ == 0;
        b.last = out_row_ + 1 == n && out_col_ + 1 == m;
        out_.try_push(b);
        ++pixels_out;
        if (++out_col_ == m) out_col_ = 0, ++out_row_;
      }
    }
  }
  // Input: a row enters slot in_row % row_slots once the median is done with the row held there
  // (the lowest row the median still reads is out_row - 2).
  if (in_row_ < n && in_.can_pop()) {
    const unsigned lowest = out_row_ >= 2 ? out_row_ - 2 : 0;
    if (in_row_ >= lowest + cfg_.row_slots) {
      ++slot_full_cycles;
    } else {
      AxisBeat b;
      in_.try_pop(b);
      uint8_t* row = &rows_[static_cast<size_t>(in_row_ % cfg_.row_slots) * m];
      const uint32_t word = static_cast<uint32_t>(b.data[0]);
      const uint8_t d = static_cast<uint8_t>(word);
      row[in_col_] = d;
      words_[in_col_] = word;
      if (d != cfg_.invalid) {
        const int cand = static_cast<int>(in_col_) - d;
        if (cand >= 0) {
          if (hits_[cand] < 2) ++hits_[cand];
          best_[cand] = std::min(best_[cand], word);
        }
      }
      ++pixels_in;
      if (++in_col_ == m) {
        // Row complete: the check+fill stage takes it when free, 2*m cycles per row.
        check_and_fill(row);
        const uint64_t begin = std::max(cycle + 1, fill_free_);
        fill_free_ = begin + 2ull * m;
        ready_at_[in_row_] = fill_free_;
        std::fill(hits_.begin(), hits_.end(), 0);
        std::fill(best_.begin(), best_.end(), ~0u);
        in_col_ = 0, ++in_row_;
      }
    }
  }
  if (out_row_ == n) {
    running_ = false;
    ++frames;
    regs_.set_bits(kStatus, kStatusFrameDone);
    if (regs_.get(kCtrl) & kCtrlAutoRestart) start_pending_ = true;
  }
}

void StereoRefineCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".frames", &frames, "frames", "refined maps");
  reg.counter(p + ".pixels_in", &pixels_in, "pixels", "disparities accepted");
  reg.counter(p + ".pixels_out", &pixels_out, "pixels", "refined disparities produced");
  reg.counter(p + ".holes", &holes, "pixels", "disparities discarded by the uniqueness check");
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles inside frames");
  reg.counter(p + ".out_stall_cycles", &out_stall_cycles, "cycles", "output stream full");
  reg.counter(p + ".slot_full_cycles", &slot_full_cycles, "cycles",
              "input held back: all row slots in use");
}

std::vector<StateProbe> StereoRefineCore::probes() const {
  return {StateProbe{"", {"idle", "start", "refinement"},
                     [this] { return running_ ? 2u : start_pending_ ? 1u : 0u; },
                     [this] { return "{\"frame\":" + std::to_string(frames + 1) + "}"; }}};
}

}  // namespace zvp
