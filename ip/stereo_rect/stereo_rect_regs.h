// AXI4-Lite register map of the hardware rectification core (ip/stereo_rect) and of the
// hardware refinement core (ip/stereo_refine), which share the same small control map.
// Pure constants, shared by the cores, their SystemC shells and the firmware.
#pragma once
#include <cstdint>

namespace zvp {
namespace stereo_pp_regs {

constexpr uint32_t kCtrl = 0x00;    // bit0 START (W1; reads 1 while pending/running), bit1 DONE (RO),
                                    // bit2 IDLE (RO), bit7 AUTO_RESTART (RW)
constexpr uint32_t kStatus = 0x04;  // bit0 FRAME_DONE (write 1 to clear)
constexpr uint32_t kFrames = 0x08;  // RO: frames completed
constexpr uint32_t kWidth = 0x10;   // RO: synthesised frame width
constexpr uint32_t kHeight = 0x14;  // RO: synthesised frame height

constexpr uint32_t kCtrlStart = 1u << 0;
constexpr uint32_t kCtrlDone = 1u << 1;
constexpr uint32_t kCtrlIdle = 1u << 2;
constexpr uint32_t kCtrlAutoRestart = 1u << 7;
constexpr uint32_t kStatusFrameDone = 1u << 0;

}  // namespace stereo_pp_regs
}  // namespace zvp
