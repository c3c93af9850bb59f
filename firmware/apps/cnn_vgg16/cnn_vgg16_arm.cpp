// The SIMD CNN system's firmware as the Cortex-A9 program of cpu.mode = iss: cnn_vgg16_app of
// cnn_vgg16_app.h, the same source as in native mode, on the Hal of hal_arm.h: the layer
// scheduling (register programming, DMA, interrupts) and the FC layers + softmax, whose plain,
// Figure 5.11 and GEMV loops are the compiled kernels of firmware/kernels/fc_layers_core.h
// (parameters, inputs and outputs: cnn_vgg16_abi.h).
#include <exception>

#include "firmware/apps/cnn_vgg16/cnn_vgg16_abi.h"
#include "firmware/apps/cnn_vgg16/cnn_vgg16_app.h"
#include "platform/ps7/sim_ctrl.h"

extern "C" {
// In .data: written by the scenario before the start-up, which clears .bss.
__attribute__((section(".data"))) volatile struct zvp_cnn_vgg16_params zvp_cnn_vgg16_params;
}

int main() {
  using namespace zvp;
  namespace cn = fw::cnn;
  const volatile struct zvp_cnn_vgg16_params& a = zvp_cnn_vgg16_params;
  try {
    const XParams xp = sim_ctrl::xparams();
    cn::AppParams p;
    p.inst.dma.clear();
    for (uint32_t i = 0; i < a.dmas; ++i) p.inst.dma.push_back(sim_ctrl::abi_string(a.dma[i], ZVP_CNN_NAME_CHARS));
    p.inst.kernel_dma = sim_ctrl::abi_string(a.kernel_dma, ZVP_CNN_NAME_CHARS);
    p.inst.cnn = sim_ctrl::abi_string(a.cnn, ZVP_CNN_NAME_CHARS);
    p.t_m = a.t_m, p.t_n = a.t_n;
    for (unsigned b = 0; b < 2; ++b) {
      p.buf[b].n = a.dmas;
      for (uint32_t i = 0; i < a.dmas; ++i) p.buf[b].region[i] = a.buf[b][i];
    }
    for (uint32_t i = 0; i < a.layers; ++i) {
      const volatile zvp_cnn_conv_layer& s = a.layer[i];
      cn::ConvLayer l;
      l.name = sim_ctrl::abi_string(s.name, ZVP_CNN_NAME_CHARS);
      l.m = s.m, l.n = s.n, l.h = s.h, l.w = s.w, l.k = s.k, l.pool = s.pool != 0, l.shift = s.shift;
      p.layers.push_back(l);
      p.kern_addr.push_back(s.kern_addr);
      p.kern_bytes.push_back(s.kern_bytes);
    }
    p.ps_pool = a.ps_pool != 0;
    for (uint32_t i = 0; i < a.fc_layers; ++i) {
      FcLayerShape f;
      f.inputs = a.fc[i].inputs, f.outputs = a.fc[i].outputs, f.quant_shift = a.fc[i].quant_shift;
      f.input_in_dram = a.fc[i].input_in_dram != 0;
      p.fc.push_back(f);
      p.fc_w.push_back(reinterpret_cast<const int8_t*>(static_cast<uintptr_t>(a.fc[i].weights)));
    }
    p.fc_kernel = a.fc_kernel ? FcKernel::kGemv : FcKernel::kFigure511;
    p.fc_plain = a.fc_plain != 0;
    p.softmax_nf = a.softmax_nf;
    cn::AppHooks hooks;
    hooks.progress = [](const std::string& s) { sim_ctrl::progress(s); };
    hooks.layer = [](unsigned i, bool done) { sim_ctrl::mark(static_cast<int>(2 * i + (done ? 1 : 0))); };
    cn::AppResult r;
    cn::cnn_vgg16_app(Hal::current(), xp, p, r, hooks);
    for (const cn::LayerResult& l : r.layers) sim_ctrl::output(ZVP_CNN_LAYER_RUN, &l.run, sizeof l.run);
    sim_ctrl::output(ZVP_CNN_LAST_OFMAPS, r.last_ofmaps);
    sim_ctrl::output(ZVP_CNN_FC_OUT, r.fc_out);
    sim_ctrl::output(ZVP_CNN_PROB, r.prob);
    const double t[3] = {r.t_fc_neon_s, r.t_fc_other_s, r.t_fc_plain_s};
    sim_ctrl::output(ZVP_CNN_FC_TIMES, t, sizeof t);
    sim_ctrl::output(ZVP_CNN_FC_MISMATCH, &r.fc_mismatch, sizeof r.fc_mismatch);
  } catch (const std::exception& e) {
    sim_ctrl::error(e.what());
    return 1;
  }
  return 0;
}
