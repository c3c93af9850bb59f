/* What the ARM build of vdma_frames' firmware (vdma_frames_arm.cpp: VdmaFramesApp of
 * vdma_frames_app.h) and its scenario exchange: the run's parameters in
 * `zvp_vdma_frames_params`, written into the program before it starts (the input frames of
 * source = ddr are in DRAM already); the design's parameter table as the simulator-control
 * input ZVP_SIM_INPUT_XPARAMS; the results as the outputs below (platform/ps7/sim_ctrl.h).
 * C layout, 32-bit ARM. */
#ifndef ZVP_VDMA_FRAMES_ABI_H
#define ZVP_VDMA_FRAMES_ABI_H
#include <stdint.h>

#define ZVP_VDMA_NAME_CHARS 32U

struct zvp_vdma_frames_params {
  char vdma_in[ZVP_VDMA_NAME_CHARS], vdma_out[ZVP_VDMA_NAME_CHARS], timer[ZVP_VDMA_NAME_CHARS],
      iic[ZVP_VDMA_NAME_CHARS]; /* design instances */
  uint32_t source_ddr, display, frames, width, height, stores, stride;
  uint32_t store_base, input_base, frame_bytes;
  uint32_t timer_clock_hz, timer_has_timer1;
};

/* Outputs: double s2mm_t[], mm2s_t[] (interrupt times); uint32_t s2mm_timer[]; double t_start,
 * t_end; uint64_t vdma_errors. */
enum { ZVP_VDMA_S2MM_T, ZVP_VDMA_MM2S_T, ZVP_VDMA_S2MM_TIMER, ZVP_VDMA_T_START_END, ZVP_VDMA_ERRORS };

#endif
