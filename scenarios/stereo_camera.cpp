#include "scenarios/stereo_camera.h"

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/apps/stereo/stereo_camera_app.h"
#include "ip/axi_timer/axi_timer.h"
#include "ip/axi_vdma/axi_vdma.h"
#include "ip/stereo/stereo.h"
#include "ip/stereo_capture/stereo_capture.h"
#include "ip/video/video.h"
#include "platform/design/builder.h"
#include "scenarios/stereo_report.h"
#include "scenarios/stereo_system.h"

namespace zvp {

class StereoCameraImpl {
 public:
  StereoCameraImpl(ScenarioEnv& env, fw::StereoAppParams& p, unsigned fifo);
  void trace(sc_core::sc_trace_file* tf) { sys_->trace(tf); }
  void finish();

 private:
  void check_display();
  double mhz(const std::string& inst) const { return sys_->clock_mhz(sys_->clock_of(inst)); }

  ScenarioEnv& env_;
  fw::StereoAppParams& p_;
  fw::StereoAppResult r_;
  fw::StereoCameraParams cp_;
  fw::StereoCameraResult cr_;
  std::string cam_[2] = {"camera_left", "camera_right"}, cap_[2] = {"capture_left", "capture_right"};
  std::string framer_ = "framer", vout_ = "video_out";
  std::string dmas_[3];
  StereoReportInput rep_;
  std::unique_ptr<bd::System> sys_;
  std::unique_ptr<fw::StereoCameraApp> app_;
  uint64_t display_errors_ = 0;
};

StereoCameraImpl::StereoCameraImpl(ScenarioEnv& env, fw::StereoAppParams& p, unsigned fifo) : env_(env), p_(p) {
  Config& c = env.cfg;
  const bool scored = p.gopt.uniqueness == StereoUniqueness::kKeepBest;
  const std::string size = std::to_string(p.w) + "x" + std::to_string(p.h);
  // The design instances the firmware and the report use.
  auto inst = [&](const char* key, std::string& v, const char* what) {
    v = c.get_string(std::string("stereo.") + key, v, {}, std::string("the design's instance of the ") + what);
  };
  inst("vdma_left", cp_.inst.vdma_left, "left capture + pipeline input AXI VDMA");
  inst("vdma_right", cp_.inst.vdma_right, "right capture + pipeline input AXI VDMA");
  inst("vdma_out", cp_.inst.vdma_out, "result + display AXI VDMA");
  inst("camera_left", cam_[0], "left camera");
  inst("camera_right", cam_[1], "right camera");
  inst("capture_left", cap_[0], "left Capture module");
  inst("capture_right", cap_[1], "right Capture module");
  inst("framer", framer_, "line framer in front of the result VDMA's S2MM");
  inst("video_out", vout_, "video output");
  // The capture path's keys are the defaults of its design keys.
  auto dflt = [&](const std::string& key, double v, const std::string& origin) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    c.add_default(key, os.str(), origin);
  };
  dflt("bd.clock.cam.mhz", c.get_double("camera.pclk_mhz", 12.0, 1, 200,
                                        "camera pixel clock, one 16-bit YCbCr 4:2:2 beat per clock (bd.clock.cam.mhz)"),
       "camera.pclk_mhz");
  dflt("bd.clock.vid.mhz", c.get_double("video_out.pclk_mhz", 25.0, 1, 300, "display pixel clock (bd.clock.vid.mhz)"),
       "video_out.pclk_mhz");
  const double cam_fifo = static_cast<double>(c.get_int(
      "camera.fifo_depth", 16, 2, 65536,
      "camera -> Capture FIFO in beats (bd.stream.camera_left/right.depth); a pixel that finds it full is lost"));
  for (const char* s : {"bd.stream.camera_left.depth", "bd.stream.camera_right.depth"})
    dflt(s, cam_fifo, "camera.fifo_depth");
  for (const char* k : {"camera.width", "video_out.h_active"}) dflt(k, p.w, "stereo.width");
  for (const char* k : {"camera.height", "video_out.v_active"}) dflt(k, p.h, "stereo.height");

  // The sw design's VDMA2 carries 8-bit maps: no scores out of the accelerator (keep_best is
  // refused below).
  bd::SystemArgs args =
      stereo_pipeline_args(p, p.hw ? "stereo_hw_camera.ini" : "stereo_sw_camera.ini", fifo, scored && p.hw);
  args.args[cam_[0]]["luma"] = *p.left;
  args.args[cam_[1]]["luma"] = *p.right;
  for (const auto& n : {cap_[0], cap_[1]}) args.args[n] = {{"width", p.w}, {"height", p.h}};
  args.args[framer_]["width"] = p.w;
  sys_ = std::make_unique<bd::System>(c, args);
  dmas_[0] = cp_.inst.vdma_left, dmas_[1] = cp_.inst.vdma_right, dmas_[2] = cp_.inst.vdma_out;
  stereo_read_design(c, *sys_, p, dmas_, rep_);
  for (const auto& n : cam_) {
    const CameraConfig& cc = sys_->ip<Camera>(n).cfg;
    if (cc.width != p.w || cc.height != p.h)
      c.fail("camera.width", "must equal the frame size " + size + " (stereo.width / stereo.height)");
  }
  const VideoOutConfig& vc = sys_->ip<VideoOut>(vout_).cfg;
  if (vc.h_active != p.w || vc.v_active != p.h) c.fail("video_out.h_active", "must equal the frame size " + size);
  for (const auto& d : dmas_) {
    const AxiVdmaConfig& dc = sys_->ip<AxiVdma>(d).core.config();
    if (dc.mm2s_stream_bits != 8 || dc.s2mm_stream_bits != 8)
      c.fail("vdma.s2mm_stream_bits", "the luma and disparity streams are 8 bits wide");
    if (dc.num_fstores < fw::StereoCameraApp::kStores) c.fail("vdma.num_fstores", "triple buffering needs 3");
    const unsigned bus = dc.mm_width_bits / 8;
    if (!dc.dre && p.w % bus != 0)
      c.fail("stereo.width", std::to_string(p.w) + ": with stereo.source = camera a line must be a multiple of the " +
                                 std::to_string(bus) + "-byte memory bus (or set vdma.dre = true)");
  }
  if (!p.hw && scored)
    c.fail("stereo.uniqueness", "keep_best needs the scored 32-bit disparity stream, which the "
                                "VDMA2 path of stereo.source = camera with variant sw carries "
                                "8 bits wide: use discard_all there");
  if (p.base + 15 * p.slot > sys_->zynq().ddr.size_bytes) c.fail("stereo.width", "frame buffers do not fit the DRAM");
  cp_.display_frame_us = double(vc.h_total()) * vc.v_total() / mhz(vout_);
  sys_->register_stats(env.stats);
  env.ref_clock_mhz = rep_.clk_mhz;
  app_ = std::make_unique<fw::StereoCameraApp>(sys_->xparams(), p_, r_, cp_, cr_);
  sys_->ps().cpu.set_firmware([this](Hal& hal) {
    app_->run(hal);
    check_display();
  });
}

// What the display showed last against the last refined map the firmware gave it.
void StereoCameraImpl::check_display() {
  if (!p_.verify || cr_.shown.empty()) return;
  const VideoOutCore& vo = sys_->ip<VideoOut>(vout_).core;
  if (vo.frames_shown == 0) display_errors_ = cr_.shown.size();
  else
    for (size_t i = 0; i < cr_.shown.size(); ++i) display_errors_ += vo.last_frame()[i] != cr_.shown[i];
}

void StereoCameraImpl::finish() {
  StatsRegistry& s = env_.stats;
  rep_.p = &p_, rep_.r = &r_;
  rep_.core = &sys_->ip<Stereo>(p_.inst.accel).core;
  // The VDMA of each role, both directions (left/right: capture + pipeline input, out: result
  // + display).
  AxiVdma* vd[3];
  for (unsigned q = 0; q < 3; ++q) {
    vd[q] = &sys_->ip<AxiVdma>(dmas_[q]);
    rep_.dma_bytes[q] = static_cast<double>(vd[q]->m_axi_mm2s.bytes + vd[q]->m_axi_s2mm.bytes);
  }
  const auto& cpu = sys_->ps().cpu.st;
  rep_.cpu_bytes = static_cast<double>(cpu.dram_read_bytes + cpu.dram_write_bytes);
  const std::string details = stereo_report(env_, rep_);
  s.value("source_camera", 1, "bool", "frames from the capture path");
  // Frame rate at the Capture module: complete frames over the cycles between their ends.
  const StereoCaptureCore* cap[2] = {&sys_->ip<StereoCapture>(cap_[0]).core, &sys_->ip<StereoCapture>(cap_[1]).core};
  const double cam_mhz = mhz(cap_[0]), vid_mhz = mhz(vout_);
  const auto& fe = cap[0]->frame_end_cycles;
  const double span = fe.size() > 1 ? double(fe.back() - fe.front()) : 0;
  s.value("capture_fps", span > 0 ? double(fe.size() - 1) * cam_mhz * 1e6 / span : 0, "fps",
          "complete frames per second out of the left Capture module");
  s.value("frames_captured", double(vd[0]->core.s2mm_frames), "frames", "frames VDMA0 S2MM wrote to its stores");
  double lost = 0, damaged = 0, bad_lines = 0, eol = 0;
  for (unsigned i = 0; i < 2; ++i) {
    const CameraCore& cam = sys_->ip<Camera>(cam_[i]).core;
    lost += double(cam.pixels_lost);
    damaged += double(cam.frames_damaged);
    bad_lines += double(cap[i]->bad_lines);
    eol += double(vd[i]->core.eol_early + vd[i]->core.eol_late);
  }
  s.value("camera_pixels_lost", lost, "pixels", "pixels the cameras could not send (FIFO full)");
  s.value("camera_frames_dropped", damaged, "frames", "camera frames damaged by lost pixels");
  s.value("capture_lines_dropped", bad_lines, "lines", "captured lines shorter or longer than width");
  s.value("capture_vdma_line_errors", eol, "lines", "VDMA0/1 S2MM lines with an early/late TLAST");
  s.value("capture_verify_errors", double(cr_.capture_errors), "pixels", "captured luma in the stores vs the camera image");
  const VideoOutCore& vo = sys_->ip<VideoOut>(vout_).core;
  s.value("display_frames_shown", double(vo.frame_done_cycles.size()), "frames", "frames shown complete at the video output");
  s.value("display_frames_bad", double(vo.frames_bad), "frames",
          "display frames not locked or with an underflow (before the first result too)");
  s.value("display_lines_late", double(vo.late_lines), "lines", "display lines with an underflow");
  s.value("display_underflow_pixels", double(vo.underflow_pixels), "pixels", "display pixels whose beat was missing");
  const auto& dd = vo.frame_done_cycles;
  const double dspan = dd.size() > 1 ? double(dd.back() - dd.front()) : 0;
  s.value("display_fps", dspan > 0 ? double(dd.size() - 1) * vid_mhz * 1e6 / dspan : 0, "fps",
          "frames shown complete per second");
  s.value("display_verify_errors", double(display_errors_), "pixels", "last displayed frame vs the golden refined map");
  s.value("vdma_error_status", double(cr_.vdma_errors), "count", "VDMAs with error bits set");
  const CameraConfig& cc = sys_->ip<Camera>(cam_[0]).cfg;
  std::ostringstream d;
  d.setf(std::ios::fixed);
  d.precision(2);
  d << details << " camera " << cc.width << "x" << cc.height << "@" << cam_mhz
    << "MHz: capture_fps=" << s.get("capture_fps") << " pixels_lost=" << s.get("camera_pixels_lost")
    << " display_fps=" << s.get("display_fps");
  env_.extra["details"]["stereo"] = d.str();
  sys_->ip<AxiTimer>(p_.inst.timer).check_no_wrap(0, sys_->counter_key(p_.inst.timer));
  if (cr_.capture_errors || display_errors_ || cr_.vdma_errors)
    throw std::runtime_error("stereo capture path failed: " + std::to_string(cr_.capture_errors) + " captured and " +
                             std::to_string(display_errors_) + " displayed pixels differ, " +
                             std::to_string(cr_.vdma_errors) + " VDMAs report errors");
  stereo_check_run(p_, r_);
}

StereoCamera::StereoCamera(ScenarioEnv& env, fw::StereoAppParams& p, unsigned fifo)
    : impl_(std::make_unique<StereoCameraImpl>(env, p, fifo)) {}
StereoCamera::~StereoCamera() = default;
void StereoCamera::trace(sc_core::sc_trace_file* tf) { impl_->trace(tf); }
void StereoCamera::finish() { impl_->finish(); }

}  // namespace zvp
