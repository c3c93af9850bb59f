// AXI VDMA driver in the style of the standalone XAxiVdma driver (register direct mode):
// init from a config struct, channel reset, DmaConfig (VSIZE/HSIZE/stride, circular or park,
// frame counter), frame-store addresses, start/stop, halted/busy polling, interrupt
// enable/ack, park pointer. Touches the hardware only through firmware/hal/xil_io.h.
#pragma once
#include <cstdint>

#include "firmware/hal/xil_io.h"
#include "ip/axi_vdma/axi_vdma_regs.h"

namespace zvp {
namespace fw {

enum class VdmaDir { kRead, kWrite };  // XAXIVDMA_READ (MM2S) / XAXIVDMA_WRITE (S2MM)

struct AxiVdmaDevCfg {
  uint32_t device_id = 0;
  UINTPTR base = 0;
  bool has_mm2s = true, has_s2mm = true;
  unsigned num_fstores = 3;
};

// XAxiVdma_DmaSetup
struct VdmaSetup {
  uint32_t vsize = 0;           // lines per frame
  uint32_t hsize = 0;           // bytes per line
  uint32_t stride = 0;          // bytes from one line to the next
  bool circular = true;         // circular through the frame stores, else park
  unsigned park_frame = 0;      // frame store used in park mode
  bool frame_count_en = false;  // halt after frame_count frames
  unsigned frame_count = 1;     // IRQFrameCount (1..255)
};

// XAXIVDMA_IXR_*: interrupt enables in VDMACR.
constexpr uint32_t kVdmaIxrFrameCnt = axi_vdma::kCrFrmCntIrqEn;
constexpr uint32_t kVdmaIxrDelayCnt = axi_vdma::kCrDlyCntIrqEn;
constexpr uint32_t kVdmaIxrError = axi_vdma::kCrErrIrqEn;
constexpr uint32_t kVdmaIxrAll = kVdmaIxrFrameCnt | kVdmaIxrDelayCnt | kVdmaIxrError;

class AxiVdmaDriver {
 public:
  // XAxiVdma_CfgInitialize: resets both channels and waits for the resets to finish.
  int init(const AxiVdmaDevCfg& cfg);
  void reset(VdmaDir d) { Xil_Out32(cfg_.base + cr(d), axi_vdma::kCrReset); }
  bool reset_done(VdmaDir d) const { return !(Xil_In32(cfg_.base + cr(d)) & axi_vdma::kCrReset); }
  // XAxiVdma_DmaConfig: control bits, HSIZE, stride, park pointer (VSIZE is written by start).
  int config(VdmaDir d, const VdmaSetup& s);
  // XAxiVdma_DmaSetBufferAddr: START_ADDRESS1..n.
  int set_buffer_addr(VdmaDir d, const UINTPTR* addrs, unsigned n);
  // XAxiVdma_DmaStart: RS=1, then VSIZE (which starts the channel).
  int start(VdmaDir d);
  // XAxiVdma_DmaStop: RS=0; the channel halts at the end of the current transfer.
  void stop(VdmaDir d);
  bool halted(VdmaDir d) const { return Xil_In32(cfg_.base + sr(d)) & axi_vdma::kSrHalted; }
  bool busy(VdmaDir d) const { return !halted(d); }
  uint32_t status(VdmaDir d) const { return Xil_In32(cfg_.base + sr(d)); }
  uint32_t errors(VdmaDir d) const;
  // IRQFrameCntSts: frames left until the next frame-count interrupt.
  unsigned frame_count_left(VdmaDir d) const {
    return (status(d) >> axi_vdma::kSrIrqFrameCntShift) & 0xFF;
  }
  // XAxiVdma_CurrFrameStore: the frame store the channel works on (PARK_PTR_REG).
  unsigned current_frame_store(VdmaDir d) const;
  int start_parking(VdmaDir d, unsigned frame);
  void intr_enable(uint32_t mask, VdmaDir d);
  void intr_disable(uint32_t mask, VdmaDir d);
  uint32_t intr_get_pending(VdmaDir d) const { return status(d) & axi_vdma::kSrIrqAll; }
  // Writes the pending bits back (write 1 to clear), with the S2MM line errors.
  void intr_clear(uint32_t sr_mask, VdmaDir d);
  uint32_t version() const { return Xil_In32(cfg_.base + axi_vdma::kVdmaVersion); }
  UINTPTR base() const { return cfg_.base; }

 private:
  static uint32_t cr(VdmaDir d) {
    return d == VdmaDir::kRead ? axi_vdma::kMm2sVdmacr : axi_vdma::kS2mmVdmacr;
  }
  static uint32_t sr(VdmaDir d) {
    return d == VdmaDir::kRead ? axi_vdma::kMm2sVdmasr : axi_vdma::kS2mmVdmasr;
  }
  bool has(VdmaDir d) const { return d == VdmaDir::kRead ? cfg_.has_mm2s : cfg_.has_s2mm; }
  AxiVdmaDevCfg cfg_;
  uint32_t vsize_[2] = {0, 0};
};

inline int AxiVdmaDriver::init(const AxiVdmaDevCfg& cfg) {
  cfg_ = cfg;
  // One reset resets the whole core; issue it on a present channel.
  reset(cfg_.has_mm2s ? VdmaDir::kRead : VdmaDir::kWrite);
  for (int i = 0; i < 1000; ++i) {
    bool done = true;
    if (cfg_.has_mm2s) done = done && reset_done(VdmaDir::kRead);
    if (cfg_.has_s2mm) done = done && reset_done(VdmaDir::kWrite);
    if (done) return 0;
    usleep_bsp(1);
  }
  return 1;
}

inline int AxiVdmaDriver::config(VdmaDir d, const VdmaSetup& s) {
  if (!has(d)) return 1;
  if (s.vsize == 0 || s.hsize == 0 || s.stride < s.hsize || s.frame_count < 1 ||
      s.frame_count > 255)
    return 2;  // XST_INVALID_PARAM
  const UINTPTR b = cfg_.base;
  uint32_t c = Xil_In32(b + cr(d)) & (axi_vdma::kCrRs | kVdmaIxrAll);
  if (s.circular) c |= axi_vdma::kCrCircularPark;
  if (s.frame_count_en) c |= axi_vdma::kCrFrameCntEn;
  c |= static_cast<uint32_t>(s.frame_count) << axi_vdma::kCrIrqFrameCountShift;
  Xil_Out32(b + cr(d), c);
  if (!s.circular) {
    uint32_t p = Xil_In32(b + axi_vdma::kParkPtrReg);
    const unsigned sh = d == VdmaDir::kRead ? axi_vdma::kParkRdRefShift : axi_vdma::kParkWrRefShift;
    p = (p & ~(0x1Fu << sh) & 0x1F1Fu) | (static_cast<uint32_t>(s.park_frame & 0x1F) << sh);
    Xil_Out32(b + axi_vdma::kParkPtrReg, p);
  }
  Xil_Out32(b + (d == VdmaDir::kRead ? axi_vdma::kMm2sHsize : axi_vdma::kS2mmHsize), s.hsize);
  Xil_Out32(b + (d == VdmaDir::kRead ? axi_vdma::kMm2sFrmdlyStride : axi_vdma::kS2mmFrmdlyStride),
            s.stride & axi_vdma::kStrideMask);
  vsize_[d == VdmaDir::kWrite] = s.vsize;
  return 0;
}

inline int AxiVdmaDriver::set_buffer_addr(VdmaDir d, const UINTPTR* addrs, unsigned n) {
  if (!has(d) || n == 0 || n > cfg_.num_fstores) return 1;
  for (unsigned i = 0; i < n; ++i)
    Xil_Out32(cfg_.base + (d == VdmaDir::kRead ? axi_vdma::mm2s_start_address(i + 1)
                                               : axi_vdma::s2mm_start_address(i + 1)),
              static_cast<uint32_t>(addrs[i]));
  return 0;
}

inline int AxiVdmaDriver::start(VdmaDir d) {
  if (!has(d) || vsize_[d == VdmaDir::kWrite] == 0) return 1;
  const UINTPTR b = cfg_.base;
  Xil_Out32(b + cr(d), Xil_In32(b + cr(d)) | axi_vdma::kCrRs);
  Xil_Out32(b + (d == VdmaDir::kRead ? axi_vdma::kMm2sVsize : axi_vdma::kS2mmVsize),
            vsize_[d == VdmaDir::kWrite]);
  return (status(d) & axi_vdma::kSrFatal) ? 1 : 0;
}

inline void AxiVdmaDriver::stop(VdmaDir d) {
  Xil_Out32(cfg_.base + cr(d), Xil_In32(cfg_.base + cr(d)) & ~axi_vdma::kCrRs);
}

inline uint32_t AxiVdmaDriver::errors(VdmaDir d) const {
  return status(d) & (axi_vdma::kSrFatal | axi_vdma::kSrSofEarlyErr | axi_vdma::kSrEolEarlyErr |
                      axi_vdma::kSrSofLateErr | axi_vdma::kSrEolLateErr);
}

inline unsigned AxiVdmaDriver::current_frame_store(VdmaDir d) const {
  const uint32_t p = Xil_In32(cfg_.base + axi_vdma::kParkPtrReg);
  return (p >> (d == VdmaDir::kRead ? axi_vdma::kParkRdStoreShift : axi_vdma::kParkWrStoreShift)) &
         0x1F;
}

inline int AxiVdmaDriver::start_parking(VdmaDir d, unsigned frame) {
  if (!has(d) || frame >= cfg_.num_fstores) return 1;
  const UINTPTR b = cfg_.base;
  const unsigned sh = d == VdmaDir::kRead ? axi_vdma::kParkRdRefShift : axi_vdma::kParkWrRefShift;
  uint32_t p = Xil_In32(b + axi_vdma::kParkPtrReg) & 0x1F1Fu;
  Xil_Out32(b + axi_vdma::kParkPtrReg, (p & ~(0x1Fu << sh)) | (frame << sh));
  Xil_Out32(b + cr(d), Xil_In32(b + cr(d)) & ~axi_vdma::kCrCircularPark);
  return 0;
}

inline void AxiVdmaDriver::intr_enable(uint32_t mask, VdmaDir d) {
  Xil_Out32(cfg_.base + cr(d), Xil_In32(cfg_.base + cr(d)) | (mask & kVdmaIxrAll));
}
inline void AxiVdmaDriver::intr_disable(uint32_t mask, VdmaDir d) {
  Xil_Out32(cfg_.base + cr(d), Xil_In32(cfg_.base + cr(d)) & ~(mask & kVdmaIxrAll));
}
inline void AxiVdmaDriver::intr_clear(uint32_t m, VdmaDir d) {
  Xil_Out32(cfg_.base + sr(d),
            m & (d == VdmaDir::kWrite ? axi_vdma::kSrS2mmW1c : axi_vdma::kSrIrqAll));
}

// The interleaved row access of the integral-image system (thesis Figure 3.23): channel k of
// n reads rows k, k+n, k+2n ... of a frame of `width_bytes` per line and `height` lines; its
// START_ADDRESS1 is the frame base + k * width_bytes.
inline VdmaSetup interleaved_rows_setup(unsigned n, uint32_t width_bytes, uint32_t height) {
  VdmaSetup s;
  s.hsize = width_bytes;
  s.stride = n * width_bytes;
  s.vsize = height / n;
  s.circular = true;
  s.frame_count_en = true;
  s.frame_count = 1;
  return s;
}

}  // namespace fw
}  // namespace zvp
