// vdma_frames: the camera/display frame-buffer system of the thesis (the block design
// scenarios/designs/vdma_frames.ini): an AXI VDMA writes camera frames (S2MM) into three frame
// stores with a line stride, in circular mode (triple buffering); a second VDMA reads the stores
// (MM2S) to the video output. The camera and the display run in their own pixel clocks and meet
// the PL clock through AXI4-Stream clock converters. With [frames] source = ddr, the first
// VDMA's MM2S channel replays frames preloaded in DRAM instead of the camera. The PS runs the
// firmware of firmware/apps/vdma_frames. Reports per-frame latency, fps, frame drops and
// bandwidth per VDMA and per port, and verifies the frame stores and the displayed frame pixel
// for pixel. With cpu.mode = iss the firmware is the compiled Cortex-A9 program
// (firmware/apps/vdma_frames/vdma_frames_arm.cpp).
#include <algorithm>
#include <memory>
#include <sstream>
#include <vector>

#include "firmware/apps/vdma_frames/vdma_frames_abi.h"
#include "firmware/apps/vdma_frames/vdma_frames_app.h"
#include "ip/axi_timer/axi_timer.h"
#include "ip/axi_vdma/axi_vdma.h"
#include "ip/video/video.h"
#include "ip/video/video_image.h"
#include "platform/design/builder.h"
#include "platform/sc/run_report.h"
#include "platform/sc/scenario.h"
#include "scenarios/common/iss_program.h"

namespace {

using namespace zvp;

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

class VdmaFrames final : public Scenario {
 public:
  explicit VdmaFrames(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    p_.source_ddr = c.get_string("frames.source", "camera", {"camera", "ddr"},
                                 "S2MM input: the camera, or frames preloaded in DRAM") == "ddr";
    p_.display = c.get_bool("frames.display", true, "MM2S VDMA and video output present");
    p_.frames = static_cast<unsigned>(c.get_int("frames.count", 4, 1, 10000, "frames to capture"));
    p_.width = static_cast<unsigned>(c.get_int("frames.width", 640, 2, 4096, "pixels per line"));
    p_.height = static_cast<unsigned>(c.get_int("frames.height", 480, 4, 4096, "lines per frame"));
    p_.stride = static_cast<uint32_t>(c.get_int("frames.stride", 2048, 4, 65535,
                                                "bytes from one line to the next in a frame store"));
    p_.store_base = static_cast<uint64_t>(
        c.get_addr("frames.store_base", 0x10000000, 0x00080000, 0x3FFFFFFF, "first frame store"));
    p_.input_base = static_cast<uint64_t>(c.get_addr("frames.input_base", 0x18000000, 0x00080000, 0x3FFFFFFF,
                                                     "preloaded input frames (source = ddr)"));
    p_.vdma_in = c.get_string("frames.vdma_in", "vdma_in", {}, "the design's capture VDMA instance");
    p_.vdma_out = c.get_string("frames.vdma_out", "vdma_out", {}, "the design's display VDMA instance");
    p_.timer = c.get_string("frames.timer", "timer0", {}, "the design's AXI Timer instance");
    p_.iic = c.get_string("frames.iic", "iic0", {}, "the design's AXI IIC instance");
    cam_name_ = c.get_string("frames.camera", "camera", {}, "the design's camera instance");
    vout_name_ = c.get_string("frames.video_out", "video_out", {}, "the design's video output instance");
    const std::string image = c.get_input_file("camera.image", "",
                                               "camera content (grey image file; empty = synthetic pattern)");
    const double cam_mhz = c.get_double("camera.pclk_mhz", 12.0, 1, 200, "camera pixel clock (bd.clock.cam.mhz)");
    const double vid_mhz = c.get_double("video_out.pclk_mhz", 25.0, 1, 300, "display pixel clock (bd.clock.vid.mhz)");
    if (p_.width * 2 > p_.stride) c.fail("frames.stride", "must be >= 2 * frames.width (16-bit pixels)");
    p_.frame_bytes = uint64_t(p_.stride) * p_.height;
    const uint64_t stores_bytes = p_.stores * p_.frame_bytes;

    bd::SystemArgs a;
    a.default_design = bd::designs_dir() + "/vdma_frames" + (p_.source_ddr ? "_ddr" : "") +
                       (p_.display ? "" : "_nodisplay") + ".ini";
    if (!image.empty()) {
      try {
        a.args[cam_name_]["luma"] = load_luma(image, p_.width, p_.height);
      } catch (const std::exception& e) {
        c.fail("camera.image", std::string(e.what()) + "; accepted a PNG, PGM or PPM file");
      }
    }
    c.add_default("bd.clock.cam.mhz", num(cam_mhz), "camera.pclk_mhz");
    c.add_default("bd.clock.vid.mhz", num(vid_mhz), "video_out.pclk_mhz");
    c.add_default("camera.width", std::to_string(p_.width), "frames.width");
    c.add_default("camera.height", std::to_string(p_.height), "frames.height");
    c.add_default("video_out.h_active", std::to_string(p_.width), "frames.width");
    c.add_default("video_out.v_active", std::to_string(p_.height), "frames.height");
    sys_ = std::make_unique<bd::System>(c, a);

    vin_ = &sys_->ip<AxiVdma>(p_.vdma_in);
    if (p_.display) vout_ = &sys_->ip<AxiVdma>(p_.vdma_out), vo_ = &sys_->ip<VideoOut>(vout_name_);
    if (!p_.source_ddr) cam_ = &sys_->ip<Camera>(cam_name_);
    if (cam_ && (cam_->cfg.width != p_.width || cam_->cfg.height != p_.height))
      c.fail("camera.width", "must equal frames.width / frames.height");
    if (vo_ && (vo_->cfg.h_active != p_.width || vo_->cfg.v_active != p_.height))
      c.fail("video_out.h_active", "must equal frames.width / frames.height");
    const AxiVdmaConfig& dc = vin_->core.config();
    if (dc.mm2s_stream_bits != 16 || dc.s2mm_stream_bits != 16)
      c.fail("vdma.s2mm_stream_bits", "the video streams are 16-bit YCbCr 4:2:2");
    if (dc.num_fstores < p_.stores) c.fail("vdma.num_fstores", "triple buffering needs 3");
    std::vector<std::string> store_masters = {p_.vdma_in};
    if (p_.display) store_masters.push_back(p_.vdma_out);
    sys_->declare_dram_region("the frame stores", p_.store_base, stores_bytes, "frames.store_base", store_masters);
    if (p_.source_ddr)
      sys_->declare_dram_region("the input frames", p_.input_base, stores_bytes, "frames.input_base", {p_.vdma_in});
    const AxiTimerConfig& tc = sys_->ip<AxiTimer>(p_.timer).core.config();
    p_.timer_has_timer1 = tc.enable_timer1;
    const double pl_mhz = sys_->clock_mhz(sys_->clock_of(p_.timer));
    p_.timer_clock_hz = static_cast<uint32_t>(pl_mhz * 1e6 + 0.5);
    // The firmware times the captured frames with timer 0; a camera frame takes at least its
    // active pixels at the pixel clock.
    const double frame_s = double(p_.width) * p_.height / (cam_mhz * 1e6);
    if (!p_.source_ddr)
      sys_->declare_interval(p_.timer, (p_.frames - 1) * frame_s, "the capture of frames.count frames");
    // A bound on a correct run: each frame within four camera frame times (blanking, start).
    env.sim_time_bound_ms = (p_.frames + 2) * 4 * frame_s * 1e3;
    p_.expected = [this](unsigned f, unsigned x, unsigned y) { return expected(f, x, y); };
    p_.candidates = [this] { return cam_ ? static_cast<unsigned>(cam_->core.frames_sent + 1) : p_.stores; };

    sys_->register_stats(env.stats);
    env.ref_clock_mhz = sys_->clock_mhz(sys_->clock_of(p_.vdma_in));
    if (iss_.configure(c, ZVP_ARM_FIRMWARE_DIR, "vdma_frames", sys_->ps(), {"zvp_vdma_frames_params"})) {
      setup_iss(c);
      return;
    }
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      fw::preload_inputs(hal, p_);
      fw::VdmaFramesApp(hal, sys_->xparams(), p_, r_).run();
      checks(hal);
    });
  }

  // After the run (free in both modes): the last written store and the last displayed frame.
  void checks(Hal& hal) {
    fw::verify_last_store(hal, p_, r_);
    if (vo_ && vo_->core.frames_shown > 0) check_display();
  }

  // cpu.mode = iss: VdmaFramesApp compiled for the Cortex-A9 (vdma_frames_arm.cpp).
  void setup_iss(Config& c) {
    iss_.declare_image(*sys_);
    zvp_vdma_frames_params a{};
    IssProgram::put_name(c, a.vdma_in, sizeof a.vdma_in, p_.vdma_in, "frames.vdma_in");
    IssProgram::put_name(c, a.vdma_out, sizeof a.vdma_out, p_.vdma_out, "frames.vdma_out");
    IssProgram::put_name(c, a.timer, sizeof a.timer, p_.timer, "frames.timer");
    IssProgram::put_name(c, a.iic, sizeof a.iic, p_.iic, "frames.iic");
    a.source_ddr = p_.source_ddr, a.display = p_.display;
    a.frames = p_.frames, a.width = p_.width, a.height = p_.height, a.stores = p_.stores, a.stride = p_.stride;
    a.store_base = static_cast<uint32_t>(p_.store_base), a.input_base = static_cast<uint32_t>(p_.input_base);
    a.frame_bytes = static_cast<uint32_t>(p_.frame_bytes);
    a.timer_clock_hz = p_.timer_clock_hz, a.timer_has_timer1 = p_.timer_has_timer1;
    iss_.write("zvp_vdma_frames_params", a);
    iss_.set_xparams(sys_->xparams());
    iss_.iss().set_hooks([this](const std::string& s) { env_.report_progress(s); }, nullptr);
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      fw::preload_inputs(hal, p_);
      env_.report_progress("ARM program " + iss_.params().elf);
      iss_.run(hal);
      r_.s2mm_t = iss_.output<double>(ZVP_VDMA_S2MM_T);
      r_.mm2s_t = iss_.output<double>(ZVP_VDMA_MM2S_T);
      r_.s2mm_timer = iss_.output<uint32_t>(ZVP_VDMA_S2MM_TIMER);
      const std::vector<double> t = iss_.output<double>(ZVP_VDMA_T_START_END);
      r_.t_start = t.at(0), r_.t_end = t.at(1);
      r_.vdma_errors = iss_.output<uint64_t>(ZVP_VDMA_ERRORS).at(0);
      checks(hal);
    });
  }

  void trace(sc_core::sc_trace_file* tf) override {
    sys_->trace(tf);
    if (vo_) {
      sys_->domain(sys_->clock_of(vout_name_)).add_trace_hook([this] {
        hsync_.write(vo_->core.hsync());
        vsync_.write(vo_->core.vsync());
        de_.write(vo_->core.active());
        locked_.write(vo_->core.locked());
      });
      sc_core::sc_trace(tf, hsync_, "video_out_hsync");
      sc_core::sc_trace(tf, vsync_, "video_out_vsync");
      sc_core::sc_trace(tf, de_, "video_out_de");
      sc_core::sc_trace(tf, locked_, "video_out_locked");
    }
    if (cam_) {
      sys_->domain(sys_->clock_of(cam_name_)).add_trace_hook(
          [this] { cam_frames_.write(static_cast<uint32_t>(cam_->core.frames_sent)); });
      sc_core::sc_trace(tf, cam_frames_, "camera_frames_sent");
    }
  }

  void finish() override;

 private:
  uint16_t expected(unsigned f, unsigned x, unsigned y) const;
  void check_display();

  ScenarioEnv& env_;
  IssProgram iss_;
  fw::VdmaFramesParams p_;
  fw::VdmaFramesResult r_;
  std::string cam_name_, vout_name_;
  std::unique_ptr<bd::System> sys_;
  AxiVdma *vin_ = nullptr, *vout_ = nullptr;
  Camera* cam_ = nullptr;
  VideoOut* vo_ = nullptr;
  uint64_t display_errors_ = 0;
  int display_frame_ = -1;
  // Waveform view of the video timing and the camera (driven only with --vcd).
  sc_core::sc_signal<bool> hsync_{"video_out_hsync"}, vsync_{"video_out_vsync"};
  sc_core::sc_signal<bool> de_{"video_out_de"}, locked_{"video_out_locked"};
  sc_core::sc_signal<uint32_t> cam_frames_{"camera_frames_sent"};
};

// The content of input frame f: the camera's, or the replayed preloaded frame f % 3.
uint16_t VdmaFrames::expected(unsigned f, unsigned x, unsigned y) const {
  if (cam_) return cam_->core.pixel(f, x, y);
  const unsigned k = f % p_.stores;
  return static_cast<uint16_t>(((x + 7 * y + 50 * k) & 0xFF) | (((x ^ y) + k) & 0xFF) << 8);
}

// The last displayed frame (Y) against every input frame it could show.
void VdmaFrames::check_display() {
  const std::vector<uint8_t>& shown = vo_->core.last_frame();
  const unsigned candidates = p_.candidates();
  uint64_t best = kNever;
  for (unsigned f = 0; f < candidates && best; ++f) {
    uint64_t bad = 0;
    for (unsigned y = 0; y < p_.height; ++y)
      for (unsigned x = 0; x < p_.width; ++x) bad += shown[size_t(y) * p_.width + x] != (expected(f, x, y) & 0xFF);
    if (bad < best) {
      best = bad;
      display_frame_ = static_cast<int>(f);
    }
  }
  display_errors_ = best;
}

void VdmaFrames::finish() {
  sys_->ip<AxiTimer>(p_.timer).check_no_wrap(0, sys_->counter_key(p_.timer));
  StatsRegistry& st = env_.stats;
  const size_t n = r_.s2mm_t.size();
  const double span = n > 1 ? r_.s2mm_t.back() - r_.s2mm_t.front() : 0;
  st.value("frames_captured", double(n), "frames", "S2MM frame-count interrupts");
  st.value("capture_fps", span > 0 ? double(n - 1) / span : 0, "fps",
           "S2MM frames per second (first to last interrupt)");
  // Per-frame latency: from the frame's first pixel at the camera (or the previous frame's
  // end when replaying) to the interrupt the firmware took.
  std::vector<double> lat;
  if (cam_) {
    const double cam_period = sys_->domain(sys_->clock_of(cam_name_)).period().to_seconds();
    for (double t : r_.s2mm_t) {
      double best = -1;
      for (uint64_t sc : cam_->core.sof_cycles) {
        const double ts = double(sc) * cam_period;
        const double active = double(p_.height - 1) * (p_.width + 0.0) * cam_period;
        if (ts + active < t) best = t - ts;
      }
      if (best >= 0) lat.push_back(best);
    }
  } else {
    for (size_t i = 1; i < n; ++i) lat.push_back(r_.s2mm_t[i] - r_.s2mm_t[i - 1]);
  }
  double lsum = 0, lmax = 0;
  for (double l : lat) {
    lsum += l;
    lmax = std::max(lmax, l);
  }
  nlohmann::json lj = nlohmann::json::array();
  for (double l : lat) lj.push_back(l * 1e3);
  env_.extra["frame_latency_ms"] = lj;
  st.value("frame_latency_ms_mean", lat.empty() ? 0 : lsum / lat.size() * 1e3, "ms",
           cam_ ? "camera start of frame to S2MM interrupt" : "S2MM interrupt interval");
  st.value("frame_latency_ms_max", lmax * 1e3, "ms", "largest per-frame latency");
  // A camera sends at its pixel clock and cannot be stalled: its frame timing paces the system.
  if (cam_)
    ip_busy_share(st, cam_name_, double(cam_->core.timing_clocks), sys_->clock_mhz(sys_->clock_of(cam_name_)),
                  "pixel clocks of the camera's frame timing (active area and blanking)");
  if (r_.s2mm_timer.size() > 1) {
    const double per =
        double(uint32_t(r_.s2mm_timer.back() - r_.s2mm_timer.front())) / double(r_.s2mm_timer.size() - 1);
    st.value("frame_period_timer_counts", per, "counts", "AXI Timer counts per captured frame");
  }
  const double dspan = r_.mm2s_t.size() > 1 ? r_.mm2s_t.back() - r_.mm2s_t.front() : 0;
  st.value("display_vdma_fps", dspan > 0 ? double(r_.mm2s_t.size() - 1) / dspan : 0, "fps",
           "MM2S frames per second");
  uint64_t drops = 0;
  if (cam_) {
    // Camera frames that started inside the capture window but never reached a frame store.
    uint64_t started = 0;
    const double cam_period = sys_->domain(sys_->clock_of(cam_name_)).period().to_seconds();
    for (uint64_t sc : cam_->core.sof_cycles) {
      const double ts = double(sc) * cam_period;
      if (n > 1 && ts > r_.s2mm_t.front() &&
          ts + double(p_.height - 1) * p_.width * cam_period < r_.s2mm_t.back())
        ++started;
    }
    drops = started > n - 1 ? started - (n - 1) : 0;
    drops += cam_->core.frames_damaged;
  }
  st.value("capture_frame_drops", double(drops), "frames",
           "camera frames lost or damaged inside the capture window");
  if (p_.display) {
    st.value("display_frames_bad", double(vo_->core.frames_bad), "frames",
             "displayed frames not locked or with an underflow");
    const auto& done = vo_->core.frame_done_cycles;
    const double vspan =
        done.size() > 1 ? double(done.back() - done.front()) * sys_->domain(sys_->clock_of(vout_name_)).period().to_seconds() : 0;
    st.value("display_fps", vspan > 0 ? double(done.size() - 1) / vspan : 0, "fps",
             "frames shown complete per second at the video output");
    st.value("display_frames_shown", double(done.size()), "frames", "frames shown complete");
  }
  const double run = r_.t_end - r_.t_start;
  auto bw = [&](const char* name, const TlmMasterPort& p, const char* what) {
    st.value(name, run > 0 ? double(p.bytes) / run / 1e6 : 0, "MB/s", what);
  };
  bw("bw_vdma_in_s2mm_mbps", vin_->m_axi_s2mm, "vdma_in S2MM bytes / capture time");
  if (p_.source_ddr)
    bw("bw_vdma_in_mm2s_mbps", vin_->m_axi_mm2s, "vdma_in MM2S bytes / capture time");
  if (p_.display)
    bw("bw_vdma_out_mm2s_mbps", vout_->m_axi_mm2s, "vdma_out MM2S bytes / capture time");
  const double in_b = double(vin_->m_axi_s2mm.bytes + vin_->m_axi_mm2s.bytes);
  const double out_b = p_.display ? double(vout_->m_axi_mm2s.bytes) : 0;
  st.value("bw_vdma_in_mbps", run > 0 ? in_b / run / 1e6 : 0, "MB/s", "vdma_in, both directions");
  st.value("bw_vdma_out_mbps", run > 0 ? out_b / run / 1e6 : 0, "MB/s", "vdma_out, both directions");
  st.value("store_verify_errors", double(r_.store_errors), "bytes",
           "last written frame store vs the input frame it holds");
  st.value("store_frame", r_.store_frame, "frame", "input frame found in the last written store");
  st.value("display_verify_errors", double(display_errors_), "pixels",
           "last displayed frame (Y) vs the input frame it shows");
  st.value("vdma_error_status", double(r_.vdma_errors), "count", "VDMAs with error bits set");
  if (iss_.enabled()) iss_.report(st);
  if (n != p_.frames || r_.store_errors || display_errors_ || r_.vdma_errors)
    throw std::runtime_error("vdma_frames verification failed: " + std::to_string(n) + "/" +
                             std::to_string(p_.frames) + " frames, " + std::to_string(r_.store_errors) +
                             " store bytes and " + std::to_string(display_errors_) +
                             " displayed pixels differ, " + std::to_string(r_.vdma_errors) +
                             " VDMAs report errors");
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "vdma_frames", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new VdmaFrames(env));
  });
}
