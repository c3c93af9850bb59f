// Plain C++ emulation of the ARM NEON intrinsics used by the FC-layer kernel of thesis
// Figure 5.11 (section 5.2.4), with the exact lane semantics of the instructions:
//  - vmull_s8: signed 8x8 -> 16-bit products, exact (-128 * -128 = 16384 fits int16);
//  - vaddw_s16, vpadalq_s16, vaddq_s32, vpadd_s32: 32-bit lanes wrap modulo 2^32;
//  - vmlal_s8, vaddq_s16: 16-bit lanes wrap modulo 2^16;
//  - vqaddq_s16: 16-bit lanes saturate to [-32768, 32767].
// The types are lane arrays; they live in namespace zvp::neon so they never collide with
// <arm_neon.h>. Instruction counting is done by the kernels that call these, not here.
#pragma once
#include <cstdint>
#include <cstring>

namespace zvp::neon {

struct int8x8_t {
  int8_t v[8];
};
struct int16x4_t {
  int16_t v[4];
};
struct int16x8_t {
  int16_t v[8];
};
struct int32x2_t {
  int32_t v[2];
};
struct int32x4_t {
  int32_t v[4];
};
struct float32x4_t {
  float v[4];
};

// Two's-complement wrap of the low 16 / 32 bits (what the lane adders do).
inline int16_t wrap16(int32_t x) { return static_cast<int16_t>(static_cast<uint16_t>(x)); }
inline int32_t wrap32(int64_t x) { return static_cast<int32_t>(static_cast<uint32_t>(x)); }

// vld1.8 {d}, [p]: 8 bytes, any alignment.
inline int8x8_t vld1_s8(const int8_t* p) {
  int8x8_t r;
  std::memcpy(r.v, p, 8);
  return r;
}
// vreinterpret_s8_s64 of a 64-bit word read with Xil_In64 (little endian: byte 0 is lane 0).
inline int8x8_t vreinterpret_s8_u64(uint64_t x) {
  int8x8_t r;
  for (int i = 0; i < 8; ++i) r.v[i] = static_cast<int8_t>(static_cast<uint8_t>(x >> (8 * i)));
  return r;
}
inline int32x4_t vdupq_n_s32(int32_t x) { return {{x, x, x, x}}; }

inline int16x8_t vmull_s8(int8x8_t a, int8x8_t b) {
  int16x8_t r;
  for (int i = 0; i < 8; ++i) r.v[i] = static_cast<int16_t>(int16_t{a.v[i]} * int16_t{b.v[i]});
  return r;
}
inline int16x8_t vmlal_s8(int16x8_t acc, int8x8_t a, int8x8_t b) {
  for (int i = 0; i < 8; ++i) acc.v[i] = wrap16(acc.v[i] + int32_t{a.v[i]} * int32_t{b.v[i]});
  return acc;
}
inline int16x8_t vaddq_s16(int16x8_t a, int16x8_t b) {
  for (int i = 0; i < 8; ++i) a.v[i] = wrap16(int32_t{a.v[i]} + int32_t{b.v[i]});
  return a;
}
inline int16x8_t vqaddq_s16(int16x8_t a, int16x8_t b) {
  for (int i = 0; i < 8; ++i) {
    const int32_t s = int32_t{a.v[i]} + int32_t{b.v[i]};
    a.v[i] = static_cast<int16_t>(s > 32767 ? 32767 : (s < -32768 ? -32768 : s));
  }
  return a;
}
// The high / low D halves of a Q register: register aliases, no instruction on the core.
inline int16x4_t vget_high_s16(int16x8_t a) { return {{a.v[4], a.v[5], a.v[6], a.v[7]}}; }
inline int16x4_t vget_low_s16(int16x8_t a) { return {{a.v[0], a.v[1], a.v[2], a.v[3]}}; }

inline int32x4_t vaddw_s16(int32x4_t a, int16x4_t b) {
  for (int i = 0; i < 4; ++i) a.v[i] = wrap32(int64_t{a.v[i]} + int64_t{b.v[i]});
  return a;
}
// vpadal.s16 q, q: each 32-bit lane accumulates the sum of one adjacent pair of 16-bit lanes.
inline int32x4_t vpadalq_s16(int32x4_t a, int16x8_t b) {
  for (int i = 0; i < 4; ++i)
    a.v[i] = wrap32(int64_t{a.v[i]} + int64_t{b.v[2 * i]} + int64_t{b.v[2 * i + 1]});
  return a;
}
inline int32x4_t vaddq_s32(int32x4_t a, int32x4_t b) {
  for (int i = 0; i < 4; ++i) a.v[i] = wrap32(int64_t{a.v[i]} + int64_t{b.v[i]});
  return a;
}
inline int32x2_t vget_low_s32(int32x4_t a) { return {{a.v[0], a.v[1]}}; }
inline int32x2_t vget_high_s32(int32x4_t a) { return {{a.v[2], a.v[3]}}; }
inline int32x2_t vpadd_s32(int32x2_t a, int32x2_t b) {
  return {{wrap32(int64_t{a.v[0]} + a.v[1]), wrap32(int64_t{b.v[0]} + b.v[1])}};
}
inline int32_t vgetq_lane_s32(int32x4_t a, int lane) { return a.v[lane]; }
inline int32_t vget_lane_s32(int32x2_t a, int lane) { return a.v[lane]; }

inline float32x4_t vld1q_f32(const float* p) {
  float32x4_t r;
  std::memcpy(r.v, p, sizeof r.v);
  return r;
}
inline void vst1q_f32(float* p, float32x4_t a) { std::memcpy(p, a.v, sizeof a.v); }
inline float vgetq_lane_f32(float32x4_t a, int lane) { return a.v[lane]; }

inline float32x4_t vaddq_f32(float32x4_t a, float32x4_t b) {
  for (int i = 0; i < 4; ++i) a.v[i] += b.v[i];
  return a;
}
inline float32x4_t vmulq_n_f32(float32x4_t a, float s) {
  for (int i = 0; i < 4; ++i) a.v[i] *= s;
  return a;
}

}  // namespace zvp::neon
