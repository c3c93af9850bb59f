// AXI4-Lite control map of the integral-image accelerator (ip/iim). Plain constants, no
// SystemC: shared by the core, its shell and the firmware driver.
#pragma once
#include <cstdint>

namespace zvp {
namespace iim_regs {

// CTRL: START is write-only (a write of 1 starts a frame when the core is idle, reads 0);
// DONE is set at the end of a frame and cleared by the next START; IDLE is 1 while no frame runs.
constexpr uint32_t kCtrl = 0x00;
constexpr uint32_t kCtrlStart = 1u << 0;
constexpr uint32_t kCtrlDone = 1u << 1;
constexpr uint32_t kCtrlIdle = 1u << 2;

// Interrupt enable and status. ISR.DONE is set at the end of every frame (also a frame refused
// for a bad size) and cleared by writing 1; irq = |(ISR & IER).
constexpr uint32_t kIer = 0x04;
constexpr uint32_t kIsr = 0x08;
constexpr uint32_t kIrqDone = 1u << 0;

// Frame size in pixels, latched at START. WIDTH = m (columns, even), HEIGHT = n (rows, multiple
// of 4). Reset values come from the core configuration.
constexpr uint32_t kWidth = 0x10;
constexpr uint32_t kHeight = 0x14;

// STATUS (sticky, write 1 to clear):
//  OVERFLOW: at least one IIM value of a frame did not fit the output lane width (OUT_BITS);
//            the lane carries the value modulo 2^OUT_BITS.
//  BAD_SIZE: START was refused because WIDTH/HEIGHT are not accepted (no beat is consumed).
constexpr uint32_t kStatus = 0x18;
constexpr uint32_t kStatusOverflow = 1u << 0;
constexpr uint32_t kStatusBadSize = 1u << 1;

// Read-only information and counters.
constexpr uint32_t kOutBits = 0x1C;      // width of one IIM value in the output lane
constexpr uint32_t kOvfCount = 0x20;     // IIM values that overflowed, all frames (low 32 bits)
constexpr uint32_t kFrameCycles = 0x24;  // last frame: first input beat to last output beat
constexpr uint32_t kFrameCount = 0x28;   // frames completed

}  // namespace iim_regs
}  // namespace zvp
