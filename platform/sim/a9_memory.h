// Timing models of the Cortex-A9's data caches and branch predictor, for the instruction-set
// simulator (platform/ps7/a9_iss.h). They keep tags and predictor state only: the data stays
// where it is (the DRAM store), so a cache here never holds a stale or a newer copy.
//
// CacheTags: a set-associative, write-back, write-allocate cache of `line`-byte lines (the
// Cortex-A9 L1 D-cache: UG585 "D-Cache only supports write-back/write-allocate"; the PL310 L2
// for write-back write-allocate memory). Replacement: an invalid way first (lowest number),
// else round-robin per set (the TRMs' pseudo-random / round-robin choice, made
// deterministic).
//
// A9BranchPredictor: the Cortex-A9 TRM's prefetch-unit predictors: a global history buffer
// (GHB) of 2-bit counters for the direction of conditional branches, a branch target address
// cache (BTAC) for the targets of indirect branches, a return stack for returns. The GHB index
// (the branch address xor the global history of as many outcomes as the index has bits) is the
// classic gshare scheme: the TRM gives the sizes, not the index function.
//
// A9Prefetcher: the Cortex-A9's automatic L1 data prefetcher (ACTLR bit 2) as its TRM
// describes it: it watches the data cache's line misses, detects streams of a regular stride
// (ascending or descending, at most `max_stride` lines) after a few misses on the pattern,
// then fetches ahead and goes on as long as the program keeps using the lines it fetched; it
// stops at a 4 KB page boundary (the stream is trained again on the next page). How far
// ahead it runs (`depth`) and how many misses confirm a stream are not in the TRM: parameters.
//
// LineTable: a map from line numbers to small records (the lines a prefetch is bringing), an
// open-addressing hash table: no heap node is made or freed per line. Beside it, the number of
// keys per value of the key's low bits: a look-up of a key none shares them with costs one
// read.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace zvp {

class CacheTags {
 public:
  // `bytes` and `line` powers of two, `ways` divides bytes / line (std::invalid_argument).
  CacheTags(uint32_t bytes, unsigned ways, unsigned line);

  struct Access {
    bool hit = false;
    bool evicted = false;     // a valid line was replaced to make room ...
    bool writeback = false;   // ... a dirty one ...
    uint32_t victim = 0;      // ... this one (its first byte)
  };
  // Looks `addr` up; a miss allocates the line (marked dirty when `write`).
  Access access(uint32_t addr, bool write);
  bool contains(uint32_t addr) const;
  // Clean: a dirty line becomes clean; returns true if it was dirty (a write-back).
  bool clean(uint32_t addr);
  // Invalidate: the line is dropped; returns true if it was dirty (its data would be lost).
  bool invalidate(uint32_t addr);

  unsigned line() const { return line_; }
  uint64_t hits = 0, misses = 0, writebacks = 0;

 private:
  int find(uint32_t tag, uint32_t set) const;
  unsigned line_, shift_, ways_;
  uint32_t sets_;
  std::vector<uint32_t> tag_;  // line address + 1 per set and way, 0 = invalid
  std::vector<uint8_t> dirty_, next_;
};

// Line number -> T. Keys are line numbers (any value but ~0u); T is copyable.
template <typename T>
class LineTable {
 public:
  LineTable() : count_(kCounts, 0) { slots_.resize(16); }
  bool empty() const { return n_ == 0; }
  size_t size() const { return n_; }
  // The record of `key`, nullptr if there is none (valid until the next put or erase).
  T* find(uint32_t key) {
    if (!count_[key & (kCounts - 1)]) return nullptr;
    for (size_t i = home(key);; i = (i + 1) & mask()) {
      Slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == kEmpty) return nullptr;
    }
  }
  // Inserts or replaces the record of `key`.
  void put(uint32_t key, const T& value) {
    if (T* v = find(key)) {
      *v = value;
      return;
    }
    if (2 * (n_ + 1) > slots_.size()) grow();
    place(key, value);
    ++count_[key & (kCounts - 1)];
    ++n_;
  }
  // Removes the record `v` points to (from find).
  void erase(T* v) {
    size_t i = static_cast<size_t>(reinterpret_cast<Slot*>(reinterpret_cast<char*>(v) - offsetof(Slot, value)) -
                                   slots_.data());
    --count_[slots_[i].key & (kCounts - 1)];
    slots_[i].key = kEmpty;
    --n_;
    // Backward shift: the records after it in the probe run move into the gap if their home
    // allows, so no look-up stops early at the hole.
    for (size_t j = (i + 1) & mask();; j = (j + 1) & mask()) {
      Slot& s = slots_[j];
      if (s.key == kEmpty) return;
      const size_t h = home(s.key);
      if (((j - h) & mask()) >= ((j - i) & mask())) {
        slots_[i] = s;
        s.key = kEmpty;
        i = j;
      }
    }
  }
  // Removes every record for which pred(key, value) is true.
  template <typename Pred>
  void erase_if(Pred pred) {
    std::vector<Slot> old(slots_.size());
    old.swap(slots_);
    n_ = 0;
    std::fill(count_.begin(), count_.end(), uint16_t{0});
    for (const Slot& s : old)
      if (s.key != kEmpty && !pred(s.key, s.value)) {
        place(s.key, s.value);
        ++count_[s.key & (kCounts - 1)];
        ++n_;
      }
  }

 private:
  static constexpr uint32_t kEmpty = ~0u;
  struct Slot {
    uint32_t key = kEmpty;
    T value{};
  };
  size_t mask() const { return slots_.size() - 1; }
  size_t home(uint32_t key) const { return (size_t{key} * 0x9E3779B97F4A7C15ull >> 40) & mask(); }
  void place(uint32_t key, const T& value) {
    size_t i = home(key);
    while (slots_[i].key != kEmpty) i = (i + 1) & mask();
    slots_[i].key = key;
    slots_[i].value = value;
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Slot& s : old)
      if (s.key != kEmpty) place(s.key, s.value);
  }
  // Keys per value of their low bits (line numbers of 32-bit addresses have 27 bits: at most
  // 2^15 keys share a value).
  static constexpr uint32_t kCounts = 4096;
  std::vector<uint16_t> count_;
  std::vector<Slot> slots_;
  size_t n_ = 0;
};

struct BranchPredictorParams {
  unsigned ghb_entries = 4096;  // 2-bit counters (powers of two)
  unsigned btac_entries = 512;
  unsigned return_stack = 8;
};

struct PrefetcherParams {
  unsigned streams = 2;     // streams tracked at once (least recently used one replaced)
  unsigned depth = 2;       // lines fetched ahead of the program's last line on the stream
  unsigned confirm = 2;     // equal strides (after the first miss) that start a stream
  unsigned max_stride = 8;  // lines
  unsigned line = 32, page = 4096;
};

class A9Prefetcher {
 public:
  explicit A9Prefetcher(const PrefetcherParams& p);
  // A demand access missed the L1 at `addr`: trains the streams; appends the lines (first
  // bytes) to fetch now to `out`.
  void miss(uint32_t addr, std::vector<uint32_t>& out);
  // The program used a line the prefetcher fetched: its stream goes on (lines to `out`).
  void used(uint32_t addr, std::vector<uint32_t>& out);
  // x / stride < k (C++ division, truncating) for k >= 1, without dividing: with y = x times the
  // sign of the stride, y / |stride| < k is y < k |stride| (a negative y gives 0 or less).
  static bool strides_below(int32_t x, int32_t stride, int32_t k) {
    const int64_t y = stride < 0 ? -int64_t{x} : int64_t{x};
    return y < int64_t{k} * (stride < 0 ? -int64_t{stride} : int64_t{stride});
  }

 private:
  struct Stream {
    bool valid = false;
    int32_t last = 0, stride = 0, next = 0;  // line numbers; next: the first not yet fetched
    unsigned count = 0;                     // equal strides seen
    bool active = false;
    uint64_t used_at = 0;
  };
  void run_ahead(Stream& s, std::vector<uint32_t>& out);
  PrefetcherParams p_;
  std::vector<Stream> s_;
  unsigned shift_;
  uint64_t clock_ = 0;
};

class A9BranchPredictor {
 public:
  explicit A9BranchPredictor(const BranchPredictorParams& p);
  // Each returns true when the branch was predicted right, and learns its outcome.
  bool conditional(uint32_t pc, bool taken) {
    uint8_t& c = ghb_[((pc >> 1) ^ history_) & ghb_mask_];
    const bool predicted = c >= 2;
    if (taken && c < 3) ++c;
    if (!taken && c > 0) --c;
    history_ = ((history_ << 1) | (taken ? 1u : 0u)) & ghb_mask_;
    return predicted == taken;
  }
  bool indirect(uint32_t pc, uint32_t target);
  void call(uint32_t return_addr);
  bool ret(uint32_t target);

 private:
  std::vector<uint8_t> ghb_;
  std::vector<uint32_t> btac_pc_, btac_target_;
  std::vector<uint32_t> stack_;
  unsigned sp_ = 0, depth_ = 0;
  uint32_t history_ = 0, ghb_mask_, btac_mask_;
};

}  // namespace zvp
