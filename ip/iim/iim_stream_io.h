// Stream ends for the standalone integral-image accelerator (Table 3.4 setting): the beats of a
// frame in the s_axis format of IimCore (two pixels of four rows per 64-bit beat, TLAST per row,
// TUSER[0] on the first beat), for a VectorSource in the accelerator's clock domain, and a sink
// per output stream that accepts one beat per `interval` cycles and stores the values in an IIM
// buffer (a cycle-stepped Tickable).
#pragma once
#include <cstdint>
#include <vector>

#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {

// Beats of one m x n frame in IimCore's input format (what the AXIS combiner produces).
inline std::vector<AxisBeat> iim_input_beats(const std::vector<uint8_t>& img, uint32_t m, uint32_t n) {
  std::vector<AxisBeat> v;
  v.reserve(size_t(m) * n / 8);
  for (uint32_t k = 0; k < n / 4; ++k)
    for (uint32_t j = 0; j < m / 2; ++j) {
      AxisBeat b;
      for (unsigned r = 0; r < 4; ++r) {
        const size_t row = size_t(4 * k + r) * m;
        b.data[0] |= uint64_t(img[row + 2 * j]) << (16 * r);
        b.data[0] |= uint64_t(img[row + 2 * j + 1]) << (16 * r + 8);
      }
      b.keep = 0xFF;
      b.last = j + 1 == m / 2;
      b.user = (k == 0 && j == 0) ? 1u : 0u;
      v.push_back(b);
    }
  return v;
}

// Drains m_axis[r] (rows 4k+r) of `frames` frames into dst (m x n, row-major, 32-bit values;
// later frames overwrite earlier ones).
class IimRowSink final : public Tickable {
 public:
  IimRowSink(AxisFifo& in, unsigned r, uint32_t m, uint32_t n, std::vector<uint32_t>& dst,
             unsigned frames = 1, unsigned interval = 1)
      : in_(in), r_(r), m_(m), n_(n), frames_(frames), dst_(dst), interval_(interval ? interval : 1) {}
  void tick(uint64_t cycle) override {
    if (cycle < next_ || done()) return;
    AxisBeat b;
    if (!in_.try_pop(b)) return;
    next_ = cycle + interval_;
    const uint32_t half = m_ / 2;
    const uint64_t per_frame = uint64_t(m_) * n_ / 8, b_in = beats_ % per_frame;
    const uint64_t row = 4ull * (b_in / half) + r_, j = b_in % half;
    dst_[row * m_ + 2 * j] = static_cast<uint32_t>(b.data[0]);
    dst_[row * m_ + 2 * j + 1] = static_cast<uint32_t>(b.data[0] >> 32);
    if (b.last != (j + 1 == half)) ++tlast_errors;
    if ((b.user & 1u) != (b_in == 0 ? 1u : 0u)) ++tuser_errors;
    ++beats_;
    last_cycle = cycle;
  }
  bool idle() const override { return done(); }
  bool done() const { return beats_ >= uint64_t(frames_) * m_ * n_ / 8; }
  uint64_t beats() const { return beats_; }
  uint64_t tlast_errors = 0, tuser_errors = 0, last_cycle = 0;

 private:
  AxisFifo& in_;
  unsigned r_;
  uint32_t m_, n_;
  unsigned frames_;
  std::vector<uint32_t>& dst_;
  unsigned interval_;
  uint64_t beats_ = 0, next_ = 0;
};

}  // namespace zvp
