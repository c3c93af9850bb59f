// AXI CDMA v4.1 register map, simple mode (PG034). Offsets relative to C_BASEADDR.
#pragma once
#include <cstdint>

namespace zvp {
namespace axi_cdma {

constexpr uint32_t kCdmacr = 0x00;
constexpr uint32_t kCdmasr = 0x04;
constexpr uint32_t kSa = 0x18;
constexpr uint32_t kSaMsb = 0x1C;
constexpr uint32_t kDa = 0x20;
constexpr uint32_t kDaMsb = 0x24;
constexpr uint32_t kBtt = 0x28;

// CDMACR
constexpr uint32_t kCrReset = 1u << 2;
constexpr uint32_t kCrSgMode = 1u << 3;
constexpr uint32_t kCrKeyHoleRead = 1u << 4;
constexpr uint32_t kCrKeyHoleWrite = 1u << 5;
constexpr uint32_t kCrCyclicBdEnable = 1u << 6;
constexpr uint32_t kCrIocIrqEn = 1u << 12;
constexpr uint32_t kCrDlyIrqEn = 1u << 13;
constexpr uint32_t kCrErrIrqEn = 1u << 14;
constexpr uint32_t kCrIrqThresholdShift = 16;
constexpr uint32_t kCrIrqDelayShift = 24;
constexpr uint32_t kCrResetValue = 1u << kCrIrqThresholdShift;

// CDMASR
constexpr uint32_t kSrIdle = 1u << 1;
constexpr uint32_t kSrSgIncld = 1u << 3;
constexpr uint32_t kSrDmaIntErr = 1u << 4;
constexpr uint32_t kSrDmaSlvErr = 1u << 5;
constexpr uint32_t kSrDmaDecErr = 1u << 6;
constexpr uint32_t kSrIocIrq = 1u << 12;
constexpr uint32_t kSrDlyIrq = 1u << 13;
constexpr uint32_t kSrErrIrq = 1u << 14;
constexpr uint32_t kSrIrqAll = kSrIocIrq | kSrDlyIrq | kSrErrIrq;
constexpr uint32_t kSrErrAll = kSrDmaIntErr | kSrDmaSlvErr | kSrDmaDecErr;
constexpr uint32_t kSrIrqThresholdStsShift = 16;
constexpr uint32_t kSrResetValue = (1u << kSrIrqThresholdStsShift) | kSrIdle;

}  // namespace axi_cdma
}  // namespace zvp
