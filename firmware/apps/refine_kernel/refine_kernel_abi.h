/* What the ARM build of the PS refinement (refine_kernel_arm.cpp) and its host exchange through
 * the DDR, the way a debugger sets a program's variables before it starts: the map's address
 * and size and the steps to run in `zvp_refine_params`. The program works in place on the map
 * (the median writes `out`) and leaves the host nothing else to read. C layout, 32-bit ARM. */
#ifndef ZVP_REFINE_KERNEL_ABI_H
#define ZVP_REFINE_KERNEL_ABI_H
#include <stdint.h>

/* Steps (bits of `steps`), in this order. */
#define ZVP_REFINE_CHECK 1U   /* discard_all uniqueness check of `map`, in place */
#define ZVP_REFINE_FILL 2U    /* hole filling of `map`, in place */
#define ZVP_REFINE_MEDIAN 4U  /* 5x5 median of `map` into `out` */
#define ZVP_REFINE_MAX_WIDTH 4096U

struct zvp_refine_params {
  uint32_t map, out;     /* DDR addresses of the width x height 8-bit maps */
  uint32_t width, height;
  uint32_t dmax;         /* the PL's disparities are 0..dmax, dmax <= 254 */
  uint32_t steps;        /* ZVP_REFINE_* bits; 0 runs the start-up and exit only */
};

#endif
