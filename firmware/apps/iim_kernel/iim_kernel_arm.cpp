// The software integral image of thesis section 3.5.3 (eq. 9-10) as a Cortex-A9 program: the
// loop of ip/iim/iim_sw_core.h, compiled by the cross compiler with its counts compiled away, on
// the image the host put in the DDR (iim_kernel_abi.h). Exit code 0.
#include "firmware/apps/iim_kernel/iim_kernel_abi.h"
#include "ip/iim/iim_sw_core.h"

extern "C" {
// Set by the host before the program starts (in .data, though all zero: the start-up clears
// .bss after the host has written).
__attribute__((section(".data"))) volatile zvp_iim_params zvp_iim_params_in = {0, 0, 0, 0};
}

int main() {
  const uint32_t m = zvp_iim_params_in.m, n = zvp_iim_params_in.n;
  if (m == 0 || n == 0) return 0;
  const uint8_t* src = reinterpret_cast<const uint8_t*>(static_cast<uintptr_t>(zvp_iim_params_in.src));
  uint32_t* dst = reinterpret_cast<uint32_t*>(static_cast<uintptr_t>(zvp_iim_params_in.dst));
  zvp::iim_sw_core::NoIimCounts c;
  zvp::iim_sw_core::integral_image(src, m, dst, m, m, n, c);
  return 0;
}
