/* What the ARM build of the int8 FC layer (fc_kernel_arm.cpp) and its host exchange through the
 * DDR, the way a debugger sets a program's variables before it starts: the buffers' addresses,
 * the layer's shape and the kernel in `zvp_fc_params`; the program writes `acc` and `out`.
 * C layout, 32-bit ARM. */
#ifndef ZVP_FC_KERNEL_ABI_H
#define ZVP_FC_KERNEL_ABI_H
#include <stdint.h>

#define ZVP_FC_NONE 0U   /* start-up and exit only */
#define ZVP_FC_PLAIN 1U  /* fc_layer_plain: ldrsb, ldrsb, mla per MAC */
#define ZVP_FC_NEON 2U   /* fc_layer_neon: Figure 5.11 (vmull.s8 + 2 vaddw.s16 per 8 MACs) */

struct zvp_fc_params {
  uint32_t weights, in;  /* outputs x inputs int8 (row-major), inputs int8 */
  uint32_t acc, out;     /* outputs int32 accumulators, outputs int8 */
  uint32_t inputs, outputs, quant_shift;  /* inputs a multiple of 8, quant_shift 1..31 */
  uint32_t kernel;       /* ZVP_FC_* */
};

#endif
