// One-scan CCA with complete labeling, 2D-table design: thesis sections 4.3.1-4.3.2,
// Figures 4.7 (system), 4.8 (Provisional Labeling), 4.9 (2D table, Update Row Controller,
// Translator LUT), 4.10 (Features extractor); timing discussed in section 4.4.2 / Table 4.2.
#include "ip/cca_2dtable/cca_2dtable_core.h"

#include <algorithm>
#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

namespace {
bool is_pow2(unsigned v) { return v != 0 && (v & (v - 1)) == 0; }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Configuration

void Cca2dConfig::validate() const {
  if (width < kMinWidth || width > kMaxDim)
    throw std::invalid_argument("cca_2dtable: width " + std::to_string(width) + ", accepted " +
                                std::to_string(kMinWidth) + ".." + std::to_string(kMaxDim) +
                                " (the line FIFO is width-2 deep)");
  if (height < 1 || height > kMaxDim)
    throw std::invalid_argument("cca_2dtable: height " + std::to_string(height) + ", accepted 1.." +
                                std::to_string(kMaxDim));
  if (!is_pow2(num_labels) || num_labels < 2 || num_labels > kMaxLabels)
    throw std::invalid_argument("cca_2dtable: num_labels (N_L) " + std::to_string(num_labels) +
                                ", accepted a power of two 2..256 (thesis: 32, 64, 128)");
}

void Cca2dConfig::validate_frame(const std::vector<uint8_t>& pixels, unsigned w, unsigned h) const {
  if (w > width || h > height)
    throw std::invalid_argument("cca_2dtable: frame " + std::to_string(w) + "x" +
                                std::to_string(h) + " larger than configured " +
                                std::to_string(width) + "x" + std::to_string(height));
  if (w != width || h != height)
    throw std::invalid_argument("cca_2dtable: frame " + std::to_string(w) + "x" +
                                std::to_string(h) + ", accepted exactly the configured " +
                                std::to_string(width) + "x" + std::to_string(height));
  if (pixels.size() != static_cast<size_t>(w) * h)
    throw std::invalid_argument("cca_2dtable: frame holds " + std::to_string(pixels.size()) +
                                " pixels, " + std::to_string(w) + "x" + std::to_string(h) +
                                " needs " + std::to_string(static_cast<size_t>(w) * h));
  for (size_t i = 0; i < pixels.size(); ++i) {
    if (pixels[i] > 1)
      throw std::invalid_argument("cca_2dtable: non-binary pixel value " +
                                  std::to_string(pixels[i]) + " at (row " + std::to_string(i / w) +
                                  ", col " + std::to_string(i % w) + "), accepted 0 or 1");
  }
}

// ---------------------------------------------------------------------------------------------
// Provisional Labeling (Figure 4.8)

CcaProvisionalLabeling::CcaProvisionalLabeling(const Cca2dConfig& cfg)
    : width_(cfg.width),
      num_labels_(cfg.num_labels),
      total_(static_cast<uint64_t>(cfg.width) * cfg.height),
      fifo_(cfg.width - 2, 0) {
  decided_ = total_;  // no frame in progress until start_frame()
  accepted_ = total_;
}

void CcaProvisionalLabeling::start_frame() {
  std::fill(fifo_.begin(), fifo_.end(), 0);
  head_ = 0;
  r_left_ = r_up_ = 0;
  next_label_ = 0;
  s1_valid_ = false;
  accepted_ = decided_ = 0;
  row_ = col_ = 0;
  stall_cycles = starve_cycles = fg_pixels = collisions = overflows = 0;
  frame_errors = bad_pixels = 0;
}

CcaLabelSignals CcaProvisionalLabeling::tick(AxisFifo& s_axis, AxisFifo& m_axis) {
  CcaLabelSignals out;
  if (s1_valid_) {
    // Window, as the registers hold it at this edge. Column guards stand for the valid bits
    // that an RTL window carries at the row borders.
    const uint16_t left = col_ > 0 ? r_left_ : 0;
    const uint16_t up = r_up_;
    const uint16_t up_right = col_ + 1 < width_ ? fifo_[head_] : 0;
    const bool fg = s1_pixel_ != 0;
    uint16_t label = 0;
    bool overflow = false;
    if (fg) {
      out.valid = true;
      // Decision Logic. When the up pixel is foreground it is already joined to the left pixel
      // (it is the left pixel's up-right neighbour) and to the up-right pixel (same row), so it
      // stands for the whole upper pair; otherwise the up-right pixel does. The neighbourhood
      // then never shows more than two labels: the left one and the upper one.
      const uint16_t upper = (up & kFg) ? up : up_right;
      if ((left & kFg) || (upper & kFg)) {
        const uint8_t a = static_cast<uint8_t>((left & kFg) ? left : upper);
        const uint8_t b = static_cast<uint8_t>((upper & kFg) ? upper : left);
        out.label_a = a;
        out.label_b = b;
        label = std::min(a, b);
      } else if (next_label_ < num_labels_) {
        out.new_label = true;  // new labels in ascending order
        label = static_cast<uint16_t>(next_label_);
        out.label_a = out.label_b = static_cast<uint8_t>(label);
      } else {
        // All N_L labels taken: the counter saturates and the pixel joins the last label
        // (defined overflow, see README).
        overflow = true;
        label = static_cast<uint16_t>(num_labels_ - 1);
        out.label_a = out.label_b = static_cast<uint8_t>(label);
      }
    }
    AxisBeat b;
    b.data[0] = (fg ? label : 0u) | (static_cast<uint64_t>(s1_pixel_) << 8);
    b.keep = 0x3;
    b.last = decided_ + 1 == total_;
    b.user = decided_ == 0 ? 1u : 0u;
    if (m_axis.try_push(b)) {
      out.strobe = true;
      out.last = b.last;
      out.row = static_cast<uint16_t>(row_);
      out.col = static_cast<uint16_t>(col_);
      if (fg) {
        ++fg_pixels;
        if (out.label_a != out.label_b) ++collisions;
        if (overflow) ++overflows;
        if (out.new_label) ++next_label_;
      }
      // Shift the window: R_left -> FIFO -> R_up.
      r_up_ = fifo_[head_];
      fifo_[head_] = r_left_;
      head_ = head_ + 1 == fifo_.size() ? 0 : head_ + 1;
      r_left_ = fg ? static_cast<uint16_t>(kFg | label) : 0;
      s1_valid_ = false;
      ++decided_;
      if (++col_ == width_) {
        col_ = 0;
        ++row_;
      }
    } else {
      ++stall_cycles;
    }
  }
  // Input register: refilled in the same edge it is emptied, so one pixel per cycle.
  if (!s1_valid_ && accepted_ < total_) {
    AxisBeat in;
    if (s_axis.try_pop(in)) {
      s1_pixel_ = static_cast<uint8_t>(in.data[0] & 0xFF);
      if (s1_pixel_ > 1) ++bad_pixels;  // any non-zero value counts as foreground
      const bool expect_last = accepted_ + 1 == total_;
      if (in.last != expect_last) ++frame_errors;
      s1_valid_ = true;
      ++accepted_;
    } else {
      ++starve_cycles;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// 2D table (Figure 4.9)

Cca2dTable::Cca2dTable(unsigned num_labels, Cca2dConfig::Update update, bool registered_update_row)
    : n_(num_labels),
      words_((num_labels + 63) / 64),
      t_(static_cast<size_t>(num_labels) * ((num_labels + 63) / 64), 0),
      mode_(update),
      registered_(registered_update_row),
      upd_((num_labels + 63) / 64, 0),
      done_((num_labels + 63) / 64, 0),
      lut_(num_labels, 0) {}

void Cca2dTable::clear() {
  std::fill(t_.begin(), t_.end(), 0);
  row_ = 0;
  objects_ = 0;
}

void Cca2dTable::write(const CcaLabelSignals& s) {
  if (!s.valid) return;
  const unsigned a = s.label_a, b = s.label_b;
  // Label_A = Label_B sets (A, A); a collision sets (A, B) and (B, A).
  t_[a * words_ + b / 64] |= 1ull << (b % 64);
  t_[b * words_ + a / 64] |= 1ull << (a % 64);
}

bool Cca2dTable::update_step() {
  return mode_ == Cca2dConfig::Update::LeadingOne ? update_step_leading_one()
                                                  : update_step_whole_row();
}

bool Cca2dTable::update_step_leading_one() {
  uint64_t* ri = &t_[row_ * words_];
  // Leading-one of row i among the columns not transferred yet (done_ marks them).
  for (unsigned w = 0; w < words_; ++w) {
    const uint64_t pending = ri[w] & ~done_[w];
    if (!pending) continue;
    const unsigned j = w * 64 + static_cast<unsigned>(__builtin_ctzll(pending));
    // T[i][j] = 1 transfers row j into row i (bits only ever get set). The columns it adds
    // are pending from the next edge on; j itself is done.
    const uint64_t* rj = &t_[j * words_];
    for (unsigned k = 0; k < words_; ++k) ri[k] |= rj[k];
    done_[w] |= 1ull << (j % 64);
    return false;
  }
  // No set column left to transfer: row i equals its Updating Row, the controller moves on.
  std::fill(done_.begin(), done_.end(), 0);
  return ++row_ == n_;
}

bool Cca2dTable::update_step_whole_row() {
  uint64_t* ri = &t_[row_ * words_];
  if (!upd_valid_) {
    // AND-OR logic: Updating Row = OR over j of (T[i][j] AND row j), from the flip-flops as
    // they are at this edge (rows above i already hold their closed sets).
    std::fill(upd_.begin(), upd_.end(), 0);
    for (unsigned w = 0; w < words_; ++w) {
      uint64_t bits = ri[w];
      while (bits) {
        const unsigned j = w * 64 + static_cast<unsigned>(__builtin_ctzll(bits));
        bits &= bits - 1;
        const uint64_t* rj = &t_[j * words_];
        for (unsigned k = 0; k < words_; ++k) upd_[k] |= rj[k];
      }
    }
    if (registered_) {
      upd_valid_ = true;  // compared at the next edge
      return false;
    }
  }
  upd_valid_ = false;
  bool same = true;
  for (unsigned w = 0; w < words_; ++w) same = same && upd_[w] == ri[w];
  if (!same) {
    std::copy(upd_.begin(), upd_.end(), ri);  // row i <= Updating Row, evaluate it again
    return false;
  }
  return ++row_ == n_;  // row i completely updated: the controller moves to the next row
}

unsigned Cca2dTable::leading_one(unsigned row) const {
  const uint64_t* r = &t_[row * words_];
  for (unsigned w = 0; w < words_; ++w)
    if (r[w]) return w * 64 + static_cast<unsigned>(__builtin_ctzll(r[w]));
  return 0;
}

bool Cca2dTable::lut_write_step() {
  const unsigned lead = leading_one(row_);
  lut_[row_] = static_cast<uint8_t>(lead);
  if (lead == row_ && bit(row_, row_)) ++objects_;
  return ++row_ == n_;
}

// ---------------------------------------------------------------------------------------------
// Features extractor (Figure 4.10)

void CcaFeatures::pixel(const CcaLabelSignals& s) {
  if (!s.valid) return;
  CcaBox& b = banks_[std::min(s.label_a, s.label_b)];
  if (s.new_label) {
    b.min_row = b.max_row = s.row;
    b.min_col = b.max_col = s.col;
    return;
  }
  // Read (SPO), compare with the current Row/Column, write back where it extends the box.
  b.min_row = std::min(b.min_row, s.row);
  b.max_row = std::max(b.max_row, s.row);
  b.min_col = std::min(b.min_col, s.col);
  b.max_col = std::max(b.max_col, s.col);
}

bool CcaFeatures::scan_step(const Cca2dTable& table, unsigned used) {
  if (scan_ >= used) return true;
  const unsigned req = scan_;                                      // Label Request
  const unsigned tl = table.translate(static_cast<uint8_t>(req));  // True Label
  if (tl != req) {
    // Two parallel reads (SPO at the request, DPO at the true label), compare, write the
    // true label's entry.
    const CcaBox src = banks_[req];
    CcaBox& dst = banks_[tl];
    dst.min_row = std::min(dst.min_row, src.min_row);
    dst.max_row = std::max(dst.max_row, src.max_row);
    dst.min_col = std::min(dst.min_col, src.min_col);
    dst.max_col = std::max(dst.max_col, src.max_col);
  }
  return ++scan_ >= used;
}

// ---------------------------------------------------------------------------------------------
// Slice (Figure 4.7)

bool CcaSlice::tick(AxisFifo& in, AxisFifo& out, const Cca2dTable& table, bool lut_valid) {
  if (!lut_valid) {
    // TREADY stays low until a Translator LUT has been completed.
    if (in.can_pop()) ++wait_cycles;
    return false;
  }
  AxisBeat b;
  if (!in.can_pop()) {
    if (pos_ != 0) in.try_pop(b);  // inside a frame: the stream counts the starve cycle
    return false;
  }
  b = in.front();
  const uint64_t px = (b.data[0] >> 8) & 0xFF;
  const uint8_t label = static_cast<uint8_t>(b.data[0] & 0xFF);
  AxisBeat o = b;
  o.data[0] = (px ? table.translate(label) : 0u) | (px << 8);
  if (!out.try_push(o)) {
    ++stall_cycles;
    return false;
  }
  in.try_pop(b);
  ++beats;
  if (++pos_ == frame_pixels_ || b.last) {
    pos_ = 0;
    ++frames;
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Control unit and registers

Cca2dTableCore::Cca2dTableCore(const Cca2dConfig& cfg, AxisFifo& s_axis, AxisFifo& m_axis,
                               AxisFifo& s_axis_slice, AxisFifo& m_axis_slice)
    : cfg_((cfg.validate(), cfg)),
      s_axis_(s_axis),
      m_axis_(m_axis),
      s_axis_slice_(s_axis_slice),
      m_axis_slice_(m_axis_slice),
      regs_("cca_2dtable"),
      pl_(cfg_),
      table_(cfg_.num_labels, cfg_.update, cfg_.registered_update_row),
      feat_(cfg_.num_labels),
      slice_(static_cast<uint64_t>(cfg_.width) * cfg_.height) {
  using namespace cca2d;
  auto ro = [](const char* name, uint32_t reset = 0) {
    RegDef d;
    d.name = name;
    d.reset = reset;
    d.rw_mask = 0;
    return d;
  };
  RegDef ctrl;
  ctrl.name = "CTRL";
  ctrl.rw_mask = kCtrlIrqEn;  // START is not stored: it reads back 0
  ctrl.on_write = [this](uint32_t stored, uint32_t written) {
    irq_en_ = (stored & kCtrlIrqEn) != 0;
    if ((written & kCtrlStart) && phase_ == Phase::Idle) start_req_ = true;
  };
  regs_.add(kCtrl, ctrl);
  RegDef status;
  status.name = "STATUS";
  status.rw_mask = kStatusEventMask;
  status.w1c_mask = kStatusEventMask;
  status.on_write = [this](uint32_t stored, uint32_t) {
    completion_ = (stored & kStatusCompletion) != 0;
  };
  status.on_read = [this](uint32_t stored) {
    uint32_t v = stored & kStatusEventMask;
    if (phase_ != Phase::Idle || start_req_) v |= kStatusBusy;
    if (lut_valid_) v |= kStatusLutValid;
    if (feat_valid_) v |= kStatusFeatValid;
    if (slice_.in_frame()) v |= kStatusSliceBusy;
    return v;
  };
  regs_.add(kStatus, status);
  regs_.add(kWidth, ro("WIDTH", cfg_.width));
  regs_.add(kHeight, ro("HEIGHT", cfg_.height));
  regs_.add(kNumLabelsMax, ro("NUM_LABELS_MAX", cfg_.num_labels));
  regs_.add(kNumLabels, ro("NUM_LABELS"));
  regs_.add(kNumObjects, ro("NUM_OBJECTS"));
  regs_.add(kUpdateCycles, ro("UPDATE_CYCLES"));
  regs_.add(kLutCycles, ro("LUT_CYCLES"));
  regs_.add(kFrameCycles, ro("FRAME_CYCLES"));
  regs_.add(kOverflows, ro("OVERFLOWS"));
  regs_.add(kCollisions, ro("COLLISIONS"));
  regs_.add(kLabelCycles, ro("LABEL_CYCLES"));
  RegDef sel;
  sel.name = "FEAT_SEL";
  sel.rw_mask = cfg_.num_labels - 1;
  regs_.add(kFeatSel, sel);
  RegDef fmin = ro("FEAT_MIN");
  fmin.on_read = [this](uint32_t) {
    const CcaBox& b = feat_.box(regs_.get(cca2d::kFeatSel));
    return static_cast<uint32_t>(b.min_col) | (static_cast<uint32_t>(b.min_row) << 16);
  };
  regs_.add(kFeatMin, fmin);
  RegDef fmax = ro("FEAT_MAX");
  fmax.on_read = [this](uint32_t) {
    const CcaBox& b = feat_.box(regs_.get(cca2d::kFeatSel));
    return static_cast<uint32_t>(b.max_col) | (static_cast<uint32_t>(b.max_row) << 16);
  };
  regs_.add(kFeatMax, fmax);
  RegDef ftrue = ro("FEAT_TRUE");
  ftrue.on_read = [this](uint32_t) {
    return static_cast<uint32_t>(
        table_.translate(static_cast<uint8_t>(regs_.get(cca2d::kFeatSel))));
  };
  regs_.add(kFeatTrue, ftrue);
}

bool Cca2dTableCore::irq() const { return irq_en_ && completion_; }

bool Cca2dTableCore::idle() const { return phase_ == Phase::Idle && !start_req_; }

void Cca2dTableCore::raise(uint32_t status_bits) {
  regs_.set_bits(cca2d::kStatus, status_bits);
  if (status_bits & cca2d::kStatusCompletion) completion_ = true;
}

void Cca2dTableCore::start_frame() {
  pl_.start_frame();
  table_.clear();  // synchronous clear of the N_L x N_L flip-flops
  sig_ = CcaLabelSignals{};
  feat_valid_ = false;
  labels_used = objects = label_cycles = update_cycles = lut_wait_cycles = lut_cycles = 0;
  scan_cycles = total_cycles = stall_cycles = starve_cycles = collisions = overflows = 0;
  phase_ = Phase::Labeling;
}

void Cca2dTableCore::end_labeling() {
  labels_used = pl_.labels_used();
  stall_cycles = pl_.stall_cycles;
  starve_cycles = pl_.starve_cycles;
  collisions = pl_.collisions;
  overflows = pl_.overflows;
  frame_errors += pl_.frame_errors;
  bad_pixels += pl_.bad_pixels;
  uint32_t ev = 0;
  if (overflows) {
    ev |= cca2d::kStatusOverflow;
    ++overflow_frames;
  }
  if (pl_.frame_errors) ev |= cca2d::kStatusFrameErr;
  if (pl_.bad_pixels) ev |= cca2d::kStatusBadPixel;
  if (ev) raise(ev);
  table_.start_update();
  phase_ = Phase::Update;
}

void Cca2dTableCore::finish_frame() {
  feat_valid_ = true;
  phase_ = Phase::Idle;
  ++frames;
  using namespace cca2d;
  regs_.set(kNumLabels, static_cast<uint32_t>(labels_used));
  regs_.set(kNumObjects, static_cast<uint32_t>(objects));
  regs_.set(kUpdateCycles, static_cast<uint32_t>(update_cycles));
  regs_.set(kLutCycles, static_cast<uint32_t>(lut_cycles));
  regs_.set(kFrameCycles, static_cast<uint32_t>(total_cycles));
  regs_.set(kOverflows, static_cast<uint32_t>(overflows));
  regs_.set(kCollisions, static_cast<uint32_t>(collisions));
  regs_.set(kLabelCycles, static_cast<uint32_t>(label_cycles));
}

void Cca2dTableCore::tick(uint64_t /*cycle*/) {
  // The Slice sees the LUT state of the previous edge: the last synchronous LUT write lands at
  // the Completion edge and is readable from the next one.
  const bool lut_ok = lut_valid_;
  if (phase_ == Phase::Idle && start_req_) {
    start_req_ = false;
    start_frame();
  }
  if (phase_ != Phase::Idle) {
    ++total_cycles;
    ++busy_cycles;
  }
  switch (phase_) {
    case Phase::Idle:
      break;
    case Phase::Labeling: {
      ++label_cycles;
      // Writing Controller and Features extractor take the signals registered at the
      // previous edge, so a pixel reaches them two edges after it entered the core.
      const bool last = sig_.strobe && sig_.last;
      if (sig_.strobe) {
        table_.write(sig_);
        feat_.pixel(sig_);
      }
      const uint64_t waits = pl_.stall_cycles + pl_.starve_cycles;
      sig_ = pl_.tick(s_axis_, m_axis_);
      if (pl_.stall_cycles + pl_.starve_cycles == waits) ++work_cycles;
      if (last) end_labeling();
      break;
    }
    case Phase::Update:
      ++update_cycles;
      ++work_cycles;
      if (table_.update_step()) {
        table_.start_lut_write();
        phase_ = Phase::LutWrite;
      }
      break;
    case Phase::LutWrite:
      // The LUT still serves the Slice on the previous frame: overwrite it only between frames.
      if (slice_.in_frame()) {
        ++lut_wait_cycles;
        break;
      }
      lut_valid_ = false;
      ++lut_cycles;
      ++work_cycles;
      if (table_.lut_write_step()) {
        lut_valid_ = true;
        objects = table_.objects();
        raise(cca2d::kStatusCompletion);  // Completion
        if (labels_used == 0) {
          finish_frame();
        } else {
          feat_.start_scan();
          phase_ = Phase::Scan;
        }
      }
      break;
    case Phase::Scan:
      ++scan_cycles;
      ++work_cycles;
      if (feat_.scan_step(table_, static_cast<unsigned>(labels_used))) finish_frame();
      break;
  }
  // One LUT translates one frame: once the Slice has passed the last beat of a frame, it waits
  // for the next Completion (a frame of the Slice pass never meets the previous frame's LUT).
  if (slice_.tick(s_axis_slice_, m_axis_slice_, table_, lut_ok && lut_valid_)) lut_valid_ = false;
}

void Cca2dTableCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".frames", &frames, "frames", "frames labeled and resolved");
  reg.counter(p + ".labels_used", &labels_used, "labels",
              "provisional labels assigned in the last frame");
  reg.counter(p + ".objects", &objects, "objects", "connected components in the last frame");
  reg.counter(p + ".label_cycles", &label_cycles, "cycles",
              "labeling pass of the last frame, START to the last 2D-table write");
  reg.counter(p + ".update_cycles", &update_cycles, "cycles",
              "2D-table update (Update Row Controller) of the last frame");
  reg.counter(p + ".lut_wait_cycles", &lut_wait_cycles, "cycles",
              "Translator LUT write held while the Slice finished the previous frame");
  reg.counter(p + ".lut_cycles", &lut_cycles, "cycles", "Translator LUT write of the last frame");
  reg.counter(p + ".scan_cycles", &scan_cycles, "cycles",
              "Scanning Labels (bounding-box correction) of the last frame");
  reg.counter(p + ".total_cycles", &total_cycles, "cycles", "START to DONE of the last frame");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles",
              "last frame: a pixel waited because m_axis was full");
  reg.counter(p + ".starve_cycles", &starve_cycles, "cycles",
              "last frame: a pixel was wanted and s_axis was empty");
  reg.counter(p + ".collisions", &collisions, "pixels",
              "last frame: pixels with Label_A != Label_B");
  reg.counter(p + ".overflows", &overflows, "pixels",
              "last frame: new labels refused because all N_L were in use");
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "all frames: cycles not idle");
  reg.counter(p + ".work_cycles", &work_cycles, "cycles",
              "all frames: busy cycles neither stalled, starved nor waiting for the Slice");
  reg.counter(p + ".overflow_frames", &overflow_frames, "frames", "frames with label overflow");
  reg.counter(p + ".frame_errors", &frame_errors, "beats", "TLAST on the wrong pixel");
  reg.counter(p + ".bad_pixels", &bad_pixels, "pixels", "input values other than 0 and 1");
  reg.counter(p + ".slice.beats", &slice_.beats, "beats", "pixels translated by the Slice");
  reg.counter(p + ".slice.frames", &slice_.frames, "frames", "frames through the Slice");
  reg.counter(p + ".slice.stall_cycles", &slice_.stall_cycles, "cycles",
              "Slice held a beat because m_axis_slice was full");
  reg.counter(p + ".slice.wait_cycles", &slice_.wait_cycles, "cycles",
              "Slice held a beat because no Translator LUT was complete");
}

// ---------------------------------------------------------------------------------------------
// Worst-case pattern of section 4.4.2

std::vector<uint8_t> make_collision_chain_frame(unsigned width, unsigned height, unsigned labels) {
  if (labels < 1)
    throw std::invalid_argument("make_collision_chain_frame: labels 0, accepted >= 1");
  if (width < 2 * labels - 1 || height < labels)
    throw std::invalid_argument("make_collision_chain_frame: " + std::to_string(labels) +
                                " labels need a frame of at least " +
                                std::to_string(2 * labels - 1) + "x" + std::to_string(labels) +
                                ", got " + std::to_string(width) + "x" + std::to_string(height));
  std::vector<uint8_t> f(static_cast<size_t>(width) * height, 0);
  auto set = [&](unsigned r, unsigned c) { f[static_cast<size_t>(r) * width + c] = 1; };
  const unsigned L = labels;
  // Bar k at column 2k: rows 0..L-1 for k = 0, rows 0..L-k for k >= 1.
  for (unsigned k = 0; k < L; ++k) {
    const unsigned bottom = k == 0 ? L - 1 : L - k;
    for (unsigned r = 0; r <= bottom; ++r) set(r, 2 * k);
  }
  // Connector between bars k and k+1 at row L-1-k, column 2k+1: its left neighbour is bar k
  // (label k), its up-right neighbour bar k+1 (label k+1), and bar k+1 ends on that row.
  for (unsigned k = 0; k + 1 < L; ++k) set(L - 1 - k, 2 * k + 1);
  return f;
}

std::vector<StateProbe> Cca2dTableCore::probes() const {
  // The values of Phase: Idle, Labeling, Update, LutWrite, Scan.
  return {StateProbe{"", {"idle", "labeling", "update", "lut write", "scan"},
                     [this] { return static_cast<unsigned>(phase_); }, nullptr}};
}

}  // namespace zvp
