// AXI4-Stream combiner, broadcaster and data-width converter (see axis_infra_core.h).
#include "ip/axis_infra/axis_infra_core.h"

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

namespace {
uint64_t keep_mask(unsigned n) { return n >= 64 ? ~0ull : ((1ull << n) - 1); }
}  // namespace

void axis_copy_bytes(const AxisBeat& s, unsigned from, AxisBeat& d, unsigned to, unsigned n) {
  for (unsigned i = 0; i < n; ++i) {
    const unsigned a = from + i, b = to + i;
    const uint64_t byte = (s.data[a / 8] >> (8 * (a % 8))) & 0xFF;
    d.data[b / 8] = (d.data[b / 8] & ~(0xFFull << (8 * (b % 8)))) | (byte << (8 * (b % 8)));
  }
}

AxisCombiner::AxisCombiner(std::vector<AxisFifo*> in, AxisFifo* out, unsigned user_bits)
    : in_(std::move(in)), out_(out), user_bits_(user_bits) {
  if (in_.empty() || !out_) throw std::invalid_argument("axis_combiner: inputs and output needed");
  w_ = in_[0]->width_bytes();
  for (AxisFifo* f : in_)
    if (!f || f->width_bytes() != w_)
      throw std::invalid_argument("axis_combiner: every input must be " + std::to_string(w_) +
                                  " bytes wide");
  if (w_ * in_.size() != out_->width_bytes())
    throw std::invalid_argument("axis_combiner: output width " +
                                std::to_string(out_->width_bytes()) + " bytes, accepted " +
                                std::to_string(w_ * in_.size()) + " (inputs x input width)");
  if (user_bits_ * in_.size() > 32)
    throw std::invalid_argument("axis_combiner: user_bits = " + std::to_string(user_bits_) +
                                ", accepted user_bits x inputs <= 32");
}

void AxisCombiner::tick(uint64_t) {
  bool all = true, any = false;
  for (AxisFifo* f : in_) {
    all = all && f->can_pop();
    any = any || f->can_pop();
  }
  if (!all) {
    if (any) ++wait_cycles;  // some inputs wait for the slowest
    return;
  }
  if (!out_->can_push()) {
    ++stall_cycles;
    AxisBeat dummy;
    out_->try_push(dummy);  // lets the output count the stall: it is full, nothing is pushed
    return;
  }
  AxisBeat o;
  o.data.fill(0);
  o.keep = 0;
  o.user = 0;
  for (size_t k = 0; k < in_.size(); ++k) {
    AxisBeat b;
    in_[k]->try_pop(b);
    axis_copy_bytes(b, 0, o, static_cast<unsigned>(k * w_), w_);
    o.keep |= (b.keep & keep_mask(w_)) << (k * w_);
    o.user |= (b.user & static_cast<uint32_t>(keep_mask(user_bits_))) << (k * user_bits_);
    if (k == 0)
      o.last = b.last;
    else if (b.last != o.last)
      ++tlast_mismatch;
  }
  out_->try_push(o);
  ++beats;
}

bool AxisCombiner::idle() const {
  for (AxisFifo* f : in_)
    if (f->occupancy()) return false;
  return true;
}

void AxisCombiner::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".beats", &beats, "beats", "output beats");
  reg.counter(p + ".wait_cycles", &wait_cycles, "cycles", "some inputs had a beat, not all");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles", "all inputs ready, output full");
  reg.counter(p + ".tlast_mismatch", &tlast_mismatch, "beats", "inputs disagreed on TLAST");
}

AxisBroadcaster::AxisBroadcaster(AxisFifo* in, std::vector<AxisFifo*> out,
                                 std::vector<unsigned> offsets)
    : in_(in), out_(std::move(out)), off_(std::move(offsets)) {
  if (!in_ || out_.empty())
    throw std::invalid_argument("axis_broadcaster: input and outputs needed");
  if (off_.empty()) off_.assign(out_.size(), 0);
  if (off_.size() != out_.size())
    throw std::invalid_argument("axis_broadcaster: one offset per output");
  for (size_t k = 0; k < out_.size(); ++k)
    if (!out_[k] || off_[k] + out_[k]->width_bytes() > in_->width_bytes())
      throw std::invalid_argument("axis_broadcaster: output " + std::to_string(k) +
                                  " slice at byte " + std::to_string(off_[k]) +
                                  " runs past the input's " + std::to_string(in_->width_bytes()) +
                                  " bytes");
}

void AxisBroadcaster::tick(uint64_t) {
  if (!in_->can_pop()) return;
  for (AxisFifo* o : out_)
    if (!o->can_push()) {
      ++stall_cycles;
      return;
    }
  AxisBeat b;
  in_->try_pop(b);
  for (size_t k = 0; k < out_.size(); ++k) {
    const unsigned w = out_[k]->width_bytes();
    AxisBeat o = b;
    o.data.fill(0);
    axis_copy_bytes(b, off_[k], o, 0, w);
    o.keep = (b.keep >> off_[k]) & keep_mask(w);
    out_[k]->try_push(o);
  }
  ++beats;
}

void AxisBroadcaster::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".beats", &beats, "beats", "input beats broadcast");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles", "an output was full");
}

AxisWidthConverter::AxisWidthConverter(AxisFifo* in, AxisFifo* out) : in_(in), out_(out) {
  if (!in_ || !out_) throw std::invalid_argument("axis_dwidth_converter: input and output needed");
  wi_ = in_->width_bytes();
  wo_ = out_->width_bytes();
  up_ = wo_ >= wi_;
  if ((up_ && wo_ % wi_) || (!up_ && wi_ % wo_))
    throw std::invalid_argument("axis_dwidth_converter: widths " + std::to_string(wi_) + " -> " +
                                std::to_string(wo_) + " bytes, accepted an integer ratio");
  slices_ = up_ ? wo_ / wi_ : wi_ / wo_;
}

void AxisWidthConverter::tick(uint64_t) {
  if (up_) {
    if (have_) {  // a complete output beat waits for room
      if (out_->try_push(acc_)) {
        ++out_beats;
        have_ = false;
      } else {
        ++stall_cycles;
        return;
      }
    }
    AxisBeat b;
    if (!in_->can_pop()) {
      if (n_) ++starve_cycles;
      return;
    }
    in_->try_pop(b);
    ++in_beats;
    if (n_ == 0) {
      acc_ = AxisBeat();
      acc_.data.fill(0);
      acc_.keep = 0;
      acc_.user = 0;
    }
    axis_copy_bytes(b, 0, acc_, n_ * wi_, wi_);
    acc_.keep |= (b.keep & keep_mask(wi_)) << (n_ * wi_);
    acc_.user |= b.user;
    acc_.id = b.id;
    acc_.dest = b.dest;
    acc_.last = b.last;
    if (++n_ == slices_ || b.last) {
      n_ = 0;
      have_ = true;
      if (out_->try_push(acc_)) {
        ++out_beats;
        have_ = false;
      }
    }
    return;
  }
  // Down: TREADY is high while no input beat is held (an empty input counts a starve cycle).
  if (!have_) {
    if (!in_->try_pop(acc_)) return;
    ++in_beats;
    have_ = true;
    n_ = 0;
  }
  // The last slice holding valid bytes carries TLAST.
  unsigned last_valid = 0;
  for (unsigned s = 0; s < slices_; ++s)
    if ((acc_.keep >> (s * wo_)) & keep_mask(wo_)) last_valid = s;
  if (!out_->can_push()) {
    ++stall_cycles;
    return;
  }
  AxisBeat o = acc_;
  o.data.fill(0);
  axis_copy_bytes(acc_, n_ * wo_, o, 0, wo_);
  o.keep = (acc_.keep >> (n_ * wo_)) & keep_mask(wo_);
  o.last = acc_.last && n_ == last_valid;
  out_->try_push(o);
  ++out_beats;
  if (n_ == last_valid || ++n_ == slices_) have_ = false;
}

void AxisWidthConverter::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".in_beats", &in_beats, "beats", "input beats");
  reg.counter(p + ".out_beats", &out_beats, "beats", "output beats");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles", "an output beat waited for room");
  reg.counter(p + ".starve_cycles", &starve_cycles, "cycles", "a partial beat waited for input");
}

}  // namespace zvp
