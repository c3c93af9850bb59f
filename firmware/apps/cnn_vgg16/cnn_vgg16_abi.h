/* What the ARM build of the SIMD CNN system's firmware (cnn_vgg16_arm.cpp: cnn_vgg16_app of
 * cnn_vgg16_app.h) and its scenario exchange: the run's parameters in `zvp_cnn_vgg16_params`,
 * written into the program before it starts (the input maps, the kernels and the FC weights are
 * in DDR already, at the addresses given); the design's parameter table as the
 * simulator-control input ZVP_SIM_INPUT_XPARAMS; the results as the outputs below
 * (platform/ps7/sim_ctrl.h). Layer i's start and end are the marks 2i and 2i + 1. C layout,
 * 32-bit ARM. */
#ifndef ZVP_CNN_VGG16_ABI_H
#define ZVP_CNN_VGG16_ABI_H
#include <stdint.h>

#define ZVP_CNN_NAME_CHARS 32U
#define ZVP_CNN_MAX_DMAS 16U
#define ZVP_CNN_MAX_LAYERS 32U
#define ZVP_CNN_MAX_FC 8U

struct zvp_cnn_conv_layer {
  char name[ZVP_CNN_NAME_CHARS];
  uint32_t m, n, h, w, k, pool, shift;
  uint32_t kern_addr, kern_bytes; /* its kernel blocks in DDR */
};

struct zvp_cnn_fc_layer {
  uint32_t inputs, outputs, quant_shift, input_in_dram;
  uint32_t weights; /* outputs x inputs int8 in DDR */
};

struct zvp_cnn_vgg16_params {
  char dma[ZVP_CNN_MAX_DMAS][ZVP_CNN_NAME_CHARS], kernel_dma[ZVP_CNN_NAME_CHARS], cnn[ZVP_CNN_NAME_CHARS];
  uint32_t dmas, t_m, t_n;
  uint32_t buf[2][ZVP_CNN_MAX_DMAS]; /* the two feature-map buffers' regions */
  uint32_t layers;
  struct zvp_cnn_conv_layer layer[ZVP_CNN_MAX_LAYERS];
  uint32_t ps_pool, fc_layers;
  struct zvp_cnn_fc_layer fc[ZVP_CNN_MAX_FC];
  uint32_t fc_kernel; /* 0: Figure 5.11, 1: GEMV */
  uint32_t fc_plain, softmax_nf;
};

/* Outputs: per layer one LayerRun (cnn_vgg16_app.h); the last ofmaps (uint8); the last FC
 * layer's outputs (int8) and their softmax (float); double t_fc_neon, t_fc_other, t_fc_plain;
 * uint64_t fc_mismatch. */
enum {
  ZVP_CNN_LAYER_RUN, ZVP_CNN_LAST_OFMAPS, ZVP_CNN_FC_OUT, ZVP_CNN_PROB, ZVP_CNN_FC_TIMES, ZVP_CNN_FC_MISMATCH
};

#endif
