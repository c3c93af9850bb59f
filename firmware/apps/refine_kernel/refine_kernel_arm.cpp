// The PS refinement of thesis section 3.2.3 (uniqueness check, filling, 5x5 median) as a
// Cortex-A9 program: the loops of firmware/kernels/stereo_refine_core.h, compiled by the cross
// compiler with their instruction counts compiled away (NoCounts), on the map the host put in
// the DDR (refine_kernel_abi.h). Exit code 0, or 2 when the parameters are out of range.
#include "firmware/apps/refine_kernel/refine_kernel_abi.h"
#include "firmware/kernels/stereo_refine_core.h"

extern "C" {
// Set by the host before the program starts (in .data: the start-up does not clear it).
volatile zvp_refine_params zvp_refine_params_in = {0, 0, 0, 0, 0, 0xFFFFFFFFU};
}

namespace {
uint8_t g_hits[zvp::refine_core::kOff + ZVP_REFINE_MAX_WIDTH];
}

int main() {
  const uint32_t w = zvp_refine_params_in.width, h = zvp_refine_params_in.height;
  const uint32_t dmax = zvp_refine_params_in.dmax, steps = zvp_refine_params_in.steps;
  if (steps > 7U || w == 0 || h == 0 || w > ZVP_REFINE_MAX_WIDTH || dmax >= zvp::refine_core::kInvalid)
    return 2;
  uint8_t* map = reinterpret_cast<uint8_t*>(static_cast<uintptr_t>(zvp_refine_params_in.map));
  uint8_t* out = reinterpret_cast<uint8_t*>(static_cast<uintptr_t>(zvp_refine_params_in.out));
  zvp::refine_core::NoCounts n;
  if (steps & ZVP_REFINE_CHECK) zvp::refine_core::uniqueness_check(map, w, h, dmax, g_hits, n);
  if (steps & ZVP_REFINE_FILL) zvp::refine_core::fill_holes(map, w, h, zvp::refine_core::kInvalid, n);
  if (steps & ZVP_REFINE_MEDIAN) zvp::refine_core::median5x5(map, out, w, h, n);
  return 0;
}
