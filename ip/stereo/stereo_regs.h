// AXI4-Lite register map of the stereo Disparity computation block (ip/stereo).
// Pure constants, shared by the core, its SystemC shell and the firmware driver.
//
// The HLS block of thesis Figure 3.7 is ap_ctrl_none (free running on its streams); this small
// control map adds start/done, the frame geometry, the disparity range and an interrupt.
#pragma once
#include <cstdint>

namespace zvp {
namespace stereo_regs {

constexpr uint32_t kCtrl = 0x00;         // control
constexpr uint32_t kStatus = 0x04;       // status / interrupt flags
constexpr uint32_t kIer = 0x08;          // interrupt enable
constexpr uint32_t kWidth = 0x10;        // m: pixels per row (<= synthesised line buffer width)
constexpr uint32_t kHeight = 0x14;       // n: rows
constexpr uint32_t kDmin = 0x18;         // first disparity level
constexpr uint32_t kDmax = 0x1C;         // last disparity level (DMAX - DMIN + 1 = synthesised dr)
constexpr uint32_t kFrameCycles = 0x20;  // RO: clock cycles of the last frame (start to last beat)
constexpr uint32_t kConfig = 0x24;       // RO: synthesis parameters, see kConfig* below

// CTRL
constexpr uint32_t kCtrlStart = 1u << 0;        // W1: start a frame; reads 1 until it is done
constexpr uint32_t kCtrlDone = 1u << 1;         // RO: last frame finished (cleared by START)
constexpr uint32_t kCtrlIdle = 1u << 2;         // RO: no frame in progress
constexpr uint32_t kCtrlAutoRestart = 1u << 7;  // RW: start the next frame when one ends

// STATUS (write 1 to clear)
constexpr uint32_t kStatusFrameDone = 1u << 0;  // set at the end of every frame (IRQ source)
constexpr uint32_t kStatusCfgError = 1u << 1;   // START refused: WIDTH/HEIGHT/DMIN/DMAX invalid

// IER
constexpr uint32_t kIerFrameDone = 1u << 0;

// CONFIG fields: WT [3:0], W [7:4], Pl [15:8], dr [23:16] (dr = 256 reads 0)
constexpr uint32_t kConfigWtShift = 0;
constexpr uint32_t kConfigWShift = 4;
constexpr uint32_t kConfigPlShift = 8;
constexpr uint32_t kConfigDrShift = 16;

}  // namespace stereo_regs
}  // namespace zvp
