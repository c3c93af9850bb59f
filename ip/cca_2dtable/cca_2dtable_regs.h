// AXI4-Lite register map of the one-scan CCA with complete labeling (2D-table design,
// thesis section 4.3). Plain constants, no SystemC: shared by the core, its shell and firmware.
#pragma once
#include <cstdint>

namespace zvp {
namespace cca2d {

// Offsets (bytes from the AXI4-Lite base).
constexpr uint32_t kCtrl = 0x00;          // RW: START (self-clearing), IRQ_EN
constexpr uint32_t kStatus = 0x04;        // RO state bits + W1C event bits
constexpr uint32_t kWidth = 0x08;         // RO: configured frame width m (columns)
constexpr uint32_t kHeight = 0x0C;        // RO: configured frame height n (rows)
constexpr uint32_t kNumLabelsMax = 0x10;  // RO: N_L, labels the 2D table can hold
constexpr uint32_t kNumLabels = 0x14;     // RO: provisional labels assigned in the last frame
constexpr uint32_t kNumObjects = 0x18;    // RO: connected components of the last frame
constexpr uint32_t kUpdateCycles = 0x1C;  // RO: 2D-table update cycles (Update Row Controller)
constexpr uint32_t kLutCycles = 0x20;     // RO: Translator LUT write cycles
constexpr uint32_t kFrameCycles = 0x24;   // RO: cycles from START to DONE
constexpr uint32_t kOverflows = 0x28;     // RO: new-label requests refused (table full)
constexpr uint32_t kCollisions = 0x2C;    // RO: pixels with Label_A != Label_B
constexpr uint32_t kLabelCycles = 0x30;   // RO: labeling pass, first pixel in to last table write
constexpr uint32_t kFeatSel = 0x34;       // RW: label whose features FEAT_* return
constexpr uint32_t kFeatMin = 0x38;       // RO: min column [15:0], min row [31:16] of FEAT_SEL
constexpr uint32_t kFeatMax = 0x3C;       // RO: max column [15:0], max row [31:16] of FEAT_SEL
constexpr uint32_t kFeatTrue = 0x40;      // RO: Translator LUT entry (true label) of FEAT_SEL

// CTRL bits.
constexpr uint32_t kCtrlStart = 1u << 0;  // write 1 while idle: label the next frame
constexpr uint32_t kCtrlIrqEn = 1u << 1;  // irq() follows STATUS.COMPLETION

// STATUS bits. Bits 0..3 are state (read-only); bits 8..11 are events, sticky, write 1 to clear.
constexpr uint32_t kStatusBusy = 1u << 0;        // a frame is being labeled/resolved
constexpr uint32_t kStatusLutValid = 1u << 1;    // the Translator LUT holds a complete frame
constexpr uint32_t kStatusFeatValid = 1u << 2;   // bounding boxes corrected (DONE)
constexpr uint32_t kStatusSliceBusy = 1u << 3;   // the Slice is inside a frame
constexpr uint32_t kStatusCompletion = 1u << 8;  // Translator LUT written (interrupt source)
constexpr uint32_t kStatusOverflow = 1u << 9;    // more than N_L labels were needed
constexpr uint32_t kStatusFrameErr = 1u << 10;   // TLAST not on the last pixel of the frame
constexpr uint32_t kStatusBadPixel = 1u << 11;   // an input pixel was neither 0 nor 1
constexpr uint32_t kStatusEventMask = 0xF00u;

// Stream formats (TDATA, little endian bytes).
//  s_axis (binary pixels): 1 byte, 0 = background, 1 = foreground.
//  m_axis / s_axis_slice / m_axis_slice (labeled pixels): 2 bytes,
//    byte 0 = label (provisional on m_axis, true on m_axis_slice; 0 for background),
//    byte 1 = the original pixel. TUSER bit 0 marks the first pixel, TLAST the last one.
constexpr unsigned kPixelBytes = 1;
constexpr unsigned kLabeledBytes = 2;

}  // namespace cca2d
}  // namespace zvp
