// stereo: the stereo vision embedded system of thesis Figure 3.5 (sections 3.3-3.4.2).
//
// Raw camera frames are preloaded into DDR from image files (two ping-pong slots). Three AXI
// DMAs run in the accelerator clock clk_op: MM2S of the left frame on S_AXI_HP0, MM2S of the
// right frame on S_AXI_HP1, S2MM of the result on S_AXI_HP2; the PS configures everything over
// M_AXI_GP0 and measures with the AXI Timer.
//  - variant = sw (Table 3.2, Pl = 2): the PS rectifies both frames (full or simplified mode,
//    cost model), the DMAs stream the rectified pair into the Disparity computation block and
//    its output to DDR, the PS refines it; ping-pong buffers and the schedule of Figure 3.15
//    (rectify frame k+1 while the PL computes frame k, then refine frame k).
//  - variant = hw (Table 3.2, Pl = 4/8): raw frames -> hardware rectification (one core per
//    camera) -> disparity -> hardware refinement -> DDR; the PS only configures and re-arms DMAs.
// Reports T_rect, T_disp, T_r, fps, latency of the first result, bandwidth per DMA and port,
// provisioned and used DDR bandwidth, stalls per stream; verifies the result against the golden
// models (stereo_algo + the PS kernels) pixel for pixel.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/drivers/axi_dma_driver.h"
#include "firmware/drivers/axi_timer_driver.h"
#include "firmware/kernels/stereo_rectify.h"
#include "firmware/kernels/stereo_refine.h"
#include "firmware/stereo/stereo_driver.h"
#include "ip/axi_dma/axi_dma.h"
#include "ip/axi_timer/axi_timer.h"
#include "ip/stereo/stereo.h"
#include "ip/stereo_rect/stereo_rect.h"
#include "ip/stereo_refine/stereo_refine.h"
#include "platform/axi/axi_merge.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/scenario.h"

namespace {

using namespace zvp;

// Base addresses as Vivado assigns them.
constexpr uint64_t kDmaLBase = 0x40400000, kDmaRBase = 0x40410000, kDmaOBase = 0x40420000;
constexpr uint64_t kTimerBase = 0x42800000;
constexpr uint64_t kStereoBase = 0x43C00000, kRectLBase = 0x43C10000, kRectRBase = 0x43C20000,
                   kRefineBase = 0x43C30000;
constexpr unsigned kIrqL = 0, kIrqR = 1, kIrqOut = 2;
constexpr uint64_t kBufAlign = 1u << 20;

std::vector<uint8_t> load_grey(Config& c, const std::string& key, const std::string& path,
                               int* w, int* h) {
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) c.fail(key, "cannot read image file '" + path + "' (an 8-bit image: PNG, PGM ...)");
  *w = m.cols, *h = m.rows;
  return std::vector<uint8_t>(m.data, m.data + m.total());
}

class StereoSystem final : public Scenario {
 public:
  explicit StereoSystem(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    ZynqParams zp;
    zp.read(c);
    hw_ = c.get_string("stereo.variant", "sw", {"sw", "hw"},
                       "sw: PS rectification + refinement; hw: both in the PL") == "hw";
    const std::string mode = c.get_string("stereo.rectification", "full", {"full", "simplified"},
                                          "PS rectification: distortion compensated or not");
    ropt_.mode = mode == "full" ? RectifyMode::kFull : RectifyMode::kSimplified;
    ropt_.skip_zz_divide = c.get_bool("stereo.skip_zz_divide", true,
                                      "drop equation (1b) (zz ~ 1), as the thesis does");
    frames_ = static_cast<unsigned>(c.get_int("stereo.frames", 3, 1, 1000, "stereo pairs processed"));
    const std::string data = std::string(ZVP_SOURCE_DIR) + "/tests/data/stereo/";
    const std::string lpath = c.get_path("stereo.left", data + "tsukuba_left.png",
                                         "left (reference) camera frame, image file");
    const std::string rpath = c.get_path("stereo.right", data + "tsukuba_right.png",
                                         "right (candidate) camera frame, image file");
    const unsigned want_w = static_cast<unsigned>(
        c.get_int("stereo.width", 0, 0, 8192, "frame width: images are resized to it (0: image size)"));
    const unsigned want_h = static_cast<unsigned>(
        c.get_int("stereo.height", 0, 0, 8192, "frame height (0: image size)"));
    const std::string calib = c.get_string("stereo.calibration", "default",
                                           {"default", "identity"},
                                           "default: the 640x480 stereo camera of the kernels; "
                                           "identity: no rectification warp (any size)");
    verify_ = c.get_bool("stereo.verify", true, "compare the result with the golden models");
    const unsigned fifo = static_cast<unsigned>(
        c.get_int("stereo.fifo_depth", 32, 2, 65536, "AXI4-Stream FIFO depth between cores, beats"));
    const unsigned quantum = static_cast<unsigned>(
        c.get_int("sim.quantum_cycles", 256, 1, 1 << 20, "max cycles a domain runs ahead"));

    int lw = 0, lh = 0, rw = 0, rh = 0;
    left_ = load_grey(c, "stereo.left", lpath, &lw, &lh);
    right_ = load_grey(c, "stereo.right", rpath, &rw, &rh);
    if (lw != rw || lh != rh)
      c.fail("stereo.right", "image '" + rpath + "' is " + std::to_string(rw) + "x" +
                                 std::to_string(rh) + " but the left image '" + lpath + "' is " +
                                 std::to_string(lw) + "x" + std::to_string(lh) +
                                 ": a stereo pair must have one size");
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
      cal_ = StereoCalibration::default_vga();
      if (cal_.width != w_ || cal_.height != h_)
        c.fail("stereo.calibration", "'default' is the 640x480 camera, the frames are " +
                                         std::to_string(w_) + "x" + std::to_string(h_) +
                                         " (set stereo.width/height = 640/480 or use 'identity')");
    } else {
      cal_ = StereoCalibration::identity(w_, h_);
    }

    StereoCoreConfig sc;
    sc.width = w_, sc.height = h_;
    sc = read_stereo_config(c, "accel", sc);
    if (sc.width != w_ || sc.height != h_)
      c.fail("accel.width", "must equal the frame size " + std::to_string(w_) + "x" + std::to_string(h_));
    acc_ = sc;
    AxiDmaConfig dc;
    dc.mm_width_bits = zp.hp[0].data_bits;
    dc.mm2s_stream_bits = 8;
    dc.s2mm_stream_bits = 8;
    dc.length_width_bits = 23;
    dc = read_axi_dma_config(c, "dma", dc);
    if (dc.mm2s_stream_bits != 8 || dc.s2mm_stream_bits != 8)
      c.fail("dma.mm2s_stream_bits", "the pixel and disparity streams are 8 bits wide");
    frame_bytes_ = uint64_t(w_) * h_;
    if (frame_bytes_ >= (1ull << dc.length_width_bits))
      c.fail("dma.length_width_bits", "a frame of " + std::to_string(frame_bytes_) + " bytes must fit the LENGTH register");
    for (unsigned p : {1u, 2u})
      if (zp.hp[p].clock_mhz != zp.hp[0].clock_mhz)
        c.fail("hp" + std::to_string(p) + ".clock_mhz",
               "must equal hp0.clock_mhz: one clock clk_op for the accelerator, DMAs and ports");
    AxiTimerConfig tc = read_axi_timer_config(c, "timer");
    StereoRectConfig rc = read_stereo_rect_config(c, "rect_hw");
    StereoRefineConfig fc;
    fc.width = w_, fc.height = h_;
    fc = read_stereo_refine_config(c, "refine_hw", fc);
    slot_ = (frame_bytes_ + kBufAlign - 1) / kBufAlign * kBufAlign;
    base_ = 0x10000000;
    if (base_ + 12 * slot_ > zp.ddr.size_bytes) c.fail("stereo.width", "frame buffers do not fit the DRAM");
    ddr_peak_ = zp.ddr.peak_bytes_per_s();
    clk_mhz_ = zp.hp[0].clock_mhz;
    for (unsigned p = 0; p < 3; ++p) provisioned_ += zp.hp[p].data_bits * zp.hp[p].clock_mhz * 1e6;

    // ---- Elaboration ----
    ps_ = std::make_unique<ZynqPs>("ps", zp);
    pl_ = std::make_unique<ClockDomain>("pl", clk_mhz_, quantum);
    CycleEngine& e = pl_->engine();
    AxisFifo& fl = e.make_fifo("left", 1, fifo);
    AxisFifo& fr = e.make_fifo("right", 1, fifo);
    AxisFifo& fd = e.make_fifo("disp", 1, fifo);
    AxisFifo* l_in = &fl;
    AxisFifo* r_in = &fr;
    AxisFifo* out = &fd;
    if (hw_) {
      AxisFifo& rl = e.make_fifo("raw_left", 1, fifo);
      AxisFifo& rr = e.make_fifo("raw_right", 1, fifo);
      AxisFifo& fo = e.make_fifo("refined", 1, fifo);
      InstrMix unused;
      RectifyOptions hw_opt;
      hw_opt.skip_zz_divide = ropt_.skip_zz_divide;  // the datapath evaluates the full model
      try {
        rect_l_ = std::make_unique<StereoRect>("rect_left", *pl_, rc,
                                               build_rectify_lut(cal_, StereoSide::kLeft, hw_opt, unused), rl, fl);
        rect_r_ = std::make_unique<StereoRect>("rect_right", *pl_, rc,
                                               build_rectify_lut(cal_, StereoSide::kRight, hw_opt, unused), rr, fr);
      } catch (const std::invalid_argument& ex) {
        throw ConfigError(std::string("config error: [rect_hw]: ") + ex.what());
      }
      refine_ = std::make_unique<StereoRefine>("refine", *pl_, fc, fd, fo);
      l_in = &rl, r_in = &rr, out = &fo;
    }
    stereo_ = std::make_unique<Stereo>("stereo", *pl_, acc_, fl, fr, fd);
    AxiDmaConfig rd = dc, wr = dc;
    rd.include_s2mm = false;
    wr.include_mm2s = false;
    dma_l_ = std::make_unique<AxiDma>("dma_left", *pl_, rd, l_in, nullptr, 0);
    dma_r_ = std::make_unique<AxiDma>("dma_right", *pl_, rd, r_in, nullptr, 1);
    dma_o_ = std::make_unique<AxiDma>("dma_out", *pl_, wr, nullptr, out, 2);
    AxiDma* dmas[3] = {dma_l_.get(), dma_r_.get(), dma_o_.get()};
    for (unsigned p = 0; p < 3; ++p) {
      merge_[p] = std::make_unique<AxiMerge>(("hp" + std::to_string(p) + "_merge").c_str(), pl_->period());
      dmas[p]->m_axi_mm2s.m_axi.bind(merge_[p]->s_axi);
      dmas[p]->m_axi_s2mm.m_axi.bind(merge_[p]->s_axi);
      merge_[p]->m_axi.bind(ps_->s_axi_hp[p].s_axi);
      const sc_core::sc_time la = ps_->lookahead(p) + pl_->period();
      dmas[p]->m_axi_mm2s.set_lookahead(la);
      dmas[p]->m_axi_s2mm.set_lookahead(la);
    }
    timer_ = std::make_unique<AxiTimer>("timer0", *pl_, tc);
    auto map = [&](uint64_t base, const char* name, RegTarget& t) {
      ps_->m_axi_gp0.map(base, 0x10000, name);
      ps_->m_axi_gp0.m_axi.bind(t.s_axi_lite);
    };
    map(kDmaLBase, "dma_left", dma_l_->s_axi_lite);
    map(kDmaRBase, "dma_right", dma_r_->s_axi_lite);
    map(kDmaOBase, "dma_out", dma_o_->s_axi_lite);
    map(kTimerBase, "timer0", timer_->s_axi_lite);
    map(kStereoBase, "stereo", stereo_->s_axi_lite);
    if (hw_) {
      map(kRectLBase, "rect_left", rect_l_->s_axi_lite);
      map(kRectRBase, "rect_right", rect_r_->s_axi_lite);
      map(kRefineBase, "refine", refine_->s_axi_lite);
    }
    dma_l_->connect_irq(&ps_->irq_f2p[kIrqL], nullptr);
    dma_r_->connect_irq(&ps_->irq_f2p[kIrqR], nullptr);
    dma_o_->connect_irq(nullptr, &ps_->irq_f2p[kIrqOut]);
    ps_->attach_domain(*pl_);

    ps_->register_stats(env.stats);
    dma_l_->register_stats(env.stats, "ips.dma_left");
    dma_r_->register_stats(env.stats, "ips.dma_right");
    dma_o_->register_stats(env.stats, "ips.dma_out");
    stereo_->register_stats(env.stats, "ips.stereo");
    timer_->register_stats(env.stats, "ips.timer0");
    if (hw_) {
      rect_l_->register_stats(env.stats, "ips.rect_left");
      rect_r_->register_stats(env.stats, "ips.rect_right");
      refine_->register_stats(env.stats, "ips.refine");
    }
    for (AxisFifo* f : e.fifos()) f->register_stats(env.stats, "streams." + f->name());
    pl_->register_stats(env.stats, "sim.pl");
    env.ref_clock_mhz = clk_mhz_;
    ps_->cpu.set_firmware([this](Hal& hal) { hw_ ? firmware_hw(hal) : firmware_sw(hal); });
  }

  void trace(sc_core::sc_trace_file* tf) override {
    pl_->set_tracing(true);
    ps_->trace(tf);
    stereo_->trace(tf, "stereo");
    sc_core::sc_trace(tf, ps_->irq_f2p[kIrqOut], "irq_f2p_2_dma_out_s2mm");
  }

  void finish() override;

 private:
  // DDR layout: 2 ping-pong slots each of raw L, raw R, rectified L, rectified R, disparity,
  // refined disparity.
  uint64_t raw_l(unsigned k) const { return base_ + (0 + k % 2) * slot_; }
  uint64_t raw_r(unsigned k) const { return base_ + (2 + k % 2) * slot_; }
  uint64_t rect_l(unsigned k) const { return base_ + (4 + k % 2) * slot_; }
  uint64_t rect_r(unsigned k) const { return base_ + (6 + k % 2) * slot_; }
  uint64_t disp(unsigned k) const { return base_ + (8 + k % 2) * slot_; }
  uint64_t refined(unsigned k) const { return base_ + (10 + k % 2) * slot_; }

  double timer_s(uint32_t counts) const { return counts / (clk_mhz_ * 1e6); }
  uint32_t now() const { return tmr_.get_value(0); }
  void common_init(Hal& hal);
  void firmware_sw(Hal& hal);
  void firmware_hw(Hal& hal);
  static void on_out(void* ref);
  void check(Hal& hal, unsigned k, const std::vector<uint8_t>& expect);

  ScenarioEnv& env_;
  bool hw_ = false, verify_ = true;
  RectifyOptions ropt_;
  StereoCalibration cal_;
  StereoCoreConfig acc_;
  unsigned frames_ = 0, w_ = 0, h_ = 0;
  uint64_t frame_bytes_ = 0, slot_ = 0, base_ = 0;
  double ddr_peak_ = 0, clk_mhz_ = 0, provisioned_ = 0;
  std::vector<uint8_t> left_, right_;
  std::unique_ptr<ZynqPs> ps_;
  std::unique_ptr<ClockDomain> pl_;
  std::unique_ptr<Stereo> stereo_;
  std::unique_ptr<StereoRect> rect_l_, rect_r_;
  std::unique_ptr<StereoRefine> refine_;
  std::unique_ptr<AxiDma> dma_l_, dma_r_, dma_o_;
  std::unique_ptr<AxiMerge> merge_[3];
  std::unique_ptr<AxiTimer> timer_;
  fw::AxiDmaDriver dl_, dr_, do_;
  fw::AxiTimerDriver tmr_;
  fw::StereoDriver acc_drv_;

  // Measurements (timer counts and simulated seconds).
  std::vector<double> t_rect_, t_disp_, t_ref_, t_result_, t_frame_;
  std::vector<uint32_t> disp_start_;
  volatile unsigned out_done_ = 0;
  std::vector<uint32_t> out_done_at_;
  double t0_s_ = 0, ddr_bytes0_ = 0, t_first_start_ = 0;
  uint64_t mismatches_ = 0, checked_ = 0;
  uint64_t cycles0_ = 0;
};

void StereoSystem::on_out(void* ref) {
  auto* s = static_cast<StereoSystem*>(ref);
  s->out_done_at_.push_back(s->now());
  s->do_.intr_ack(axi_dma::kSrIrqAll, fw::DmaDir::kFromDevice);
  ++s->out_done_;
}

void StereoSystem::common_init(Hal& hal) {
  // Raw frames of both ping-pong slots (a "JTAG download" before the measured part).
  for (unsigned k = 0; k < 2; ++k) {
    hal.load_ddr(raw_l(k), left_.data(), frame_bytes_);
    hal.load_ddr(raw_r(k), right_.data(), frame_bytes_);
  }
  fw::AxiTimerDevCfg tcfg;
  tcfg.base = kTimerBase;
  tcfg.clock_hz = static_cast<uint32_t>(clk_mhz_ * 1e6 + 0.5);
  if (tmr_.init(tcfg) != 0) throw std::runtime_error("AXI Timer is already running");
  tmr_.start(0);
  fw::AxiDmaDevCfg cl, cr, co;
  cl.base = kDmaLBase, cl.has_s2mm = false;
  cr.base = kDmaRBase, cr.has_s2mm = false;
  co.base = kDmaOBase, co.has_mm2s = false;
  if (dl_.init(cl) || dr_.init(cr) || do_.init(co)) throw std::runtime_error("DMA reset did not complete");
  do_.intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, fw::DmaDir::kFromDevice);
  XScuGic gic;
  XScuGic_Connect(&gic, ZynqPs::gic_id(kIrqOut), &StereoSystem::on_out, this);
  XScuGic_Enable(&gic, ZynqPs::gic_id(kIrqOut));
  acc_drv_.set_base(kStereoBase);
  acc_drv_.configure(w_, h_, acc_.dmin, acc_.dmax);
  t0_s_ = hal.now_s();
  cycles0_ = pl_->engine().cycle();
}

// Figure 3.15: rectify k (PS), start the PL on k, refine k-1 (PS) while the PL works.
void StereoSystem::firmware_sw(Hal& hal) {
  common_init(hal);
  const uint32_t n = static_cast<uint32_t>(frame_bytes_);
  std::vector<uint8_t> raw_lv(n), raw_rv(n), rl(n), rr(n), dv(n);
  for (unsigned k = 0; k <= frames_; ++k) {
    if (k < frames_) {
      env_.report_progress("frame " + std::to_string(k + 1) + "/" + std::to_string(frames_));
      const uint32_t a = now();
      hal.read_ddr(raw_l(k), raw_lv.data(), n);
      hal.read_ddr(raw_r(k), raw_rv.data(), n);
      InstrMix mix;
      rectify_image(cal_, StereoSide::kLeft, raw_lv.data(), rl.data(), ropt_, mix);
      rectify_image(cal_, StereoSide::kRight, raw_rv.data(), rr.data(), ropt_, mix);
      hal.compute(mix);
      hal.load_ddr(rect_l(k), rl.data(), n);
      hal.load_ddr(rect_r(k), rr.data(), n);
      Xil_DCacheFlushRange(static_cast<INTPTR>(rect_l(k)), n);
      Xil_DCacheFlushRange(static_cast<INTPTR>(rect_r(k)), n);
      t_rect_.push_back(timer_s(now() - a));
      // Start the disparity computation of frame k (once frame k-1 has left the PL).
      while (out_done_ < k) Xil_WaitForInterrupt();
      disp_start_.push_back(now());
      if (k == 0) t_first_start_ = hal.now_s();
      do_.simple_transfer(static_cast<UINTPTR>(disp(k)), n, fw::DmaDir::kFromDevice);
      acc_drv_.start();
      dl_.simple_transfer(static_cast<UINTPTR>(rect_l(k)), n, fw::DmaDir::kToDevice);
      dr_.simple_transfer(static_cast<UINTPTR>(rect_r(k)), n, fw::DmaDir::kToDevice);
    }
    if (k > 0) {
      const unsigned j = k - 1;
      while (out_done_ < k) Xil_WaitForInterrupt();
      t_disp_.push_back(timer_s(out_done_at_[j] - disp_start_[j]));
      const uint32_t a = now();
      Xil_DCacheInvalidateRange(static_cast<INTPTR>(disp(j)), n);
      hal.read_ddr(disp(j), dv.data(), n);
      InstrMix mix;
      std::vector<uint8_t> ref = refine_disparity(dv, w_, h_, mix);
      hal.compute(mix);
      hal.load_ddr(refined(j), ref.data(), n);
      Xil_DCacheFlushRange(static_cast<INTPTR>(refined(j)), n);
      t_ref_.push_back(timer_s(now() - a));
      t_result_.push_back(hal.now_s() - t0_s_);
      if (verify_ && (j == 0 || j + 1 == frames_)) check(hal, j, ref);
    }
  }
  // Rectified inputs of the last frame are checked through the disparity map in check().
}

// All-hardware: the PS re-arms the DMAs, every core runs with AUTO_RESTART.
void StereoSystem::firmware_hw(Hal& hal) {
  common_init(hal);
  const uint32_t n = static_cast<uint32_t>(frame_bytes_);
  fw::StereoPpDriver rl(kRectLBase), rr(kRectRBase), rf(kRefineBase);
  rf.start(true);
  acc_drv_.start(true);
  rl.start(true);
  rr.start(true);
  do_.simple_transfer(static_cast<UINTPTR>(refined(0)), n, fw::DmaDir::kFromDevice);
  disp_start_.push_back(now());
  t_first_start_ = hal.now_s();
  dl_.simple_transfer(static_cast<UINTPTR>(raw_l(0)), n, fw::DmaDir::kToDevice);
  dr_.simple_transfer(static_cast<UINTPTR>(raw_r(0)), n, fw::DmaDir::kToDevice);
  unsigned next_in = 1;
  for (unsigned k = 0; k < frames_; ++k) {
    env_.report_progress("frame " + std::to_string(k + 1) + "/" + std::to_string(frames_));
    // Re-arm the readers as soon as both have delivered their frame (they run ahead of the
    // result by the pipeline's depth), then wait for the result.
    while (out_done_ <= k) {
      if (next_in < frames_ && !dl_.busy(fw::DmaDir::kToDevice) && !dr_.busy(fw::DmaDir::kToDevice)) {
        dl_.simple_transfer(static_cast<UINTPTR>(raw_l(next_in)), n, fw::DmaDir::kToDevice);
        dr_.simple_transfer(static_cast<UINTPTR>(raw_r(next_in)), n, fw::DmaDir::kToDevice);
        ++next_in;
      }
      usleep_bsp(5);
    }
    if (k + 1 < frames_)
      do_.simple_transfer(static_cast<UINTPTR>(refined(k + 1)), n, fw::DmaDir::kFromDevice);
    t_result_.push_back(hal.now_s() - t0_s_);
    if (k > 0) t_frame_.push_back(timer_s(out_done_at_[k] - out_done_at_[k - 1]));
  }
  if (verify_) {
    // Golden: remap of both raw frames, stereo_algo, golden refinement.
    InstrMix unused;
    RectifyOptions o;
    o.skip_zz_divide = ropt_.skip_zz_divide;
    std::vector<uint8_t> l(n), r(n);
    remap_lut(build_rectify_lut(cal_, StereoSide::kLeft, o, unused), left_.data(), l.data(), unused);
    remap_lut(build_rectify_lut(cal_, StereoSide::kRight, o, unused), right_.data(), r.data(), unused);
    const auto d = stereo_disparity(l.data(), r.data(), w_, h_, acc_.algo());
    const auto ref = stereo_refine(d, w_, h_);
    for (unsigned k : {0u, frames_ - 1}) {
      std::vector<uint8_t> got(n);
      hal.read_ddr(refined(k), got.data(), n);
      for (uint32_t i = 0; i < n; ++i) mismatches_ += got[i] != ref[i];
      ++checked_;
      if (frames_ == 1) break;
    }
  }
}

// SW variant: the PL's disparity map of frame k equals stereo_algo on the PS-rectified pair,
// and the refined map equals the golden refinement of it.
void StereoSystem::check(Hal& hal, unsigned k, const std::vector<uint8_t>& refined_map) {
  const uint32_t n = static_cast<uint32_t>(frame_bytes_);
  std::vector<uint8_t> l(n), r(n), d(n);
  hal.read_ddr(rect_l(k), l.data(), n);
  hal.read_ddr(rect_r(k), r.data(), n);
  hal.read_ddr(disp(k), d.data(), n);
  const auto gold = stereo_disparity(l.data(), r.data(), w_, h_, acc_.algo());
  for (uint32_t i = 0; i < n; ++i) mismatches_ += d[i] != gold[i];
  const auto gref = stereo_refine(gold, w_, h_);
  for (uint32_t i = 0; i < n; ++i) mismatches_ += refined_map[i] != gref[i];
  ++checked_;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

void StereoSystem::finish() {
  StatsRegistry& s = env_.stats;
  const double t_run = sc_core::sc_time_stamp().to_seconds() - t0_s_;
  const bool ok = t_result_.size() == frames_;
  // Throughput: interval between consecutive results once the pipeline runs (Figure 3.15).
  double period = 0;
  if (!hw_ && t_result_.size() >= 3) {
    // Result j (j >= 1) follows result j-1 by rect(j+1) + refine(j); the last result follows
    // only a refinement, so the steady-state intervals are those of results 1..F-2.
    period = (t_result_[t_result_.size() - 2] - t_result_.front()) / (t_result_.size() - 2);
  } else if (t_result_.size() >= 2)
    period = (t_result_.back() - t_result_.front()) / (t_result_.size() - 1);
  else if (!t_result_.empty())
    period = t_result_.front();
  const double fps = period > 0 ? 1.0 / period : 0;
  const double frame_cycles_model = static_cast<double>(acc_.frame_cycles());
  s.value("variant_hw", hw_ ? 1 : 0, "bool", "1: HW rectification + refinement");
  s.value("frames_done", static_cast<double>(t_result_.size()), "frames", "results in DDR");
  s.value("t_rect_ms", mean(t_rect_) * 1e3, "ms", "PS rectification of a pair (AXI Timer)");
  s.value("t_disp_ms", (hw_ ? mean(t_frame_) : mean(t_disp_)) * 1e3, "ms",
          "disparity map: PL start to S2MM done (AXI Timer); hw: result period");
  s.value("t_refine_ms", mean(t_ref_) * 1e3, "ms", "PS refinement (AXI Timer)");
  s.value("fps", fps, "fps", "results per second once pipelined");
  s.value("latency_first_ms", t_result_.empty() ? 0 : t_result_.front() * 1e3, "ms",
          "start of the first rectification (hw: first DMA) to the first refined map");
  s.value("accel_frame_cycles", static_cast<double>(stereo_->core.last_frame_cycles), "cycles",
          "cycles of the last disparity frame (FRAME_CYCLES)");
  s.value("accel_frame_cycles_formula", frame_cycles_model, "cycles", "(n*m + latency) * h");
  s.value("accel_clock_mhz", clk_mhz_, "MHz", "clk_op");
  s.value("accel_utilisation",
          t_run > 0 ? stereo_->core.busy_cycles / (t_run * clk_mhz_ * 1e6) : 0, "ratio",
          "accelerator busy cycles / elapsed cycles");
  // Bandwidth.
  const double dma_bytes[3] = {static_cast<double>(dma_l_->m_axi_mm2s.bytes),
                               static_cast<double>(dma_r_->m_axi_mm2s.bytes),
                               static_cast<double>(dma_o_->m_axi_s2mm.bytes)};
  const char* names[3] = {"dma_left", "dma_right", "dma_out"};
  double pl_bytes = 0;
  for (unsigned p = 0; p < 3; ++p) {
    s.value(std::string("bw_") + names[p] + "_gbps", t_run > 0 ? dma_bytes[p] * 8 / t_run / 1e9 : 0,
            "Gb/s", std::string(names[p]) + " bytes / run time (HP" + std::to_string(p) + ")");
    pl_bytes += dma_bytes[p];
  }
  const double cpu_bytes = static_cast<double>(ps_->cpu.st.dram_read_bytes + ps_->cpu.st.dram_write_bytes);
  s.value("bw_cpu_gbps", t_run > 0 ? cpu_bytes * 8 / t_run / 1e9 : 0, "Gb/s", "PS DRAM traffic");
  s.value("provisioned_ddr_bandwidth", provisioned_ / 1e9, "Gb/s",
          "sum over the used HP ports of data width x clk_op");
  s.value("used_ddr_bandwidth", t_run > 0 ? (pl_bytes + cpu_bytes) * 8 / t_run / 1e9 : 0, "Gb/s",
          "bytes moved to/from DDR by the DMAs and the PS / run time");
  s.value("ddr_limit_gbps", ddr_peak_ * 8 / 1e9, "Gb/s", "DDR peak (clock x 2 x width)");
  s.value("verify_errors", static_cast<double>(mismatches_), "pixels",
          "result pixels that differ from the golden models");
  s.value("verified_frames", static_cast<double>(checked_), "frames", "frames compared");
  std::ostringstream d;
  d.setf(std::ios::fixed);
  d.precision(2);
  d << (hw_ ? "hw" : "sw") << " Pl=" << acc_.pl << " WT=" << acc_.wt << " W=" << acc_.w
    << " dr=" << acc_.dr() << " " << w_ << "x" << h_ << " clk_op=" << clk_mhz_ << "MHz: T_rect="
    << mean(t_rect_) * 1e3 << "ms T_disp=" << (hw_ ? mean(t_frame_) : mean(t_disp_)) * 1e3
    << "ms T_r=" << mean(t_ref_) * 1e3 << "ms fps=" << fps << " latency_first="
    << (t_result_.empty() ? 0 : t_result_.front() * 1e3) << "ms provisioned="
    << provisioned_ / 1e9 << "Gb/s";
  env_.extra["details"]["stereo"] = d.str();
  if (!ok || mismatches_)
    throw std::runtime_error("stereo run failed: " + std::to_string(t_result_.size()) + "/" +
                             std::to_string(frames_) + " results, " + std::to_string(mismatches_) +
                             " pixels differ from the golden models");
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "stereo", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new StereoSystem(env));
  });
}
