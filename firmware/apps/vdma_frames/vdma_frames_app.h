// Firmware of vdma_frames: configures the camera over IIC, starts the AXI Timer, runs the
// capture VDMA's S2MM channel in circular mode over three frame stores (triple buffering) and,
// once the first frame is in its store, the display VDMA's MM2S channel parked on the store
// just completed (no genlock: the display never shows a store while it is being written). It
// times the captured frames with the S2MM interrupts and the timer and stops everything after
// `frames` frames. Outside the measured run (free in both modes, the caller's): the input
// frames' download (source = ddr, preload_inputs) and the check of the last written store
// against the input frames (verify_last_store). The same source is the Cortex-A9 program of
// cpu.mode = iss (vdma_frames_arm.cpp).
// Hardware only through the HAL, the drivers and the design's parameter table: the instances
// `vdma_in`, `vdma_out`, `timer` and `iic` (XPAR_<INSTANCE>_BASEADDR, XPAR_FABRIC_..._INTR).
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/drivers/axi_timer_driver.h"
#include "firmware/drivers/axi_vdma_driver.h"
#include "firmware/hal/xil_io.h"
#include "ip/video/video_regs.h"
#include "platform/design/xparameters.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {
namespace fw {

struct VdmaFramesParams {
  std::string vdma_in = "vdma_in", vdma_out = "vdma_out", timer = "timer0", iic = "iic0";
  bool source_ddr = false, display = true;
  unsigned frames = 1, width = 0, height = 0, stores = 3;
  uint32_t stride = 0;
  uint64_t store_base = 0, input_base = 0, frame_bytes = 0;
  uint32_t timer_clock_hz = 0;
  bool timer_has_timer1 = true;
  // The 16-bit beat of pixel (x, y) of input frame f, and how many input frames can be in a
  // store when the run ends.
  std::function<uint16_t(unsigned, unsigned, unsigned)> expected;
  std::function<unsigned()> candidates;
};

struct VdmaFramesResult {
  std::vector<double> s2mm_t, mm2s_t;  // interrupt times seen by the firmware (s)
  std::vector<uint32_t> s2mm_timer;    // AXI Timer counts at the S2MM interrupts
  double t_start = 0, t_end = 0;
  uint64_t store_errors = 0, vdma_errors = 0;
  int store_frame = -1;                // input frame found in the last written store
};

class VdmaFramesApp {
 public:
  VdmaFramesApp(Hal& hal, const XParams& xp, const VdmaFramesParams& p, VdmaFramesResult& r)
      : hal_(hal), xp_(xp), p_(p), r_(r) {}

  void run() {
    Hal& hal = hal_;
    const unsigned kStores = p_.stores;
    const uint32_t hsize = 2 * p_.width;
    // Camera configuration over IIC (the register stub answers and does nothing).
    const UINTPTR iic = static_cast<UINTPTR>(xp_.base(p_.iic));
    Xil_Out32(iic + axi_iic::kSoftr, axi_iic::kSoftrKey);
    Xil_Out32(iic + axi_iic::kCr, 0x1);
    (void)Xil_In32(iic + axi_iic::kSr);

    AxiTimerDevCfg tcfg;
    tcfg.base = static_cast<UINTPTR>(xp_.base(p_.timer));
    tcfg.clock_hz = p_.timer_clock_hz;
    tcfg.has_timer1 = p_.timer_has_timer1;
    if (tmr_.init(tcfg) != 0) throw std::runtime_error("AXI Timer is already running");
    tmr_.start(0);

    AxiVdmaDevCfg icfg;
    icfg.base = static_cast<UINTPTR>(xp_.base(p_.vdma_in));
    icfg.has_mm2s = p_.source_ddr;
    icfg.num_fstores = kStores;
    if (din_.init(icfg) != 0) throw std::runtime_error("vdma_in reset did not complete");
    VdmaSetup s;
    s.vsize = p_.height;
    s.hsize = hsize;
    s.stride = p_.stride;
    s.circular = true;
    s.frame_count = 1;
    std::vector<UINTPTR> stores(kStores), inputs(kStores);
    for (unsigned k = 0; k < kStores; ++k) {
      stores[k] = static_cast<UINTPTR>(p_.store_base + k * p_.frame_bytes);
      inputs[k] = static_cast<UINTPTR>(p_.input_base + k * p_.frame_bytes);
    }
    const uint32_t id_s2mm = xp_.intr(p_.vdma_in, "s2mm_introut");
    hal.gic_connect(id_s2mm, &VdmaFramesApp::on_s2mm, this);
    hal.gic_enable(id_s2mm, true);
    r_.t_start = hal.now_s();
    din_.config(VdmaDir::kWrite, s);
    din_.set_buffer_addr(VdmaDir::kWrite, stores.data(), kStores);
    din_.intr_enable(kVdmaIxrFrameCnt | kVdmaIxrError, VdmaDir::kWrite);
    if (din_.start(VdmaDir::kWrite) != 0) throw std::runtime_error("vdma_in S2MM did not start");
    if (p_.source_ddr) {
      din_.config(VdmaDir::kRead, s);
      din_.set_buffer_addr(VdmaDir::kRead, inputs.data(), kStores);
      if (din_.start(VdmaDir::kRead) != 0) throw std::runtime_error("vdma_in MM2S did not start");
    }
    uint32_t id_mm2s = 0;
    while (r_.s2mm_t.size() < p_.frames) {
      hal.wfi();
      // The display starts once the first frame is in its store.
      if (p_.display && !out_started_ && !r_.s2mm_t.empty()) {
        AxiVdmaDevCfg ocfg;
        ocfg.base = static_cast<UINTPTR>(xp_.base(p_.vdma_out));
        ocfg.has_s2mm = false;
        ocfg.num_fstores = kStores;
        if (dout_.init(ocfg) != 0) throw std::runtime_error("vdma_out reset did not complete");
        VdmaSetup so = s;
        so.circular = false;
        so.park_frame = (static_cast<unsigned>(r_.s2mm_t.size()) - 1) % kStores;
        dout_.config(VdmaDir::kRead, so);
        dout_.set_buffer_addr(VdmaDir::kRead, stores.data(), kStores);
        id_mm2s = xp_.intr(p_.vdma_out, "mm2s_introut");
        hal.gic_connect(id_mm2s, &VdmaFramesApp::on_mm2s, this);
        hal.gic_enable(id_mm2s, true);
        dout_.intr_enable(kVdmaIxrFrameCnt | kVdmaIxrError, VdmaDir::kRead);
        if (dout_.start(VdmaDir::kRead) != 0) throw std::runtime_error("vdma_out did not start");
        out_started_ = true;
      }
    }
    r_.t_end = hal.now_s();
    hal.gic_enable(id_s2mm, false);
    if (p_.display) hal.gic_enable(id_mm2s, false);
    r_.vdma_errors = din_.errors(VdmaDir::kWrite) != 0;
    if (p_.display) r_.vdma_errors += dout_.errors(VdmaDir::kRead) != 0;
    din_.stop(VdmaDir::kWrite);
    if (p_.source_ddr) din_.stop(VdmaDir::kRead);
    if (p_.display) dout_.stop(VdmaDir::kRead);
    for (int i = 0; i < 100000 && (!din_.halted(VdmaDir::kWrite) || (p_.display && !dout_.halted(VdmaDir::kRead)));
         ++i)
      usleep_bsp(1);
    tmr_.stop(0);
  }

 private:
  static void on_s2mm(void* ref) {
    auto* a = static_cast<VdmaFramesApp*>(ref);
    a->r_.s2mm_t.push_back(a->hal_.now_s());
    a->r_.s2mm_timer.push_back(a->tmr_.get_value(0));
    a->din_.intr_clear(axi_vdma::kSrIrqAll, VdmaDir::kWrite);
    // Triple buffering without genlock: the display parks on the store just completed while
    // the camera writes the next one, so no frame is shown while it is being written.
    if (a->out_started_)
      a->dout_.start_parking(VdmaDir::kRead, (static_cast<unsigned>(a->r_.s2mm_t.size()) - 1) % a->p_.stores);
  }
  static void on_mm2s(void* ref) {
    auto* a = static_cast<VdmaFramesApp*>(ref);
    a->r_.mm2s_t.push_back(a->hal_.now_s());
    a->dout_.intr_clear(axi_vdma::kSrIrqAll, VdmaDir::kRead);
  }
  Hal& hal_;
  const XParams& xp_;
  const VdmaFramesParams& p_;
  VdmaFramesResult& r_;
  AxiVdmaDriver din_, dout_;
  AxiTimerDriver tmr_;
  bool out_started_ = false;
};

// The input frames in DRAM (source = ddr): frame k of the stores' layout at input_base + k x
// frame_bytes, a debugger's download before the run.
inline void preload_inputs(Hal& hal, const VdmaFramesParams& p) {
  if (!p.source_ddr) return;
  std::vector<uint8_t> img(p.frame_bytes, 0);
  for (unsigned k = 0; k < p.stores; ++k) {
    for (unsigned y = 0; y < p.height; ++y)
      for (unsigned x = 0; x < p.width; ++x) {
        const uint16_t v = p.expected(k, x, y);
        img[size_t(y) * p.stride + 2 * x] = static_cast<uint8_t>(v);
        img[size_t(y) * p.stride + 2 * x + 1] = static_cast<uint8_t>(v >> 8);
      }
    hal.load_ddr(p.input_base + k * p.frame_bytes, img.data(), p.frame_bytes);
  }
}

// The store the last interrupt reported complete (frames go round the stores in order)
// against every input frame that could be in it: the mismatching bytes against the best match
// (store_errors) and its frame number (store_frame).
inline void verify_last_store(Hal& hal, const VdmaFramesParams& p, VdmaFramesResult& r) {
  if (r.s2mm_t.empty()) return;
  const unsigned store = (static_cast<unsigned>(r.s2mm_t.size()) - 1) % p.stores;
  std::vector<uint8_t> buf(p.frame_bytes);
  hal.read_ddr(p.store_base + store * p.frame_bytes, buf.data(), p.frame_bytes);
  const unsigned candidates = p.candidates();
  uint64_t best = UINT64_MAX;
  for (unsigned f = 0; f < candidates; ++f) {
    uint64_t bad = 0;
    for (unsigned y = 0; y < p.height && bad < best; ++y)
      for (unsigned x = 0; x < p.width; ++x) {
        const uint16_t v = p.expected(f, x, y);
        const uint8_t* q = &buf[size_t(y) * p.stride + 2 * x];
        bad += (q[0] != (v & 0xFF)) + (q[1] != (v >> 8));
      }
    if (bad < best) {
      best = bad;
      r.store_frame = static_cast<int>(f);
    }
    if (best == 0) break;
  }
  r.store_errors = best;
}

}  // namespace fw
}  // namespace zvp
