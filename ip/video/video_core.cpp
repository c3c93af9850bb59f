// Camera source, video timing + AXI4-Stream-to-video-out, AXI IIC register stub (thesis
// Chapter 3 camera/display path; PG090 for the IIC register map, VGA 640x480 timing).
#include "ip/video/video_core.h"

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

namespace {
[[noreturn]] void bad(const char* who, const std::string& key, unsigned v, const std::string& acc) {
  throw std::invalid_argument(std::string(who) + ": " + key + " = " + std::to_string(v) +
                              ", accepted " + acc);
}
}  // namespace

void CameraConfig::validate() const {
  if (width < 2 || width > 4096 || (width & 1)) bad("camera", "width", width, "2..4096, even");
  if (height < 1 || height > 4096) bad("camera", "height", height, "1..4096");
  if (h_blank > 65536) bad("camera", "h_blank", h_blank, "0..65536");
  if (v_blank > 4096) bad("camera", "v_blank", v_blank, "0..4096");
  if (pattern > 1) bad("camera", "pattern", pattern, "0 (ramp) or 1 (bars)");
}

CameraCore::CameraCore(const CameraConfig& cfg, AxisFifo* m_axis, std::vector<uint8_t> luma)
    : cfg_(cfg), out_(m_axis), luma_(std::move(luma)) {
  cfg_.validate();
  if (!out_ || out_->width_bytes() != 2)
    throw std::invalid_argument("camera: m_axis must be a 2-byte (16-bit) stream");
  if (!luma_.empty() && luma_.size() != size_t(cfg_.width) * cfg_.height)
    throw std::invalid_argument(
        "camera: image of " + std::to_string(luma_.size()) +
        " pixels, accepted width*height = " + std::to_string(cfg_.width * cfg_.height));
}

uint16_t CameraCore::pixel(unsigned f, unsigned x, unsigned y) const {
  uint8_t yv, c;
  if (!luma_.empty()) {
    yv = luma_[size_t(y) * cfg_.width + x];
    c = 128;
  } else if (cfg_.pattern == 0) {
    yv = static_cast<uint8_t>(x + 2 * y + 3 * f);
    c = static_cast<uint8_t>((x & 1) ? 255 - y : y + f);
  } else {
    yv = static_cast<uint8_t>((x * 8 / cfg_.width) * 32 + (f & 31));
    c = static_cast<uint8_t>((x & 1) ? 64 : 192);
  }
  return static_cast<uint16_t>(yv | (c << 8));
}

void CameraCore::tick(uint64_t cycle) {
  if (cfg_.frames && frames_sent >= cfg_.frames) return;
  ++timing_clocks;
  const unsigned line_clocks = cfg_.width + cfg_.h_blank;
  if (y_ < cfg_.height && x_ < cfg_.width) {
    if (x_ == 0 && y_ == 0) {
      sof_cycles.push_back(cycle);
      damaged_ = false;
    }
    AxisBeat b;
    b.data[0] = pixel(frame_, x_, y_);
    b.keep = 0x3;
    b.user = (x_ == 0 && y_ == 0) ? 1u : 0u;
    b.last = x_ + 1 == cfg_.width;
    // No back-pressure on a camera: a full stream loses the pixel.
    if (out_->can_push()) {
      out_->try_push(b);
      ++pixels_sent;
    } else {
      ++pixels_lost;
      damaged_ = true;
    }
  }
  if (++x_ == line_clocks) {
    x_ = 0;
    if (++y_ == cfg_.height + cfg_.v_blank) {
      y_ = 0;
      ++frames_sent;
      frames_damaged += damaged_;
      ++frame_;
    }
  }
}

void CameraCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".frames_sent", &frames_sent, "frames",
              "frames the camera sent (incl. blanking)");
  reg.counter(p + ".pixels_sent", &pixels_sent, "pixels", "pixels taken by the stream");
  reg.counter(p + ".pixels_lost", &pixels_lost, "pixels", "pixels lost to a full stream");
  reg.counter(p + ".frames_damaged", &frames_damaged, "frames", "frames with a lost pixel");
  reg.counter(p + ".timing_clocks", &timing_clocks, "cycles", "pixel clocks spent in frames (active and blanking)");
}

void VideoOutConfig::validate() const {
  if (h_active < 1 || h_active > 4096) bad("video_out", "h_active", h_active, "1..4096");
  if (v_active < 1 || v_active > 4096) bad("video_out", "v_active", v_active, "1..4096");
  if (h_sync < 1) bad("video_out", "h_sync", h_sync, ">= 1");
  if (v_sync < 1) bad("video_out", "v_sync", v_sync, ">= 1");
}

VideoOutCore::VideoOutCore(const VideoOutConfig& cfg, AxisFifo* s_axis) : cfg_(cfg), in_(s_axis) {
  cfg_.validate();
  if (!in_) throw std::invalid_argument("video_out: s_axis is null");
  if (cfg_.keep_last_frame) cur_.assign(size_t(cfg_.h_active) * cfg_.v_active, 0);
}

void VideoOutCore::tick(uint64_t cycle) {
  const bool active = h_ < cfg_.h_active && v_ < cfg_.v_active;
  de_ = active;
  hsync_ = h_ >= cfg_.h_active + cfg_.h_fp && h_ < cfg_.h_active + cfg_.h_fp + cfg_.h_sync;
  vsync_ = v_ >= cfg_.v_active + cfg_.v_fp && v_ < cfg_.v_active + cfg_.v_fp + cfg_.v_sync;
  if (h_ == 0 && v_ == 0) {
    // Frame start of the timing: lock if the stream offers a start of frame now.
    frame_ok_ = false;
    if (!locked_ && in_->can_pop() && (in_->front().user & 1)) locked_ = true;
    frame_ok_ = locked_;
  }
  if (!locked_) {
    // Unlocked: throw away beats until a start of frame waits at the head.
    if (in_->can_pop() && !(in_->front().user & 1)) {
      AxisBeat b;
      in_->try_pop(b);
      ++discarded_beats;
    }
  } else if (active) {
    AxisBeat b;
    if (in_->can_pop() && !((in_->front().user & 1) && (h_ | v_))) {
      in_->try_pop(b);
      if (!cur_.empty()) cur_[size_t(v_) * cfg_.h_active + h_] = static_cast<uint8_t>(b.data[0]);
      if (b.last != (h_ + 1 == cfg_.h_active)) ++eol_errors;
    } else {
      // No pixel when the timing needs one (or a start of frame came early, which stays for
      // the next lock): the pixel is late and the bridge resynchronises at the next frame.
      if (!in_->can_pop()) in_->try_pop(b);  // counts the starve cycle
      ++underflow_pixels;
      line_late_ = true;
      locked_ = false;
      frame_ok_ = false;
    }
  }
  if (active && h_ + 1 == cfg_.h_active) {
    ++lines_shown;
    if (line_late_) ++late_lines;
    line_late_ = false;
  }
  if (active && h_ + 1 == cfg_.h_active && v_ + 1 == cfg_.v_active) {
    ++frames_timed;
    if (frame_ok_) {
      ++frames_shown;
      frame_done_cycles.push_back(cycle);
      if (!cur_.empty()) last_ = cur_;
    } else {
      ++frames_bad;
    }
  }
  if (++h_ == cfg_.h_total()) {
    h_ = 0;
    if (++v_ == cfg_.v_total()) v_ = 0;
  }
}

void VideoOutCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".frames_timed", &frames_timed, "frames", "frames of display timing");
  reg.counter(p + ".frames_shown", &frames_shown, "frames", "frames shown complete and on time");
  reg.counter(p + ".frames_bad", &frames_bad, "frames", "frames not locked or with an underflow");
  reg.counter(p + ".lines_shown", &lines_shown, "lines", "active lines of display timing");
  reg.counter(p + ".late_lines", &late_lines, "lines", "lines with a pixel missing when needed");
  reg.counter(p + ".underflow_pixels", &underflow_pixels, "pixels", "pixels shown without data");
  reg.counter(p + ".discarded_beats", &discarded_beats, "beats", "beats dropped while unlocked");
  reg.counter(p + ".eol_errors", &eol_errors, "beats", "TLAST not at the end of a line");
}

AxiIicStub::AxiIicStub() {
  using namespace axi_iic;
  regs_.add(kGie, RegDef{"GIE", 0, 0x80000000u, 0, nullptr, nullptr});
  regs_.add(kIsr, RegDef{"ISR", kIsrResetValue, 0, 0xFF, nullptr, nullptr});
  regs_.add(kIer, RegDef{"IER", 0, 0xFF, 0, nullptr, nullptr});
  RegDef softr{"SOFTR", 0, 0, 0, nullptr, nullptr};
  softr.on_write = [this](uint32_t, uint32_t w) {
    if ((w & 0xF) == kSoftrKey) regs_.reset();
  };
  regs_.add(kSoftr, softr);
  regs_.add(kCr, RegDef{"CR", 0, 0x7F, 0, nullptr, nullptr});
  regs_.add(kSr, RegDef{"SR", kSrResetValue, 0, 0, nullptr, nullptr});
  regs_.add(kTxFifo, RegDef{"TX_FIFO", 0, 0x3FF, 0, nullptr, nullptr});
  regs_.add(kRxFifo, RegDef{"RX_FIFO", 0, 0, 0, nullptr, nullptr});
  regs_.add(kAdr, RegDef{"ADR", 0, 0xFE, 0, nullptr, nullptr});
  regs_.add(kTxFifoOcy, RegDef{"TX_FIFO_OCY", 0, 0, 0, nullptr, nullptr});
  regs_.add(kRxFifoOcy, RegDef{"RX_FIFO_OCY", 0, 0, 0, nullptr, nullptr});
  regs_.add(kTenAdr, RegDef{"TEN_ADR", 0, 0x7, 0, nullptr, nullptr});
  regs_.add(kRxFifoPirq, RegDef{"RX_FIFO_PIRQ", 0, 0xF, 0, nullptr, nullptr});
  regs_.add(kGpo, RegDef{"GPO", 0, 0x1, 0, nullptr, nullptr});
  for (uint32_t o : {kTsusta, kTsusto, kThdsta, kTsudat, kTbuf, kThigh, kTlow, kThddat})
    regs_.add(o, RegDef{"TIMING", 0, ~0u, 0, nullptr, nullptr});
}

}  // namespace zvp
