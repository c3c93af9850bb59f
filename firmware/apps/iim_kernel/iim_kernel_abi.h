/* What the ARM build of the software integral image (iim_kernel_arm.cpp) and its host exchange
 * through the DDR, the way a debugger sets a program's variables before it starts: the image's
 * and the result's addresses and the size in `zvp_iim_params`; the program writes `dst`.
 * C layout, 32-bit ARM. */
#ifndef ZVP_IIM_KERNEL_ABI_H
#define ZVP_IIM_KERNEL_ABI_H
#include <stdint.h>

struct zvp_iim_params {
  uint32_t src, dst;     /* m x n 8-bit image, m x n 32-bit integral image (dense rows) */
  uint32_t m, n;         /* width, height; m = 0 runs the start-up and exit only */
};

#endif
