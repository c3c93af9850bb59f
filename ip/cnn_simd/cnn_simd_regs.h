// AXI4-Lite register map of the SIMD CNN accelerator (thesis section 5.3.1: the PS configures the
// number and size of ifmaps/ofmaps, the pooling type and starts the layer through M_GP0).
// No SystemC; shared by the core, its shell and the firmware driver.
#pragma once
#include <cstdint>

namespace zvp {
namespace cnn_simd_regs {

constexpr uint32_t kCtrl = 0x00;      // RW: START (self-clearing), IRQ_EN
constexpr uint32_t kStatus = 0x04;    // DONE, ERR write-1-to-clear; BUSY, M_PADDED read-only
constexpr uint32_t kM = 0x08;         // RW: ifmaps of the layer
constexpr uint32_t kN = 0x0C;         // RW: ofmaps of the layer (multiple of T_N)
constexpr uint32_t kH = 0x10;         // RW: rows of the ifmaps
constexpr uint32_t kW = 0x14;         // RW: columns of the ifmaps (even; FS = W/2)
constexpr uint32_t kK = 0x18;         // RW: kernel size (odd, 3..K_MAX)
constexpr uint32_t kPool = 0x1C;      // RW: 0 none, 1 max, 2 average, 3 stochastic (refused)
constexpr uint32_t kShift = 0x20;     // RW: quantization shift (0..31)
constexpr uint32_t kMPadded = 0x24;   // RO: M rounded up to a multiple of T_M
constexpr uint32_t kSteps = 0x28;     // RO: ns = (M_PADDED/T_M) * (N/T_N)
constexpr uint32_t kFs = 0x2C;        // RO: FS = W/2 as sent to buffer and pooling
constexpr uint32_t kCycles = 0x30;    // RO: busy cycles of the last layer (low 32 bits)
constexpr uint32_t kHwConfig = 0x34;  // RO: T_M [7:0], T_N [15:8], K_MAX [23:16]

constexpr uint32_t kCtrlStart = 1u << 0;
constexpr uint32_t kCtrlIrqEn = 1u << 1;

constexpr uint32_t kStatusDone = 1u << 0;
constexpr uint32_t kStatusBusy = 1u << 1;
constexpr uint32_t kStatusErr = 1u << 2;
constexpr uint32_t kStatusMPadded = 1u << 3;

constexpr uint32_t kPoolNone = 0, kPoolMax = 1, kPoolAvg = 2, kPoolStochastic = 3;

}  // namespace cnn_simd_regs
}  // namespace zvp
