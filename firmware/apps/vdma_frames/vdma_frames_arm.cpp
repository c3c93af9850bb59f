// vdma_frames' firmware as the Cortex-A9 program of cpu.mode = iss: VdmaFramesApp of
// vdma_frames_app.h, the same source as in native mode, on the Hal of hal_arm.h (parameters,
// inputs and outputs: vdma_frames_abi.h). The input frames' download and the check of the last
// store are the scenario's, outside the program.
#include <exception>

#include "firmware/apps/vdma_frames/vdma_frames_abi.h"
#include "firmware/apps/vdma_frames/vdma_frames_app.h"
#include "platform/ps7/sim_ctrl.h"

extern "C" {
// In .data: written by the scenario before the start-up, which clears .bss.
__attribute__((section(".data"))) volatile struct zvp_vdma_frames_params zvp_vdma_frames_params;
}

int main() {
  using namespace zvp;
  const volatile struct zvp_vdma_frames_params& a = zvp_vdma_frames_params;
  try {
    const XParams xp = sim_ctrl::xparams();
    fw::VdmaFramesParams p;
    p.vdma_in = sim_ctrl::abi_string(a.vdma_in, ZVP_VDMA_NAME_CHARS);
    p.vdma_out = sim_ctrl::abi_string(a.vdma_out, ZVP_VDMA_NAME_CHARS);
    p.timer = sim_ctrl::abi_string(a.timer, ZVP_VDMA_NAME_CHARS);
    p.iic = sim_ctrl::abi_string(a.iic, ZVP_VDMA_NAME_CHARS);
    p.source_ddr = a.source_ddr != 0;
    p.display = a.display != 0;
    p.frames = a.frames, p.width = a.width, p.height = a.height, p.stores = a.stores, p.stride = a.stride;
    p.store_base = a.store_base, p.input_base = a.input_base, p.frame_bytes = a.frame_bytes;
    p.timer_clock_hz = a.timer_clock_hz;
    p.timer_has_timer1 = a.timer_has_timer1 != 0;
    fw::VdmaFramesResult r;
    fw::VdmaFramesApp(Hal::current(), xp, p, r).run();
    sim_ctrl::output(ZVP_VDMA_S2MM_T, r.s2mm_t);
    sim_ctrl::output(ZVP_VDMA_MM2S_T, r.mm2s_t);
    sim_ctrl::output(ZVP_VDMA_S2MM_TIMER, r.s2mm_timer);
    const double t[2] = {r.t_start, r.t_end};
    sim_ctrl::output(ZVP_VDMA_T_START_END, t, sizeof t);
    sim_ctrl::output(ZVP_VDMA_ERRORS, &r.vdma_errors, sizeof r.vdma_errors);
  } catch (const std::exception& e) {
    sim_ctrl::error(e.what());
    return 1;
  }
  return 0;
}
