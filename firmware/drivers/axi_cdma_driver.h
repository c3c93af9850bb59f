// AXI CDMA driver in the style of the standalone XAxiCdma driver, simple mode: init from a
// config struct, reset, simple transfer, busy polling, error read-out, interrupt enable/ack.
// Touches the hardware only through the BSP calls of firmware/hal/xil_io.h.
#pragma once
#include <cstdint>

#include "firmware/hal/xil_io.h"
#include "ip/axi_cdma/axi_cdma_regs.h"

namespace zvp {
namespace fw {

struct AxiCdmaDevCfg {
  uint32_t device_id = 0;
  UINTPTR base = 0;
  bool addr_64 = false;  // SA_MSB / DA_MSB present
};

class AxiCdmaDriver {
 public:
  // XAxiCdma_CfgInitialize: resets the engine and waits for the reset to finish.
  int init(const AxiCdmaDevCfg& cfg);
  void reset() { Xil_Out32(cfg_.base + axi_cdma::kCdmacr, axi_cdma::kCrReset); }
  bool reset_done() const {
    return !(Xil_In32(cfg_.base + axi_cdma::kCdmacr) & axi_cdma::kCrReset);
  }
  // XAxiCdma_SimpleTransfer (polled form): SA, DA, then BTT starts the copy.
  // Returns 1 (XST_FAILURE) while busy or with a latched error.
  int simple_transfer(UINTPTR src, UINTPTR dst, uint32_t len);
  bool busy() const { return !(Xil_In32(cfg_.base + axi_cdma::kCdmasr) & axi_cdma::kSrIdle); }
  uint32_t error() const { return Xil_In32(cfg_.base + axi_cdma::kCdmasr) & axi_cdma::kSrErrAll; }
  uint32_t status() const { return Xil_In32(cfg_.base + axi_cdma::kCdmasr); }
  void intr_enable(uint32_t mask);
  void intr_disable(uint32_t mask);
  uint32_t intr_get_enabled() const {
    return Xil_In32(cfg_.base + axi_cdma::kCdmacr) &
           (axi_cdma::kCrIocIrqEn | axi_cdma::kCrDlyIrqEn | axi_cdma::kCrErrIrqEn);
  }
  uint32_t intr_get_irq() const {
    return Xil_In32(cfg_.base + axi_cdma::kCdmasr) & axi_cdma::kSrIrqAll;
  }
  void intr_ack(uint32_t mask) {
    Xil_Out32(cfg_.base + axi_cdma::kCdmasr, mask & axi_cdma::kSrIrqAll);
  }
  UINTPTR base() const { return cfg_.base; }

 private:
  AxiCdmaDevCfg cfg_;
};

inline int AxiCdmaDriver::init(const AxiCdmaDevCfg& cfg) {
  cfg_ = cfg;
  reset();
  for (int i = 0; i < 1000 && !reset_done(); ++i) usleep_bsp(1);
  return reset_done() ? 0 : 1;
}

inline int AxiCdmaDriver::simple_transfer(UINTPTR src, UINTPTR dst, uint32_t len) {
  const uint32_t s = status();
  if (!(s & axi_cdma::kSrIdle) || (s & axi_cdma::kSrErrAll)) return 1;
  const UINTPTR b = cfg_.base;
  Xil_Out32(b + axi_cdma::kSa, static_cast<uint32_t>(src));
  Xil_Out32(b + axi_cdma::kDa, static_cast<uint32_t>(dst));
  if (cfg_.addr_64) {
    Xil_Out32(b + axi_cdma::kSaMsb, static_cast<uint32_t>(uint64_t(src) >> 32));
    Xil_Out32(b + axi_cdma::kDaMsb, static_cast<uint32_t>(uint64_t(dst) >> 32));
  }
  Xil_Out32(b + axi_cdma::kBtt, len);
  return 0;
}

inline void AxiCdmaDriver::intr_enable(uint32_t mask) {
  const uint32_t m = mask & (axi_cdma::kCrIocIrqEn | axi_cdma::kCrDlyIrqEn | axi_cdma::kCrErrIrqEn);
  Xil_Out32(cfg_.base + axi_cdma::kCdmacr, Xil_In32(cfg_.base + axi_cdma::kCdmacr) | m);
}
inline void AxiCdmaDriver::intr_disable(uint32_t mask) {
  const uint32_t m = mask & (axi_cdma::kCrIocIrqEn | axi_cdma::kCrDlyIrqEn | axi_cdma::kCrErrIrqEn);
  Xil_Out32(cfg_.base + axi_cdma::kCdmacr, Xil_In32(cfg_.base + axi_cdma::kCdmacr) & ~m);
}

}  // namespace fw
}  // namespace zvp
