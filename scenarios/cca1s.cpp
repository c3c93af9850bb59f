// cca1s: the low-cost one-scan CCA of thesis section 4.5 (Figure 4.15) on a Zynq.
//   DMA (HP0): MM2S streams the binary frame (0 / 255 bytes) into the accelerator; the result
//              records (one 32-byte beat per component + a trailer, TLAST) go through a
//              256-to-64-bit AXI4-Stream width converter to the S2MM channel and into DDR;
//   PS:        programs the DMA and the CCA over GP0 and waits for the completion interrupt.
// Reports fps, Mpps (2^20 pixels/s, as Table 4.3 counts), cycles per pixel, the accelerator's
// own frame time, stalls and label overflow; decodes the records from DDR and compares them
// with the algorithmic model (bit-exact, must hold) and cv::connectedComponentsWithStats
// (4-connectivity; the published algorithm diverges on some dense frames, see the core README).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/cca/cca_onescan_driver.h"
#include "firmware/drivers/axi_dma_driver.h"
#include "ip/axi_dma/axi_dma.h"
#include "ip/cca_onescan/cca_onescan.h"
#include "ip/cca_onescan/cca_onescan_model.h"
#include "platform/axi/axi_merge.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/scenario.h"

namespace {

using namespace zvp;

constexpr uint64_t kDmaBase = 0x40400000, kCcaBase = 0x43C00000;
constexpr uint64_t kBinBase = 0x10000000, kResBase = 0x18000000, kFrameStride = 0x00100000;
constexpr unsigned kIrqS2mm = 1, kIrqCca = 2;

// AXI4-Stream width converter (downsizer, as the AXIS Data Width Converter IP): one 32-byte
// beat in becomes four 8-byte beats out, lane 0 first; TLAST goes on the last of the four.
// It stands in for ip/axis_infra's converter, which did not exist when this system was built.
class AxisDownsizer final : public Tickable {
 public:
  AxisDownsizer(AxisFifo& in, AxisFifo& out) : in_(in), out_(out) {}
  void tick(uint64_t) override {
    if (lane_ == 4) {
      if (!in_.try_pop(cur_)) return;
      lane_ = 0;
    }
    AxisBeat b;
    b.data[0] = cur_.data[lane_];
    b.keep = 0xFF;
    b.last = cur_.last && lane_ == 3;
    if (out_.try_push(b)) ++lane_;
  }
  bool idle() const override { return lane_ == 4; }

 private:
  AxisFifo& in_;
  AxisFifo& out_;
  AxisBeat cur_;
  unsigned lane_ = 4;
};

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::vector<CcaComponent> opencv_components(const std::vector<uint8_t>& px, unsigned w, unsigned h) {
  cv::Mat m(int(h), int(w), CV_8U, const_cast<uint8_t*>(px.data()));
  cv::Mat labels, stats, cents;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, cents, 4, CV_32S);
  std::vector<CcaComponent> out(size_t(n > 0 ? n - 1 : 0));
  for (int c = 1; c < n; ++c) {
    CcaComponent& k = out[c - 1];
    k.area = uint32_t(stats.at<int>(c, cv::CC_STAT_AREA));
    k.xmin = uint16_t(stats.at<int>(c, cv::CC_STAT_LEFT));
    k.ymin = uint16_t(stats.at<int>(c, cv::CC_STAT_TOP));
    k.xmax = uint16_t(k.xmin + stats.at<int>(c, cv::CC_STAT_WIDTH) - 1);
    k.ymax = uint16_t(k.ymin + stats.at<int>(c, cv::CC_STAT_HEIGHT) - 1);
  }
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (int l = labels.at<int>(y, x)) {
        out[l - 1].sum_x += uint64_t(x);
        out[l - 1].sum_y += uint64_t(y);
      }
  return out;
}

class Cca1sScenario final : public Scenario {
 public:
  explicit Cca1sScenario(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    ZynqParams zp;
    zp.read(c);
    clock_mhz_ = c.get_double("pl.clock_mhz", 100, 10, 500,
                              "accelerator and DMA clock (FCLK); also the HP port's interface clock");
    cfg_ = read_cca_onescan_config(c, "cca1s");
    input_ = c.get_string("app.input", "gtsrb", {"gtsrb", "random", "pgm"},
                          "frames: GTSRB signs, random pixels, or a PGM file (0 / 255)");
    frames_ = static_cast<unsigned>(c.get_int("app.frames", 4, 1, 32, "frames to process"));
    seed_ = static_cast<unsigned>(c.get_int("app.seed", 4242, 0, 1 << 30, "placement / pixel seed"));
    density_ = c.get_double("app.density", 0.05, 0, 1, "foreground probability (input = random)");
    gtsrb_dir_ = c.get_path("app.gtsrb_dir", std::string(ZVP_SOURCE_DIR) + "/tests/data/gtsrb",
                            "folder of 00000.png ... (input = gtsrb)");
    gtsrb_scale_ = static_cast<unsigned>(c.get_int("app.gtsrb_scale", 3, 1, 10, "sign upscale factor"));
    pgm_ = c.get_path("app.pgm", "", "frame as an 8-bit PGM/PNG, pixels 0 / 255 (input = pgm)");
    check_input_ = c.get_bool("app.check_input", true,
                              "reject bytes other than 0/255 and wrongly sized frames (exit 2); "
                              "false streams them and shows STATUS.PIXEL_ERR");
    const unsigned depth = static_cast<unsigned>(
        c.get_int("app.fifo_depth", 16, 2, 4096, "depth of each AXI4-Stream FIFO in beats"));
    const unsigned quantum = static_cast<unsigned>(
        c.get_int("sim.quantum_cycles", 256, 1, 1 << 20, "max cycles a domain runs ahead"));
    const unsigned hp = 0;
    zp.hp[hp].clock_mhz = clock_mhz_;
    AxiDmaConfig dc;
    dc.mm_width_bits = zp.hp[hp].data_bits;
    dc.length_width_bits = 23;
    dc.mm2s_stream_bits = 8;
    dc.s2mm_stream_bits = 64;
    dc = read_axi_dma_config(c, "dma", dc);
    if (dc.mm2s_stream_bits != 8) c.fail("dma.mm2s_stream_bits", "must be 8 (one pixel per beat)");
    if (dc.s2mm_stream_bits != 64) c.fail("dma.s2mm_stream_bits", "must be 64 (the width converter's output)");
    const uint64_t px = uint64_t(cfg_.width) * cfg_.height;
    if (px > kFrameStride || uint64_t(cfg_.n_labels) * 32 > kFrameStride)
      c.fail("cca1s.width", "frame or results larger than the 1 MB buffers");
    make_frames(c);

    ps_ = std::make_unique<ZynqPs>("ps", zp);
    dom_ = std::make_unique<ClockDomain>("pl", clock_mhz_, quantum);
    CycleEngine& e = dom_->engine();
    AxisFifo& in = e.make_fifo("dma_mm2s", 1, depth);
    AxisFifo& rec = e.make_fifo("cca_m_axis", kCcaRecordBytes, depth);
    AxisFifo& out = e.make_fifo("dwc_m_axis", 8, depth);
    dma_ = std::make_unique<AxiDma>("dma", *dom_, dc, &in, &out, 0);
    cca_ = std::make_unique<CcaOneScan>("cca", *dom_, cfg_, in, rec);
    dwc_ = std::make_unique<AxisDownsizer>(rec, out);
    e.add(dwc_.get());
    merge_ = std::make_unique<AxiMerge>("hp0_merge", dom_->period());
    dma_->m_axi_mm2s.m_axi.bind(merge_->s_axi);
    dma_->m_axi_s2mm.m_axi.bind(merge_->s_axi);
    merge_->m_axi.bind(ps_->s_axi_hp[hp].s_axi);
    const sc_core::sc_time la = ps_->lookahead(hp) + dom_->period();
    dma_->m_axi_mm2s.set_lookahead(la);
    dma_->m_axi_s2mm.set_lookahead(la);
    ps_->m_axi_gp0.map(kDmaBase, 0x10000, "dma");
    ps_->m_axi_gp0.m_axi.bind(dma_->s_axi_lite.s_axi_lite);
    ps_->m_axi_gp0.map(kCcaBase, 0x10000, "cca");
    ps_->m_axi_gp0.m_axi.bind(cca_->s_axi_lite.s_axi_lite);
    dma_->connect_irq(&ps_->irq_f2p[0], &ps_->irq_f2p[kIrqS2mm]);
    cca_->connect_irq(&ps_->irq_f2p[kIrqCca]);
    ps_->attach_domain(*dom_);

    ps_->register_stats(env.stats);
    dma_->register_stats(env.stats, "ips.dma");
    cca_->register_stats(env.stats, "ips.cca");
    for (AxisFifo* f : {&in, &rec, &out}) f->register_stats(env.stats, "streams." + f->name());
    dom_->register_stats(env.stats, "sim.pl");
    env.ref_clock_mhz = clock_mhz_;
    ps_->cpu.set_firmware([this](Hal& hal) { firmware(hal); });
  }

  void trace(sc_core::sc_trace_file* tf) override {
    dom_->set_tracing(true);
    ps_->trace(tf);
    cca_->trace(tf, "cca");
    sc_core::sc_trace(tf, ps_->irq_f2p[kIrqS2mm], "irq_f2p_1_dma_s2mm");
    sc_core::sc_trace(tf, ps_->irq_f2p[kIrqCca], "irq_f2p_2_cca");
  }

  void finish() override;

 private:
  void make_frames(Config& c);
  void firmware(Hal& hal);

  ScenarioEnv& env_;
  CcaOneScanConfig cfg_;
  double clock_mhz_ = 100, density_ = 0.05;
  std::string input_, gtsrb_dir_, pgm_;
  unsigned frames_ = 4, seed_ = 0, gtsrb_scale_ = 3;
  bool check_input_ = true;
  std::vector<std::vector<uint8_t>> px_;
  std::unique_ptr<ZynqPs> ps_;
  std::unique_ptr<ClockDomain> dom_;
  std::unique_ptr<AxiDma> dma_;
  std::unique_ptr<CcaOneScan> cca_;
  std::unique_ptr<AxisDownsizer> dwc_;
  std::unique_ptr<AxiMerge> merge_;
  std::vector<double> t_start_, t_irq_, t_end_;
  std::vector<uint32_t> status_, rx_len_;
  std::vector<CcaSummary> summaries_;
  uint64_t model_mismatch_ = 0, opencv_mismatch_frames_ = 0, components_ = 0, dma_errors_ = 0;
  bool done_ = false;
};

void Cca1sScenario::make_frames(Config& c) {
  const unsigned w = cfg_.width, h = cfg_.height;
  std::mt19937 rng(seed_);
  for (unsigned k = 0; k < frames_; ++k) {
    std::vector<uint8_t> f(size_t(w) * h, 0);
    if (input_ == "random") {
      std::bernoulli_distribution fg(density_);
      for (auto& p : f) p = fg(rng) ? kCcaForeground : kCcaBackground;
    } else if (input_ == "gtsrb") {
      char file[16];
      std::snprintf(file, sizeof file, "%05u.png", k % 20);
      const std::string path = gtsrb_dir_ + "/" + file;
      cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
      if (img.empty()) c.fail("app.gtsrb_dir", "cannot read " + path + " (expects 00000.png .. 00019.png)");
      cv::Mat big;
      cv::resize(img, big, cv::Size(), gtsrb_scale_, gtsrb_scale_, cv::INTER_LINEAR);
      if (unsigned(big.cols) > w || unsigned(big.rows) > h)
        c.fail("app.gtsrb_scale", "the scaled sign does not fit the frame");
      const unsigned x0 = rng() % (w - big.cols + 1), y0 = rng() % (h - big.rows + 1);
      for (int r = 0; r < big.rows; ++r)
        for (int col = 0; col < big.cols; ++col) {
          const cv::Vec3b p = big.at<cv::Vec3b>(r, col);  // red-rim threshold, as cca2d
          if (p[2] > 90 && p[2] > p[1] + 40 && p[2] > p[0] + 40)
            f[size_t(y0 + r) * w + x0 + col] = kCcaForeground;
        }
    } else {
      cv::Mat img = cv::imread(pgm_, cv::IMREAD_UNCHANGED);
      if (img.empty() || img.depth() != CV_8U || img.channels() != 1)
        c.fail("app.pgm", "'" + pgm_ + "' is not a readable 8-bit single-channel image");
      if (unsigned(img.cols) != w || unsigned(img.rows) != h)
        c.fail("app.pgm", "'" + pgm_ + "' is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                              ", the frame is cca1s.width x cca1s.height = " + std::to_string(w) + "x" +
                              std::to_string(h));
      for (int r = 0; r < img.rows; ++r)
        for (int col = 0; col < img.cols; ++col) {
          const uint8_t v = img.at<uint8_t>(r, col);
          if (check_input_ && v != kCcaBackground && v != kCcaForeground)
            c.fail("app.pgm", "'" + pgm_ + "': pixel (" + std::to_string(r) + ", " + std::to_string(col) +
                                  ") is " + std::to_string(v) + "; accepted 0 (background) or 255 (foreground)");
          f[size_t(r) * w + col] = v;
        }
    }
    px_.push_back(std::move(f));
  }
}

void Cca1sScenario::firmware(Hal& hal) {
  const uint32_t px = cfg_.width * cfg_.height;
  const uint32_t res_max = (cfg_.n_labels + 1) * kCcaRecordBytes;
  for (unsigned k = 0; k < frames_; ++k) hal.load_ddr(kBinBase + k * kFrameStride, px_[k].data(), px);
  fw::AxiDmaDriver dma;
  fw::AxiDmaDevCfg dcfg;
  dcfg.base = kDmaBase;
  if (dma.init(dcfg) != 0) throw std::runtime_error("DMA reset did not complete");
  dma.intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, fw::DmaDir::kFromDevice);
  fw::CcaOneScanDriver cca(kCcaBase);
  cca.set_size(cfg_.width, cfg_.height);
  for (unsigned k = 0; k < frames_; ++k) {
    env_.report_progress("frame " + std::to_string(k + 1) + "/" + std::to_string(frames_));
    t_start_.push_back(hal.now_s());
    cca.start(true);
    dma.simple_transfer(kResBase + k * kFrameStride, res_max, fw::DmaDir::kFromDevice);
    dma.simple_transfer(kBinBase + k * kFrameStride, px, fw::DmaDir::kToDevice);
    hal.wait_irq(kIrqCca);  // interrupt on completion
    t_irq_.push_back(hal.now_s());
    const uint32_t st = cca.status();
    cca.clear(st);
    status_.push_back(st);
    while (dma.busy(fw::DmaDir::kFromDevice)) {
    }  // the trailer is on its way to DDR
    dma.intr_ack(axi_dma::kSrIrqAll, fw::DmaDir::kFromDevice);
    rx_len_.push_back(dma.received_length());
    t_end_.push_back(hal.now_s());
  }
  dma_errors_ = (dma.status(fw::DmaDir::kFromDevice) | dma.status(fw::DmaDir::kToDevice)) & axi_dma::kSrErrAll;
  // Outside the measured loop: decode the records and compare.
  for (unsigned k = 0; k < frames_; ++k) {
    std::vector<uint8_t> raw(rx_len_[k]);
    hal.read_ddr(kResBase + k * kFrameStride, raw.data(), raw.size());
    std::vector<CcaComponent> got;
    CcaSummary sum;
    for (size_t o = 0; o + kCcaRecordBytes <= raw.size(); o += kCcaRecordBytes) {
      AxisBeat b;
      std::memcpy(b.data.data(), raw.data() + o, kCcaRecordBytes);
      if (cca_is_summary(b)) {
        sum = cca_decode_summary(b);
        break;
      }
      got.push_back(cca_decode_component(b));
    }
    summaries_.push_back(sum);
    components_ += got.size();
    const CcaOneScanResult ref = cca_onescan_model(px_[k].data(), cfg_);
    if (got != ref.components || !(sum == ref.summary)) ++model_mismatch_;
    std::vector<uint8_t> bin(px_[k].size());
    for (size_t i = 0; i < bin.size(); ++i) bin[i] = px_[k][i] == kCcaForeground;
    std::vector<CcaComponent> cv_ref = opencv_components(bin, cfg_.width, cfg_.height);
    std::vector<CcaComponent> g2 = got;
    for (auto& cc : g2) {
      cc.label = 0;
      if (!cfg_.bbox) cc.xmin = cc.xmax = cc.ymin = cc.ymax = 0;
      if (!cfg_.centroid) cc.sum_x = cc.sum_y = 0;
    }
    for (auto& cc : cv_ref) {
      if (!cfg_.bbox) cc.xmin = cc.xmax = cc.ymin = cc.ymax = 0;
      if (!cfg_.centroid) cc.sum_x = cc.sum_y = 0;
    }
    if (g2 != cv_ref) ++opencv_mismatch_frames_;
  }
  done_ = true;
}

void Cca1sScenario::finish() {
  if (!done_) throw std::runtime_error("the firmware did not finish");
  StatsRegistry& s = env_.stats;
  const unsigned F = frames_;
  const double npx = double(cfg_.width) * cfg_.height;
  const double period = (t_end_.back() - t_start_.front()) / F;
  const double fps = 1.0 / period;
  const CcaOneScanCore& core = cca_->core;
  s.value("frames", F, "frames", "frames processed");
  s.value("frame_period_us", period * 1e6, "us", "mean START-to-START time of a frame");
  s.value("fps", fps, "fps", "frames per second of the whole system");
  s.value("Mpps", fps * npx / 1048576.0, "Mpps", "pixels per second / 2^20 (Table 4.3 convention)");
  s.value("Mpps_1e6", fps * npx / 1e6, "Mpps", "pixels per second / 10^6");
  s.value("cycles_per_pixel", period * clock_mhz_ * 1e6 / npx, "cycles/pixel",
          "accelerator clock cycles per pixel over the whole frame period");
  const double accel_cycles = double(core.busy_cycles) / F;
  s.value("accel_cycles_per_frame", accel_cycles, "cycles", "START to trailer, mean per frame");
  s.value("accel_Mpps", clock_mhz_ * 1e6 * npx / accel_cycles / 1048576.0, "Mpps",
          "accelerator alone: pixels / its busy time, / 2^20");
  s.value("t_irq_us", (t_irq_.back() - t_start_.back()) * 1e6, "us", "START to the interrupt handled, last frame");
  s.value("components", double(components_), "count", "component records over all frames");
  s.value("labels_used_last", summaries_.back().labels_used, "labels", "provisional labels, last frame");
  s.value("overflow_pixels_last", summaries_.back().overflow_pixels, "pixels",
          "pixels left unlabelled for lack of a label, last frame (trailer)");
  s.value("status_overflow_last", (status_.back() & cca_onescan_regs::kStatusOverflow) ? 1 : 0, "bit",
          "STATUS.OVERFLOW of the last frame as the firmware read it");
  s.value("status_pixel_err_last", (status_.back() & cca_onescan_regs::kStatusPixelErr) ? 1 : 0, "bit",
          "STATUS.PIXEL_ERR of the last frame");
  s.value("model_mismatch_frames", double(model_mismatch_), "frames", "records differing from the model");
  s.value("opencv_mismatch_frames", double(opencv_mismatch_frames_), "frames",
          "frames whose records differ from cv::connectedComponentsWithStats (4-connectivity)");
  s.value("dma_errors", double(dma_errors_), "bits", "DMA error bits at the end");
  std::ostringstream d;
  d << F << " frames " << cfg_.width << "x" << cfg_.height << " at " << fmt("%.1f", clock_mhz_) << " MHz, N_L "
    << cfg_.n_labels << ": accelerator " << fmt("%.1f", accel_cycles) << " cycles/frame ("
    << fmt("%.5f", accel_cycles / npx) << " cycles/pixel), system period " << fmt("%.2f", period * 1e6)
    << " us = " << fmt("%.2f", fps) << " fps, " << fmt("%.2f", fps * npx / 1048576.0) << " Mpps (2^20)";
  env_.extra["details"]["cca1s"] = d.str();
  if (model_mismatch_ || dma_errors_)
    throw std::runtime_error("cca1s: " + std::to_string(model_mismatch_) +
                             " frames differ from the algorithmic model; DMA error bits " +
                             std::to_string(dma_errors_));
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "cca1s", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new Cca1sScenario(env));
  });
}
