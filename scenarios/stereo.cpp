// stereo: the stereo vision embedded system of thesis Figure 3.5 (sections 3.3-3.4.2).
//
// Frames preloaded into DDR from image files (two ping-pong slots) are streamed by AXI DMAs in
// the accelerator clock clk_op into the Disparity computation block, its output back to DDR;
// the PS configures everything over M_AXI_GP0 and measures with the AXI Timer. The hardware is
// the block design scenarios/designs/stereo_<variant>.ini (or bd.file), the firmware
// firmware/apps/stereo:
//  - variant = sw (Table 3.2, Pl = 2): the PS rectifies both frames (full or simplified mode,
//    cost model), the PL computes the disparity map, the PS refines it; ping-pong buffers and
//    the schedule of Figure 3.15 (rectify frame k+1 while the PL computes frame k, then refine
//    frame k).
//  - variant = hw (Table 3.2, Pl = 4/8): raw frames -> hardware rectification (one core per
//    camera) -> disparity -> hardware refinement -> DDR; the PS only configures and re-arms DMAs.
// With stereo.source = camera the frames come from the capture path of Figure 3.5 instead
// (scenarios/stereo_camera.h, the designs stereo_<variant>_camera.ini).
// Reports T_rect, T_disp, T_r, fps, latency of the first result, bandwidth per DMA and port,
// provisioned and used DDR bandwidth, stalls per stream; verifies the result against the golden
// models (stereo_algo + the PS kernels) pixel for pixel.
#include <memory>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "firmware/apps/stereo/stereo_abi.h"
#include "firmware/apps/stereo/stereo_app.h"
#include "ip/axi_dma/axi_dma.h"
#include "ip/axi_timer/axi_timer.h"
#include "ip/stereo/stereo.h"
#include "platform/design/builder.h"
#include "platform/sc/scenario.h"
#include "platform/sim/image_read.h"
#include "scenarios/stereo_camera.h"
#include "scenarios/stereo_report.h"
#include "scenarios/stereo_system.h"
#include "scenarios/common/iss_program.h"

namespace {

using namespace zvp;

constexpr uint64_t kBufAlign = 1u << 20;

std::vector<uint8_t> load_grey(Config& c, const std::string& key, const std::string& path, int* w, int* h) {
  Image m = read_image(path, ImageLoad::kGrey);
  if (m.empty()) c.fail(key, "cannot read image file '" + path + "' (an 8-bit image: PNG, PGM or PPM)");
  *w = static_cast<int>(m.width), *h = static_cast<int>(m.height);
  return std::move(m.data);
}

class StereoSystem final : public Scenario {
 public:
  explicit StereoSystem(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    read_keys(c);
    if (camera_) {
      if (c.get_string("cpu.mode", "native", {"native", "iss"}, "PS software: native or iss (the ARM build)") == "iss")
        c.fail("cpu.mode", "stereo.source = camera runs the native firmware only (accepted here: native; "
                           "cpu.mode = iss with stereo.source = ddr)");
      cam_ = std::make_unique<StereoCamera>(env, p_, fifo_);
      return;
    }
    // The DMAs' stream widths and LENGTH register follow the system (8-bit pixels, a frame
    // of up to 8 MiB); the map of variant sw with keep_best is 32 bits per pixel.
    c.add_default("dma.mm2s_stream_bits", "8", "stereo (8-bit pixel streams)");
    c.add_default("dma.s2mm_stream_bits", "8", "stereo (8-bit disparity stream)");
    c.add_default("dma.length_width_bits", "23", "stereo (a frame per transfer)");
    if (!p_.hw && app_scored())
      c.add_default(p_.inst.dma_out + ".s2mm_stream_bits", "32", "stereo (disparity | score << 8)");
    bd::SystemArgs args =
        stereo_pipeline_args(p_, p_.hw ? "stereo_hw.ini" : "stereo_sw.ini", fifo_, app_scored());
    sys_ = std::make_unique<bd::System>(c, args);
    const std::string dmas[3] = {p_.inst.dma_left, p_.inst.dma_right, p_.inst.dma_out};
    stereo_read_design(c, *sys_, p_, dmas, rep_);
    const uint64_t map_bytes = uint64_t(w_) * h_ * (app_scored() && !p_.hw ? 4 : 1);
    for (const auto& d : dmas)
      if (map_bytes >= (1ull << sys_->ip<AxiDma>(d).core.config().length_width_bits))
        c.fail("dma.length_width_bits", "a frame of " + std::to_string(map_bytes) + " bytes must fit the LENGTH register");
    // The scored maps (4 bytes per pixel) take 4 slots each, after the 12 of the plain layout.
    if (p_.base + (app_scored() && !p_.hw ? 20 : 12) * p_.slot > sys_->zynq().ddr.size_bytes)
      c.fail("stereo.width", "frame buffers do not fit the DRAM");
    sys_->register_stats(env.stats);
    env.ref_clock_mhz = rep_.clk_mhz;
    app_ = std::make_unique<fw::StereoApp>(sys_->xparams(), p_, r_);
    if (iss_.configure(c, ZVP_ARM_FIRMWARE_DIR, "stereo", sys_->ps(), {"zvp_stereo_params"})) {
      setup_iss(c);
      return;
    }
    sys_->ps().cpu.set_firmware([this](Hal& hal) { app_->run(hal); });
  }

  // cpu.mode = iss: StereoApp compiled for the Cortex-A9 (firmware/apps/stereo/stereo_arm.cpp)
  // runs on the ISS, its rectification and refinement the compiled kernels. The golden models
  // are not the firmware's work: the program does not verify, the scenario checks the last
  // frame from its buffers in DDR once the program exited (StereoApp::check_in_ddr).
  void setup_iss(Config& c) {
    zvp_stereo_params a{};
    const std::string* names[ZVP_STEREO_INSTANCES] = {&p_.inst.dma_left, &p_.inst.dma_right, &p_.inst.dma_out,
                                                      &p_.inst.timer,    &p_.inst.accel,     &p_.inst.rect_left,
                                                      &p_.inst.rect_right, &p_.inst.refine};
    const char* keys[ZVP_STEREO_INSTANCES] = {"stereo.dma_left", "stereo.dma_right", "stereo.dma_out",
                                              "stereo.timer",    "stereo.accel",     "stereo.rect_left",
                                              "stereo.rect_right", "stereo.refine"};
    for (unsigned i = 0; i < ZVP_STEREO_INSTANCES; ++i) IssProgram::put_name(c, a.inst[i], sizeof a.inst[i], *names[i], keys[i]);
    a.hw = p_.hw;
    a.verify = 0;
    a.sw_median = static_cast<uint32_t>(p_.sw_median);
    a.uniqueness = static_cast<uint32_t>(p_.gopt.uniqueness);
    a.median = p_.gopt.median;
    a.rect_mode = static_cast<uint32_t>(p_.ropt.mode);
    a.skip_zz_divide = p_.ropt.skip_zz_divide;
    a.algo_wt = p_.algo.wt, a.algo_w = p_.algo.w, a.algo_dmin = p_.algo.dmin, a.algo_dmax = p_.algo.dmax;
    a.algo_diss_int_bits = p_.algo.diss_int_bits, a.algo_diss_frac_bits = p_.algo.diss_frac_bits;
    a.dmin = p_.dmin, a.dmax = p_.dmax, a.frames = p_.frames, a.w = p_.w, a.h = p_.h;
    a.timer_has_timer1 = p_.timer_has_timer1;
    a.base = static_cast<uint32_t>(p_.base);
    a.slot = static_cast<uint32_t>(p_.slot);
    a.cal_width = p_.cal.width, a.cal_height = p_.cal.height;
    a.timer_hz = p_.timer_hz;
    auto put = [](const auto& m, double* v) {
      for (int r = 0; r < m.rows(); ++r)
        for (int col = 0; col < m.cols(); ++col) v[r * m.cols() + col] = m(r, col);
    };
    put(p_.cal.K1, a.K1), put(p_.cal.K2, a.K2), put(p_.cal.D1, a.D1), put(p_.cal.D2, a.D2);
    put(p_.cal.R1, a.R1), put(p_.cal.R2, a.R2), put(p_.cal.P1, a.P1), put(p_.cal.P2, a.P2);
    iss_.write("zvp_stereo_params", a);
    iss_.set_xparams(sys_->xparams());
    iss_.iss().set_input(ZVP_SIM_INPUT_DATA0, left_);
    iss_.iss().set_input(ZVP_SIM_INPUT_DATA0 + 1, right_);
    iss_.iss().set_hooks(p_.progress, nullptr);
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      env_.report_progress("ARM program " + iss_.params().elf);
      iss_.run(hal);
      r_.t_rect = iss_.output<double>(ZVP_STEREO_T_RECT);
      r_.t_disp = iss_.output<double>(ZVP_STEREO_T_DISP);
      r_.t_ref = iss_.output<double>(ZVP_STEREO_T_REF);
      r_.t_med = iss_.output<double>(ZVP_STEREO_T_MED);
      r_.t_result = iss_.output<double>(ZVP_STEREO_T_RESULT);
      r_.t_frame = iss_.output<double>(ZVP_STEREO_T_FRAME);
      const std::vector<double> ends = iss_.output<double>(ZVP_STEREO_T_END_T0);
      r_.t_end_s = ends.at(0);
      r_.t0_s = ends.at(1);
      if (p_.verify && !p_.hw && p_.frames > 0) app_->check_in_ddr(hal, p_.frames - 1);
      if (p_.verify && p_.hw && p_.frames > 0) app_->check_hw(hal);
    });
  }

  void trace(sc_core::sc_trace_file* tf) override { camera_ ? cam_->trace(tf) : sys_->trace(tf); }

  void finish() override {
    if (camera_) return cam_->finish();
    rep_.p = &p_, rep_.r = &r_;
    rep_.core = &sys_->ip<Stereo>(p_.inst.accel).core;
    rep_.dma_bytes[0] = static_cast<double>(sys_->ip<AxiDma>(p_.inst.dma_left).m_axi_mm2s.bytes);
    rep_.dma_bytes[1] = static_cast<double>(sys_->ip<AxiDma>(p_.inst.dma_right).m_axi_mm2s.bytes);
    rep_.dma_bytes[2] = static_cast<double>(sys_->ip<AxiDma>(p_.inst.dma_out).m_axi_s2mm.bytes);
    const auto& cpu = sys_->ps().cpu.st;
    rep_.cpu_bytes = static_cast<double>(cpu.dram_read_bytes + cpu.dram_write_bytes);
    sys_->ip<AxiTimer>(p_.inst.timer).check_no_wrap(0, sys_->counter_key(p_.inst.timer));
    stereo_report(env_, rep_);
    if (iss_.enabled()) iss_.report(env_.stats);
    stereo_check_run(p_, r_);
  }

 private:
  bool app_scored() const { return p_.gopt.uniqueness == StereoUniqueness::kKeepBest; }
  void read_keys(Config& c);

  ScenarioEnv& env_;
  bool camera_ = false;
  unsigned w_ = 0, h_ = 0, fifo_ = 32;
  std::vector<uint8_t> left_, right_;
  fw::StereoAppParams p_;
  fw::StereoAppResult r_;
  StereoReportInput rep_;
  std::unique_ptr<bd::System> sys_;
  std::unique_ptr<fw::StereoApp> app_;
  std::unique_ptr<StereoCamera> cam_;
  IssProgram iss_;
};

void StereoSystem::read_keys(Config& c) {
  p_.hw = c.get_string("stereo.variant", "sw", {"sw", "hw"}, "sw: PS rectification + refinement; hw: both in the PL") ==
          "hw";
  const std::string mode = c.get_string("stereo.rectification", "full", {"full", "simplified"},
                                        "PS rectification: distortion compensated or not");
  p_.ropt.mode = mode == "full" ? RectifyMode::kFull : RectifyMode::kSimplified;
  p_.ropt.skip_zz_divide = c.get_bool("stereo.skip_zz_divide", true, "drop equation (1b) (zz ~ 1), as the thesis does");
  p_.frames = static_cast<unsigned>(c.get_int("stereo.frames", 3, 1, 1000, "stereo pairs processed"));
  const std::string uq = c.get_string(
      "stereo.uniqueness", "keep_best", {"keep_best", "discard_all"},
      "uniqueness check (PS or ip/stereo_refine): keep_best ([78]: of the pixels matching one "
      "candidate the best-scoring keeps it; the PL then sends disparity + score, 32 bits per "
      "pixel) or discard_all (all of them are discarded; 8 bits per pixel)");
  stereo_uniqueness_parse(uq, &p_.gopt.uniqueness);
  const std::string med = c.get_string(
      "stereo.sw_median", "measure", {"measure", "schedule", "off"},
      "variant sw, the 5x5 median on the PS: measure: not in the per-frame schedule (section "
      "3.3: the PS runs the validity check and the filling, T_r), run once after the last frame "
      "for t_median_ms; schedule: after the filling of every frame; off: not run");
  p_.sw_median = med == "schedule" ? fw::SwMedian::kSchedule : med == "off" ? fw::SwMedian::kOff : fw::SwMedian::kMeasure;
  const std::string data = std::string(ZVP_SOURCE_DIR) + "/tests/data/stereo/";
  const std::string lpath =
      c.get_path("stereo.left", data + "tsukuba_left.png", "left (reference) camera frame, image file");
  const std::string rpath =
      c.get_path("stereo.right", data + "tsukuba_right.png", "right (candidate) camera frame, image file");
  const unsigned want_w = static_cast<unsigned>(
      c.get_int("stereo.width", 640, 0, 8192, "frame width: images are resized to it (0: image size; "
                "default: the size of the default calibration)"));
  const unsigned want_h = static_cast<unsigned>(c.get_int("stereo.height", 480, 0, 8192, "frame height (0: image size)"));
  const std::string calib =
      c.get_string("stereo.calibration", "default", {"default", "identity"},
                   "default: the 640x480 stereo camera of the kernels; identity: no rectification warp (any size)");
  p_.verify = c.get_bool("stereo.verify", true, "compare the result with the golden models");
  fifo_ = static_cast<unsigned>(
      c.get_int("stereo.fifo_depth", 32, 2, 65536, "AXI4-Stream FIFO depth between cores, beats (default of bd.stream.*.depth)"));
  camera_ = c.get_string("stereo.source", "ddr", {"ddr", "camera"},
                         "ddr: frames preloaded into DDR, moved by AXI DMAs; camera: two "
                         "cameras -> Capture -> VDMA0/1, VDMA2 to DDR and the display "
                         "(Figure 3.5)") == "camera";
  p_.gopt.median = p_.hw || p_.sw_median == fw::SwMedian::kSchedule;
  // The design instances the firmware drives.
  auto inst = [&](const char* key, std::string& v, const char* what) {
    v = c.get_string(std::string("stereo.") + key, v, {}, std::string("the design's instance of the ") + what);
  };
  if (!camera_) {  // the capture path's VDMAs: scenarios/stereo_camera.cpp
    inst("dma_left", p_.inst.dma_left, "left-frame AXI DMA (MM2S)");
    inst("dma_right", p_.inst.dma_right, "right-frame AXI DMA (MM2S)");
    inst("dma_out", p_.inst.dma_out, "result AXI DMA (S2MM)");
  }
  inst("timer", p_.inst.timer, "AXI Timer");
  inst("accel", p_.inst.accel, "Disparity computation block");
  if (p_.hw) {
    inst("rect_left", p_.inst.rect_left, "left rectification core");
    inst("rect_right", p_.inst.rect_right, "right rectification core");
    inst("refine", p_.inst.refine, "refinement core");
  }

  int lw = 0, lh = 0, rw = 0, rh = 0;
  left_ = load_grey(c, "stereo.left", lpath, &lw, &lh);
  right_ = load_grey(c, "stereo.right", rpath, &rw, &rh);
  if (lw != rw || lh != rh)
    c.fail("stereo.right", "image '" + rpath + "' is " + std::to_string(rw) + "x" + std::to_string(rh) +
                               " but the left image '" + lpath + "' is " + std::to_string(lw) + "x" +
                               std::to_string(lh) + ": a stereo pair must have one size");
  w_ = want_w ? want_w : static_cast<unsigned>(lw);
  h_ = want_h ? want_h : static_cast<unsigned>(lh);
  if ((want_w == 0) != (want_h == 0)) c.fail("stereo.height", "give stereo.width and stereo.height together");
  if (w_ != static_cast<unsigned>(lw) || h_ != static_cast<unsigned>(lh)) {
    auto rs = [&](std::vector<uint8_t>& v) {
      cv::Mat src(lh, lw, CV_8UC1, v.data()), dst;
      cv::resize(src, dst, cv::Size(static_cast<int>(w_), static_cast<int>(h_)), 0, 0, cv::INTER_LINEAR);
      v.assign(dst.data, dst.data + dst.total());
    };
    rs(left_), rs(right_);
  }
  if (calib == "default") {
    p_.cal = StereoCalibration::default_vga();
    if (p_.cal.width != w_ || p_.cal.height != h_)
      c.fail("stereo.calibration", "'default' is the 640x480 camera, the frames are " + std::to_string(w_) + "x" +
                                       std::to_string(h_) + " (set stereo.width/height = 640/480 or use 'identity')");
  } else {
    p_.cal = StereoCalibration::identity(w_, h_);
  }
  p_.w = w_, p_.h = h_;
  p_.left = &left_, p_.right = &right_;
  p_.progress = [this](const std::string& s) { env_.report_progress(s); };
  p_.base = 0x10000000;
  const uint64_t frame = uint64_t(w_) * h_;
  p_.slot = (frame + kBufAlign - 1) / kBufAlign * kBufAlign;
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "stereo", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new StereoSystem(env));
  });
}
