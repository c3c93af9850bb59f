#include "ip/cnn_simd/cnn_stream_glue.h"

#include <cstring>
#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

namespace {
[[maybe_unused]] uint8_t get_byte(const AxisBeat& b, unsigned i) {
  return static_cast<uint8_t>(b.data[i / 8] >> (8 * (i % 8)));
}
[[maybe_unused]] void put_byte(AxisBeat& b, unsigned i, uint8_t v) {
  b.data[i / 8] = (b.data[i / 8] & ~(0xFFull << (8 * (i % 8)))) | uint64_t{v} << (8 * (i % 8));
}
uint64_t keep_mask(unsigned bytes) { return bytes >= 64 ? ~0ull : (1ull << bytes) - 1; }
// Copies n TDATA bytes from byte offset so of src to byte offset d of dst (bytes of d.. are 0).
void copy_bytes(AxisBeat& dst, unsigned d, const AxisBeat& src, unsigned so, unsigned n) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  // TDATA byte i is byte i of the little-endian word array.
  std::memcpy(reinterpret_cast<unsigned char*>(dst.data.data()) + d,
              reinterpret_cast<const unsigned char*>(src.data.data()) + so, n);
#else
  for (unsigned k = 0; k < n; ++k) put_byte(dst, d + k, get_byte(src, so + k));
#endif
}
}  // namespace

CnnAxisCombiner::CnnAxisCombiner(std::vector<AxisFifo*> in, AxisFifo& out)
    : in_(std::move(in)), out_(out), w_(in_.empty() ? 0 : in_[0]->width_bytes()) {
  if (in_.empty()) throw std::invalid_argument("CnnAxisCombiner: no inputs");
  for (AxisFifo* f : in_)
    if (f->width_bytes() != w_) throw std::invalid_argument("CnnAxisCombiner: inputs of different widths");
  if (out_.width_bytes() != w_ * in_.size())
    throw std::invalid_argument("CnnAxisCombiner: output width " + std::to_string(out_.width_bytes()) +
                                " B, accepted N x input = " + std::to_string(w_ * in_.size()) + " B");
}

void CnnAxisCombiner::tick(uint64_t) {
  unsigned ready = 0;
  for (AxisFifo* f : in_) ready += f->can_pop() ? 1 : 0;
  if (ready == 0) return;
  if (ready < in_.size()) {
    ++wait_cycles;
    return;
  }
  if (!out_.can_push()) {
    ++stall_cycles;
    return;
  }
  // Written in place: the inputs fill bytes [0, N*w) of TDATA; the bytes above it are never
  // written by this combiner and stay zero (the FIFO's slots start zeroed).
  AxisBeat& o = out_.push_slot();
  o.keep = keep_mask(out_.width_bytes());
  o.id = o.dest = 0;
  unsigned char* d = reinterpret_cast<unsigned char*>(o.data.data());
  for (unsigned i = 0; i < in_.size(); ++i) {
    const AxisBeat& b = in_[i]->pop_ref();
    if (i == 0) o.last = b.last, o.user = b.user;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (w_ == 4) {  // the 32-bit DMA streams of the CNN system
      std::memcpy(d + 4 * i, b.data.data(), 4);
      continue;
    }
#endif
    copy_bytes(o, i * w_, b, 0, w_);
  }
  (void)d;
  ++beats;
}

void CnnAxisCombiner::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".beats", &beats, "beats", "combined beats");
  reg.counter(p + ".wait_cycles", &wait_cycles, "cycles",
              "cycles some input streams had a beat and others did not");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles", "all inputs ready, output full");
}

CnnAxisSplitter::CnnAxisSplitter(AxisFifo& in, std::vector<AxisFifo*> out)
    : in_(in), out_(std::move(out)), w_(out_.empty() ? 0 : out_[0]->width_bytes()) {
  if (out_.empty()) throw std::invalid_argument("CnnAxisSplitter: no outputs");
  for (AxisFifo* f : out_)
    if (f->width_bytes() != w_) throw std::invalid_argument("CnnAxisSplitter: outputs of different widths");
  if (in_.width_bytes() != w_ * out_.size())
    throw std::invalid_argument("CnnAxisSplitter: input width " + std::to_string(in_.width_bytes()) +
                                " B, accepted N x output = " + std::to_string(w_ * out_.size()) + " B");
}

void CnnAxisSplitter::tick(uint64_t) {
  if (!in_.can_pop()) return;
  for (AxisFifo* f : out_)
    if (!f->can_push()) {
      ++stall_cycles;
      return;
    }
  const AxisBeat& b = in_.pop_ref();
  for (unsigned i = 0; i < out_.size(); ++i) {
    AxisBeat& o = out_[i]->push_slot();  // every field written below
    o.data = {};
    o.keep = keep_mask(w_);
    copy_bytes(o, 0, b, i * w_, w_);
    o.last = b.last, o.user = b.user, o.dest = b.dest;
    o.id = 0;
  }
  ++beats;
}

void CnnAxisSplitter::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".beats", &beats, "beats", "split beats");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles", "a beat waiting, an output full");
}

}  // namespace zvp
