// AXI4-Lite register map of the one-scan CCA accelerator (thesis section 4.5.2).
// Plain constexpr values, shared by the core, its SystemC shell and the firmware driver.
#pragma once
#include <cstdint>

namespace zvp {
namespace cca_onescan_regs {

// CTRL: START (self-clearing) begins a frame; IRQ_EN gates the completion interrupt.
constexpr uint32_t kCtrl = 0x00;
constexpr uint32_t kCtrlStart = 1u << 0;
constexpr uint32_t kCtrlIrqEn = 1u << 1;

// STATUS: DONE and the error bits are sticky and write-1-to-clear; BUSY is read-only.
constexpr uint32_t kStatus = 0x04;
constexpr uint32_t kStatusDone = 1u << 0;      // results packet sent; drives irq with IRQ_EN
constexpr uint32_t kStatusBusy = 1u << 1;      // a frame is being labelled or reported
constexpr uint32_t kStatusOverflow = 1u << 2;  // a pixel needed a label and none was left
constexpr uint32_t kStatusPixelErr = 1u << 3;  // an input byte was neither 0 nor 255
constexpr uint32_t kStatusTlastErr = 1u << 4;  // TLAST missing on the last pixel or early
constexpr uint32_t kStatusSizeErr = 1u << 5;   // START with WIDTH/HEIGHT outside the maximum
constexpr uint32_t kStatusW1c =
    kStatusDone | kStatusOverflow | kStatusPixelErr | kStatusTlastErr | kStatusSizeErr;

constexpr uint32_t kWidth = 0x08;          // frame width m in pixels, 2..max_width
constexpr uint32_t kHeight = 0x0C;         // frame height n in pixels, 1..max_height
constexpr uint32_t kNumComponents = 0x10;  // RO: component records of the last frame
constexpr uint32_t kNumLabels = 0x14;      // RO: provisional labels assigned in the last frame
constexpr uint32_t kOverflowCount = 0x18;  // RO: pixels dropped for lack of a label
constexpr uint32_t kLabelCapacity = 0x1C;  // RO: N_L
constexpr uint32_t kFeatures = 0x20;       // RO: computed features, kFeature* bits
constexpr uint32_t kFeatureArea = 1u << 0;
constexpr uint32_t kFeatureBbox = 1u << 1;
constexpr uint32_t kFeatureCentroid = 1u << 2;

}  // namespace cca_onescan_regs
}  // namespace zvp
