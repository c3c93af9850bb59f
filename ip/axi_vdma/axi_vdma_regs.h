// AXI VDMA v6.3 register map (PG020), 32-bit addressing. Offsets relative to C_BASEADDR.
#pragma once
#include <cstdint>

namespace zvp {
namespace axi_vdma {

constexpr uint32_t kMm2sVdmacr = 0x00;
constexpr uint32_t kMm2sVdmasr = 0x04;
constexpr uint32_t kParkPtrReg = 0x28;
constexpr uint32_t kVdmaVersion = 0x2C;
constexpr uint32_t kS2mmVdmacr = 0x30;
constexpr uint32_t kS2mmVdmasr = 0x34;
constexpr uint32_t kS2mmIrqMask = 0x3C;
constexpr uint32_t kMm2sVsize = 0x50;
constexpr uint32_t kMm2sHsize = 0x54;
constexpr uint32_t kMm2sFrmdlyStride = 0x58;
constexpr uint32_t kMm2sStartAddress1 = 0x5C;  // START_ADDRESS(n) = 0x5C + 4 (n - 1)
constexpr uint32_t kS2mmVsize = 0xA0;
constexpr uint32_t kS2mmHsize = 0xA4;
constexpr uint32_t kS2mmFrmdlyStride = 0xA8;
constexpr uint32_t kS2mmStartAddress1 = 0xAC;
constexpr uint32_t kMaxFrameStores = 16;  // start-address registers in the map
constexpr uint32_t mm2s_start_address(unsigned n) { return kMm2sStartAddress1 + 4 * (n - 1); }
constexpr uint32_t s2mm_start_address(unsigned n) { return kS2mmStartAddress1 + 4 * (n - 1); }

// VDMACR bits (both channels)
constexpr uint32_t kCrRs = 1u << 0;
constexpr uint32_t kCrCircularPark = 1u << 1;  // 1 circular through the frame stores, 0 park
constexpr uint32_t kCrReset = 1u << 2;
constexpr uint32_t kCrGenlockEn = 1u << 3;
constexpr uint32_t kCrFrameCntEn = 1u << 4;  // halt after IRQFrameCount frames
constexpr uint32_t kCrGenlockSrc = 1u << 7;
constexpr uint32_t kCrPntrNumShift = 8;  // bits 11:8 RdPntrNum / WrPntrNum
constexpr uint32_t kCrFrmCntIrqEn = 1u << 12;
constexpr uint32_t kCrDlyCntIrqEn = 1u << 13;
constexpr uint32_t kCrErrIrqEn = 1u << 14;
constexpr uint32_t kCrRepeatEn = 1u << 15;
constexpr uint32_t kCrIrqFrameCountShift = 16;  // bits 23:16
constexpr uint32_t kCrIrqDelayCountShift = 24;  // bits 31:24
constexpr uint32_t kCrResetValue = (1u << kCrIrqFrameCountShift) | kCrCircularPark;

// VDMASR bits
constexpr uint32_t kSrHalted = 1u << 0;
constexpr uint32_t kSrVdmaIntErr = 1u << 4;
constexpr uint32_t kSrVdmaSlvErr = 1u << 5;
constexpr uint32_t kSrVdmaDecErr = 1u << 6;
constexpr uint32_t kSrSofEarlyErr = 1u << 7;  // S2MM
constexpr uint32_t kSrEolEarlyErr = 1u << 8;  // S2MM: TLAST before HSIZE bytes
constexpr uint32_t kSrSofLateErr = 1u << 11;  // S2MM
constexpr uint32_t kSrFrmCntIrq = 1u << 12;
constexpr uint32_t kSrDlyCntIrq = 1u << 13;
constexpr uint32_t kSrErrIrq = 1u << 14;
constexpr uint32_t kSrEolLateErr = 1u << 15;  // S2MM: no TLAST at HSIZE bytes
constexpr uint32_t kSrIrqFrameCntShift = 16;
constexpr uint32_t kSrIrqAll = kSrFrmCntIrq | kSrDlyCntIrq | kSrErrIrq;
constexpr uint32_t kSrS2mmW1c =
    kSrIrqAll | kSrSofEarlyErr | kSrEolEarlyErr | kSrSofLateErr | kSrEolLateErr;
constexpr uint32_t kSrFatal = kSrVdmaIntErr | kSrVdmaSlvErr | kSrVdmaDecErr;
constexpr uint32_t kSrResetValue = (1u << kSrIrqFrameCntShift) | kSrHalted;

// PARK_PTR_REG fields
constexpr uint32_t kParkRdRefShift = 0;     // 4:0 RdFrmPtrRef
constexpr uint32_t kParkWrRefShift = 8;     // 12:8 WrFrmPtrRef
constexpr uint32_t kParkRdStoreShift = 16;  // 20:16 RdFrmStore (RO)
constexpr uint32_t kParkWrStoreShift = 24;  // 28:24 WrFrmStore (RO)

// Field masks
constexpr uint32_t kVsizeMask = 0x1FFF;
constexpr uint32_t kHsizeMask = 0xFFFF;
constexpr uint32_t kStrideMask = 0xFFFF;
constexpr uint32_t kFrmDlyShift = 24;  // 28:24

constexpr uint32_t kVersionValue = 0x63000000;  // v6.3

}  // namespace axi_vdma
}  // namespace zvp
