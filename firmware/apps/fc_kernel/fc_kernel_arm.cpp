// The int8 FC layer of thesis section 5.2.4 as a Cortex-A9 program: the plain loop or the
// Figure 5.11 NEON loop of firmware/kernels/fc_layers_core.h, compiled by the cross compiler
// (<arm_neon.h> intrinsics, instruction counts compiled away), on the buffers the host put in
// the DDR (fc_kernel_abi.h). Exit code 0, or 2 when the parameters are out of range.
#include "firmware/apps/fc_kernel/fc_kernel_abi.h"
#include "firmware/kernels/fc_layers_core.h"

extern "C" {
// Set by the host before the program starts (in .data: the start-up does not clear it).
volatile zvp_fc_params zvp_fc_params_in = {0, 0, 0, 0, 0, 0, 0, 0xFFFFFFFFU};
}

namespace {
template <typename T>
T* at(uint32_t addr) {
  return reinterpret_cast<T*>(static_cast<uintptr_t>(addr));
}
}  // namespace

int main() {
  const uint32_t inputs = zvp_fc_params_in.inputs, outputs = zvp_fc_params_in.outputs;
  const uint32_t shift = zvp_fc_params_in.quant_shift, kernel = zvp_fc_params_in.kernel;
  if (kernel > ZVP_FC_NEON) return 2;
  if (kernel == ZVP_FC_NONE) return 0;
  if (inputs == 0 || inputs % 8 != 0 || outputs == 0 || shift < 1 || shift > 31) return 2;
  const int8_t* w = at<const int8_t>(zvp_fc_params_in.weights);
  const int8_t* in = at<const int8_t>(zvp_fc_params_in.in);
  int32_t* acc = at<int32_t>(zvp_fc_params_in.acc);
  int8_t* out = at<int8_t>(zvp_fc_params_in.out);
  zvp::kernel_counts::NoCounts n;
  if (kernel == ZVP_FC_PLAIN) zvp::fc_core::layer_plain(w, in, inputs, outputs, shift, acc, out, n);
  else zvp::fc_core::layer_neon(w, in, inputs, outputs, shift, acc, out, n);
  return 0;
}
