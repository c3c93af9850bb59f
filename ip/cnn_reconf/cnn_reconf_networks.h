// The CONV layers of the two networks the reconfigurable accelerator was run on (thesis section
// 5.4.2): VGG-16 (only 3x3 kernels) and VGG-S (7x7, 5x5 and 3x3 kernels). Data only.
#pragma once
#include <cstdint>
#include <vector>

#include "ip/cnn_reconf/cnn_reconf_core.h"

namespace zvp {
namespace cnn_reconf {

enum class NetPool : uint8_t {
  kNone,
  kMax2x2,    // 2x2 stride 2: done by the accelerator after ReLU
  kMax3x3s3,  // 3x3 stride 3 (VGG-S): not a mode of the accelerator's pooling; done outside
};

struct NetLayer {
  const char* name;
  unsigned m, n, h, w, k, stride, pad;
  NetPool pool;
  uint64_t macs() const {
    const uint64_t ho = (h + 2 * pad - k) / stride + 1, wo = (w + 2 * pad - k) / stride + 1;
    return uint64_t{m} * n * k * k * ho * wo;
  }
};

// VGG-16: K. Simonyan, A. Zisserman, "Very deep convolutional networks for large-scale image
// recognition", ICLR 2015, configuration D. Input 224x224x3; every CONV 3x3, stride 1, pad 1;
// 2x2 max pooling after conv1_2, conv2_2, conv3_3, conv4_3, conv5_3.
inline const std::vector<NetLayer>& vgg16() {
  static const std::vector<NetLayer> t = {
      {"conv1_1", 3, 64, 224, 224, 3, 1, 1, NetPool::kNone},
      {"conv1_2", 64, 64, 224, 224, 3, 1, 1, NetPool::kMax2x2},
      {"conv2_1", 64, 128, 112, 112, 3, 1, 1, NetPool::kNone},
      {"conv2_2", 128, 128, 112, 112, 3, 1, 1, NetPool::kMax2x2},
      {"conv3_1", 128, 256, 56, 56, 3, 1, 1, NetPool::kNone},
      {"conv3_2", 256, 256, 56, 56, 3, 1, 1, NetPool::kNone},
      {"conv3_3", 256, 256, 56, 56, 3, 1, 1, NetPool::kMax2x2},
      {"conv4_1", 256, 512, 28, 28, 3, 1, 1, NetPool::kNone},
      {"conv4_2", 512, 512, 28, 28, 3, 1, 1, NetPool::kNone},
      {"conv4_3", 512, 512, 28, 28, 3, 1, 1, NetPool::kMax2x2},
      {"conv5_1", 512, 512, 14, 14, 3, 1, 1, NetPool::kNone},
      {"conv5_2", 512, 512, 14, 14, 3, 1, 1, NetPool::kNone},
      {"conv5_3", 512, 512, 14, 14, 3, 1, 1, NetPool::kMax2x2},
  };
  return t;
}

// VGG-S ("CNN-S"): K. Chatfield, K. Simonyan, A. Vedaldi, A. Zisserman, "Return of the devil in
// the details: delving deep into convolutional nets", BMVC 2014, Table 1. Input 224x224x3.
//   conv1 96x7x7 stride 2 pad 0 (-> 109x109), LRN, 3x3 max pool stride 3
//   conv2 256x5x5 stride 1 pad 1, LRN, 2x2 max pool stride 2
//   conv3, conv4, conv5 512x3x3 stride 1 pad 1; 3x3 max pool stride 3 after conv5 (-> 6x6x512)
// The ifmap sizes after the pools (37 and 18) are those of the released model, whose pooling
// keeps a partial last window (ceil). LRN is not part of the accelerator.
inline const std::vector<NetLayer>& vgg_s() {
  static const std::vector<NetLayer> t = {
      {"conv1", 3, 96, 224, 224, 7, 2, 0, NetPool::kMax3x3s3},
      {"conv2", 96, 256, 37, 37, 5, 1, 1, NetPool::kMax2x2},
      {"conv3", 256, 512, 18, 18, 3, 1, 1, NetPool::kNone},
      {"conv4", 512, 512, 18, 18, 3, 1, 1, NetPool::kNone},
      {"conv5", 512, 512, 18, 18, 3, 1, 1, NetPool::kMax3x3s3},
  };
  return t;
}

// The accelerator layer for a network layer (the 3x3/3 pools are left to software).
inline CnnReconfLayer accel_layer(const NetLayer& n, unsigned shift = 8) {
  CnnReconfLayer l;
  l.m = n.m;
  l.n = n.n;
  l.h = n.h;
  l.w = n.w;
  l.k = n.k;
  l.stride = n.stride;
  l.pad = n.pad;
  l.pool = n.pool == NetPool::kMax2x2;
  l.shift = shift;
  return l;
}

}  // namespace cnn_reconf
}  // namespace zvp
