// Stream layouts and layer runner of the reconfigurable CNN accelerator (thesis section 5.4.1).
#include "ip/cnn_reconf/cnn_reconf_layout.h"

#include <algorithm>
#include <random>

namespace zvp {
namespace cnn_reconf {

uint64_t ifmap_frame_beats(const CnnReconfLayer& l, const CnnReconfConfig& c) {
  const uint64_t ppb = 8 / l.tm(c);
  return (uint64_t{l.h} * l.w + ppb - 1) / ppb;
}

AxisBeat ifmap_beat(const std::vector<uint8_t>& maps, const CnnReconfLayer& l,
                    const CnnReconfConfig& c, unsigned mg, uint64_t q) {
  const unsigned tm = l.tm(c), ppb = 8 / tm;
  const uint64_t hw = uint64_t{l.h} * l.w;
  // Ifmaps mg*T_M .. of the group that exist (the others are sent as zeros).
  const unsigned j0 = mg * tm, mv = j0 < l.m ? std::min(tm, l.m - j0) : 0u;
  const uint8_t* plane = maps.data() + j0 * hw;
  AxisBeat b;
  b.keep = 0;
  uint64_t pos = q * ppb;
  for (unsigned p = 0; p < ppb && pos < hw; ++p, ++pos) {
    for (unsigned m = 0; m < mv; ++m) b.data[0] |= uint64_t{plane[m * hw + pos]} << (8 * (p * tm + m));
    b.keep |= ((1ull << tm) - 1) << (p * tm);
  }
  b.last = (q + 1) * ppb >= hw;  // q + 1 == ifmap_frame_beats
  b.dest = static_cast<uint8_t>(mg);
  return b;
}

unsigned kernel_step_beats(const CnnReconfLayer& l, const CnnReconfConfig& c) {
  return (c.t_n * l.tm(c) * l.k * l.k + 7) / 8;
}

AxisBeat kernel_beat(const std::vector<int8_t>& kern, const CnnReconfLayer& l,
                     const CnnReconfConfig& c, unsigned mg, unsigned ng, unsigned q) {
  const unsigned t_n = c.t_n, tm = l.tm(c), kk = l.k * l.k, len = tm * kk, block = t_n * len;
  unsigned tm_log = 0;  // T_M is 1, 2, 4 or 8
  while ((1u << tm_log) < tm) ++tm_log;
  AxisBeat b;
  b.keep = 0;
  // Byte q*8 + i of the block is ofmap n, (s, t) = st, ifmap m: n and rem = st*T_M + m step on.
  unsigned n = q * 8 / len, rem = q * 8 % len;
  if (tm == 8) {  // the beat is the eight ifmaps of one (n, s, t): the coefficients K*K apart
    const unsigned j0 = mg * tm, mv = j0 < l.m ? std::min(tm, l.m - j0) : 0u;
    const int8_t* src = kern.data() + (static_cast<size_t>(ng * t_n + n) * l.m + j0) * kk + (rem >> tm_log);
    for (unsigned m = 0; m < mv; ++m) b.data[0] |= uint64_t{static_cast<uint8_t>(src[m * kk])} << (8 * m);
    b.keep = 0xFF;
    b.last = q + 1 == (block + 7) / 8;
    return b;
  }
  for (unsigned i = 0; i < 8 && q * 8 + i < block; ++i) {
    const unsigned st = rem >> tm_log, m = rem & (tm - 1);
    const unsigned o = ng * t_n + n, j = mg * tm + m;
    const int8_t v = j < l.m ? kern[(static_cast<size_t>(o) * l.m + j) * kk + st] : int8_t{0};
    b.data[0] |= uint64_t{static_cast<uint8_t>(v)} << (8 * i);
    b.keep |= 1ull << i;
    if (++rem == len) rem = 0, ++n;
  }
  b.last = q + 1 == kernel_step_beats(l, c);
  return b;
}

std::vector<uint8_t> decode_ofmaps(const std::vector<AxisBeat>& beats, const CnnReconfLayer& l,
                                   const CnnReconfConfig& c) {
  const unsigned t_n = c.t_n;
  const size_t plane = static_cast<size_t>(l.out_h()) * l.out_w();
  std::vector<uint8_t> out(plane * l.n, 0);
  for (size_t i = 0; i < beats.size(); ++i) {
    const size_t ng = i / plane, pos = i % plane;
    for (unsigned n = 0; n < t_n; ++n) {
      const size_t o = ng * t_n + n;
      if (o < l.n) out[o * plane + pos] = static_cast<uint8_t>(beats[i].data[0] >> (8 * n));
    }
  }
  return out;
}

LayerStreamer::LayerStreamer(AxisFifo& ifmap, AxisFifo& kernel, const CnnReconfLayer& l,
                             const CnnReconfConfig& c, const std::vector<uint8_t>& maps,
                             const std::vector<int8_t>& kern, unsigned in_interval,
                             uint64_t in_start, unsigned k_interval, uint64_t k_start)
    : in_(ifmap),
      kin_(kernel),
      l_(l),
      c_(c),
      mgs_(l.m_groups(c)),
      steps_(l.steps(c)),
      kbeats_(kernel_step_beats(l, c)),
      fbeats_(ifmap_frame_beats(l, c)),
      maps_(maps),
      kern_(kern),
      in_interval_(in_interval),
      k_interval_(k_interval),
      in_start_(in_start),
      k_start_(k_start) {
  iwords_.resize(mgs_ * fbeats_);
  for (unsigned mg = 0; mg < mgs_; ++mg)
    for (uint64_t q = 0; q < fbeats_; ++q) iwords_[mg * fbeats_ + q] = ifmap_beat(maps_, l_, c_, mg, q).data[0];
  keep_full_ = ifmap_beat(maps_, l_, c_, 0, 0).keep;
  keep_end_ = ifmap_beat(maps_, l_, c_, 0, fbeats_ - 1).keep;
}

void LayerStreamer::tick(uint64_t cycle) {
  if (!ifmap_done() && cycle >= in_start_ && cycle >= in_next_ && in_.can_push()) {
    AxisBeat& b = in_.push_slot();  // = ifmap_beat(maps_, l_, c_, img_, iq_), every field set
    b.data = {};
    b.data[0] = iwords_[img_ * fbeats_ + iq_];
    b.last = iq_ + 1 == fbeats_;
    b.keep = b.last ? keep_end_ : keep_full_;
    b.user = 0;
    b.id = 0;
    b.dest = static_cast<uint8_t>(img_);
    if (first_ifmap_cycle == kNever) first_ifmap_cycle = cycle;
    last_ifmap_cycle = cycle;
    ++ifmap_beats_sent;
    in_next_ = cycle + in_interval_;
    if (++iq_ == fbeats_) {
      iq_ = 0;
      ++is_;
      if (++img_ == mgs_) img_ = 0;
    }
  }
  if (!kernel_done() && cycle >= k_start_ && cycle >= k_next_ && kin_.can_push()) {
    kin_.push_slot() = kernel_beat(kern_, l_, c_, kmg_, kng_, kq_);
    k_next_ = cycle + k_interval_;
    if (++kq_ == kbeats_) {
      kq_ = 0;
      ++ks_;
      if (++kmg_ == mgs_) kmg_ = 0, ++kng_;
    }
  }
}

namespace {
// Counts the ofmap beats (and keeps them when asked) at full rate.
class CountingSink final : public Tickable {
 public:
  CountingSink(AxisFifo& in, bool keep) : in_(in), keep_(keep) {}
  void tick(uint64_t) override {
    if (!in_.can_pop()) {
      in_.note_starve();
      return;
    }
    const AxisBeat& b = in_.pop_ref();
    ++count;
    if (keep_) beats.push_back(b);
  }
  uint64_t count = 0;
  std::vector<AxisBeat> beats;

 private:
  AxisFifo& in_;
  bool keep_;
};
}  // namespace

LayerRun run_layer(const CnnReconfConfig& cfg, const CnnReconfLayer& l,
                   const std::vector<uint8_t>& maps_in, const std::vector<int8_t>& kern_in,
                   bool keep_output) {
  l.validate(cfg);
  std::vector<uint8_t> maps_own;
  std::vector<int8_t> kern_own;
  if (maps_in.empty() || kern_in.empty()) {
    std::mt19937 rng(l.m * 131 + l.n * 7 + l.k);
    maps_own.resize(static_cast<size_t>(l.m) * l.h * l.w);
    for (auto& x : maps_own) x = static_cast<uint8_t>(rng());
    kern_own.resize(static_cast<size_t>(l.n) * l.m * l.k * l.k);
    for (auto& x : kern_own) x = static_cast<int8_t>(rng());
  }
  const std::vector<uint8_t>& maps = maps_in.empty() ? maps_own : maps_in;
  const std::vector<int8_t>& kern = kern_in.empty() ? kern_own : kern_in;
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis_ifmap", 8, 4);
  AxisFifo& kin = eng.make_fifo("s_axis_kernel", 8, 4);
  AxisFifo& out = eng.make_fifo("m_axis_ofmap", cfg.t_n, 4);
  CnnReconfCore core(cfg, in, kin, out);
  LayerStreamer src(in, kin, l, cfg, maps, kern);
  CountingSink sink(out, keep_output);
  eng.add(&src);
  eng.add(&core);
  eng.add(&sink);
  core.start(l);
  const uint64_t expect = uint64_t{l.out_h()} * l.out_w() * (l.n / cfg.t_n);
  LayerRun run;
  run.cycles = eng.run_until([&] { return sink.count == expect && core.done(); });
  run.busy_cycles = core.busy_cycles;
  run.shift_cycles = core.shift_cycles;
  run.hold_cycles = core.hold_cycles;
  run.in_starve_cycles = core.in_starve_cycles;
  run.kernel_wait_cycles = core.kernel_wait_cycles;
  run.drain_cycles = core.drain_cycles;
  if (keep_output) run.ofmaps = decode_ofmaps(sink.beats, l, cfg);
  return run;
}

}  // namespace cnn_reconf
}  // namespace zvp
