// The CNN the SIMD accelerator system runs (thesis section 5.3.2): the VGG-16 layer table
// (13 CONV 3x3 layers, 5 of them followed by 2x2 max pooling; 3 FC layers + softmax on the PS),
// a deterministic seeded int8 weight generator and a loader for a binary weight file.
//
// Weight file format (little endian), ".zvpw":
//   offset 0   8 bytes  magic "ZVPCNNW1"
//   offset 8   u32      L, the number of CONV layers
//   then L records:     u32 M, u32 N, u32 K, u32 SHIFT, then N*M*K*K int8 coefficients in
//                       [n][m][s][t] order (C_m^n(s,t) of Table 5.1)
// The file must hold exactly the layers of the network being run (M, N and K must match);
// SHIFT replaces the layer's quantization shift.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace zvp {
namespace fw {
namespace cnn {

struct ConvLayer {
  std::string name;
  unsigned m = 0, n = 0, h = 0, w = 0, k = 3;
  bool pool = false;   // 2x2 max pooling after ReLU & Quantization
  unsigned shift = 8;  // quantization shift of Figure 5.9
  uint64_t macs() const { return uint64_t{h} * w * m * n * k * k; }
  unsigned ho() const { return pool ? h / 2 : h; }
  unsigned wo() const { return pool ? w / 2 : w; }
};

// Quantization shift of a synthetic layer: the sum of K*K*M products of uint8 values and
// weights uniform in [-16, 15] grows about as sqrt(K*K*M) * 2^10; the shift keeps typical
// outputs inside 8 bits (a property of the synthetic weights, not of the hardware).
inline unsigned default_shift(unsigned m, unsigned k) {
  unsigned lg = 0;
  while ((1u << lg) < k * k * m) ++lg;
  return 5 + (lg + 1) / 2;
}

// VGG-16 [Simonyan & Zisserman]: input 224x224x3 (M = 3, padded to T_M by the accelerator).
inline std::vector<ConvLayer> vgg16_conv_layers() {
  struct S {
    const char* name;
    unsigned m, n, hw;
    bool pool;
  };
  const S t[] = {{"conv1_1", 3, 64, 224, false},   {"conv1_2", 64, 64, 224, true},
                 {"conv2_1", 64, 128, 112, false}, {"conv2_2", 128, 128, 112, true},
                 {"conv3_1", 128, 256, 56, false}, {"conv3_2", 256, 256, 56, false},
                 {"conv3_3", 256, 256, 56, true},  {"conv4_1", 256, 512, 28, false},
                 {"conv4_2", 512, 512, 28, false}, {"conv4_3", 512, 512, 28, true},
                 {"conv5_1", 512, 512, 14, false}, {"conv5_2", 512, 512, 14, false},
                 {"conv5_3", 512, 512, 14, true}};
  std::vector<ConvLayer> v;
  for (const S& s : t) {
    ConvLayer l;
    l.name = s.name, l.m = s.m, l.n = s.n, l.h = l.w = s.hw, l.pool = s.pool;
    l.shift = default_shift(l.m, l.k);
    v.push_back(l);
  }
  return v;
}

// splitmix64: the deterministic generator of weights and inputs.
class SeededGen {
 public:
  explicit SeededGen(uint64_t seed) : s_(seed) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Fills n int8 values uniform in [-16, 15].
  void weights(int8_t* p, size_t n) {
    for (size_t i = 0; i < n; i += 8) {
      uint64_t r = next();
      for (size_t j = 0; j < 8 && i + j < n; ++j, r >>= 8)
        p[i + j] = static_cast<int8_t>(static_cast<int>(r & 31) - 16);
    }
  }
  void bytes(uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; i += 8) {
      uint64_t r = next();
      for (size_t j = 0; j < 8 && i + j < n; ++j, r >>= 8) p[i + j] = static_cast<uint8_t>(r);
    }
  }

 private:
  uint64_t s_;
};

// Weights of CONV layer i, [n][m][s][t], from seed (layer i uses its own stream).
inline std::vector<int8_t> generate_conv_weights(const ConvLayer& l, uint64_t seed, unsigned i) {
  std::vector<int8_t> w(size_t{l.n} * l.m * l.k * l.k);
  SeededGen g(seed * 1000003ull + i + 1);
  g.weights(w.data(), w.size());
  return w;
}

class WeightFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr char kWeightMagic[8] = {'Z', 'V', 'P', 'C', 'N', 'N', 'W', '1'};

// Writes the weights of `layers` in the format above.
inline void write_weight_file(const std::string& path, const std::vector<ConvLayer>& layers,
                              const std::vector<std::vector<int8_t>>& w) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw WeightFileError("weight file '" + path + "': cannot be created");
  auto u32 = [&](uint32_t v) {
    uint8_t b[4] = {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
    std::fwrite(b, 1, 4, f);
  };
  std::fwrite(kWeightMagic, 1, 8, f);
  u32(static_cast<uint32_t>(layers.size()));
  for (size_t i = 0; i < layers.size(); ++i) {
    u32(layers[i].m), u32(layers[i].n), u32(layers[i].k), u32(layers[i].shift);
    std::fwrite(w[i].data(), 1, w[i].size(), f);
  }
  std::fclose(f);
}

// Reads a weight file for `layers` (their M, N, K must match; SHIFT is taken from the file).
// Throws WeightFileError naming the file, the field, its value and what is accepted.
inline std::vector<std::vector<int8_t>> load_weight_file(const std::string& path,
                                                         std::vector<ConvLayer>& layers) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw WeightFileError("weight file '" + path + "': cannot be opened");
  std::vector<uint8_t> d;
  uint8_t buf[65536];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) d.insert(d.end(), buf, buf + got);
  std::fclose(f);
  size_t pos = 0;
  auto fail = [&](const std::string& what) -> WeightFileError {
    return WeightFileError("weight file '" + path + "': " + what);
  };
  auto u32 = [&](const std::string& field) {
    if (pos + 4 > d.size())
      throw fail("truncated at byte " + std::to_string(pos) + " reading " + field);
    const uint32_t v = uint32_t{d[pos]} | uint32_t{d[pos + 1]} << 8 | uint32_t{d[pos + 2]} << 16 |
                       uint32_t{d[pos + 3]} << 24;
    pos += 4;
    return v;
  };
  if (d.size() < 8 || std::memcmp(d.data(), kWeightMagic, 8) != 0)
    throw fail("magic is not \"ZVPCNNW1\" (accepted: the format of firmware/cnn/cnn_net.h)");
  pos = 8;
  const uint32_t nl = u32("layer count");
  if (nl != layers.size())
    throw fail("layer count = " + std::to_string(nl) + ", accepted " +
               std::to_string(layers.size()) + " (the CONV layers of the network)");
  std::vector<std::vector<int8_t>> w(nl);
  for (uint32_t i = 0; i < nl; ++i) {
    ConvLayer& l = layers[i];
    const std::string li = "layer " + std::to_string(i) + " ";
    const uint32_t m = u32(li + "M"), n = u32(li + "N"), k = u32(li + "K"), sh = u32(li + "SHIFT");
    if (m != l.m) throw fail(li + "M = " + std::to_string(m) + ", accepted " + std::to_string(l.m));
    if (n != l.n) throw fail(li + "N = " + std::to_string(n) + ", accepted " + std::to_string(l.n));
    if (k != l.k) throw fail(li + "K = " + std::to_string(k) + ", accepted " + std::to_string(l.k));
    if (sh > 31) throw fail(li + "SHIFT = " + std::to_string(sh) + ", accepted 0..31");
    const size_t cnt = size_t{n} * m * k * k;
    if (pos + cnt > d.size())
      throw fail(li + "coefficients truncated: " + std::to_string(d.size() - pos) + " bytes left, " +
                 std::to_string(cnt) + " needed");
    w[i].assign(reinterpret_cast<const int8_t*>(d.data() + pos),
                reinterpret_cast<const int8_t*>(d.data() + pos + cnt));
    pos += cnt;
    l.shift = sh;
  }
  if (pos != d.size())
    throw fail(std::to_string(d.size() - pos) + " trailing bytes after the last layer, accepted 0");
  return w;
}

}  // namespace cnn
}  // namespace fw
}  // namespace zvp
