#include "a9_memory.h"

#include <stdexcept>
#include <string>

namespace zvp {

namespace {
bool pow2(uint64_t v) { return v && !(v & (v - 1)); }
unsigned log2u(uint64_t v) {
  unsigned n = 0;
  while (v > 1) v >>= 1, ++n;
  return n;
}
}  // namespace

CacheTags::CacheTags(uint32_t bytes, unsigned ways, unsigned line) : line_(line), ways_(ways) {
  if (!pow2(bytes) || !pow2(line) || !ways || bytes / line % ways || bytes < line * ways)
    throw std::invalid_argument("cache of " + std::to_string(bytes) + " bytes, " + std::to_string(ways) +
                                " ways, " + std::to_string(line) +
                                "-byte lines: sizes must be powers of two and the ways divide the lines");
  shift_ = log2u(line);
  sets_ = bytes / line / ways;
  tag_.assign(size_t{sets_} * ways, 0);
  dirty_.assign(tag_.size(), 0);
  next_.assign(sets_, 0);
}

int CacheTags::find(uint32_t tag, uint32_t set) const {
  const uint32_t* t = &tag_[size_t{set} * ways_];
  for (unsigned w = 0; w < ways_; ++w)
    if (t[w] == tag) return int(w);
  return -1;
}

CacheTags::Access CacheTags::access(uint32_t addr, bool write) {
  const uint32_t ln = addr >> shift_, set = ln & (sets_ - 1), tag = ln + 1;
  const size_t base = size_t{set} * ways_;
  Access r;
  // One pass over the set: the way holding the line, else the lowest invalid way (a tag is
  // never 0, so the two cannot be the same way).
  const uint32_t* t = &tag_[base];
  int w = -1, free_way = -1;
  for (unsigned k = ways_; k-- > 0;) {
    w = t[k] == tag ? int(k) : w;
    free_way = t[k] == 0 ? int(k) : free_way;
  }
  if (w >= 0) {
    ++hits;
    r.hit = true;
    dirty_[base + w] |= write;
    return r;
  }
  ++misses;
  w = free_way;  // an invalid way first
  if (w < 0) {
    w = next_[set];
    next_[set] = uint8_t((w + 1) % ways_);
    r.evicted = true;
    r.victim = (tag_[base + w] - 1) << shift_;
    if (dirty_[base + w]) {
      r.writeback = true;
      ++writebacks;
    }
  }
  tag_[base + w] = tag;
  dirty_[base + w] = write;
  return r;
}

bool CacheTags::contains(uint32_t addr) const {
  const uint32_t ln = addr >> shift_;
  return find(ln + 1, ln & (sets_ - 1)) >= 0;
}

bool CacheTags::clean(uint32_t addr) {
  const uint32_t ln = addr >> shift_, set = ln & (sets_ - 1);
  const int w = find(ln + 1, set);
  if (w < 0 || !dirty_[size_t{set} * ways_ + w]) return false;
  dirty_[size_t{set} * ways_ + w] = 0;
  ++writebacks;
  return true;
}

bool CacheTags::invalidate(uint32_t addr) {
  const uint32_t ln = addr >> shift_, set = ln & (sets_ - 1);
  const int w = find(ln + 1, set);
  if (w < 0) return false;
  const size_t i = size_t{set} * ways_ + w;
  const bool d = dirty_[i];
  tag_[i] = 0;
  dirty_[i] = 0;
  return d;
}

A9Prefetcher::A9Prefetcher(const PrefetcherParams& p) : p_(p), s_(p.streams) {
  if (!pow2(p.line) || !pow2(p.page) || p.page < p.line || !p.streams || !p.depth || !p.confirm || !p.max_stride)
    throw std::invalid_argument("prefetcher: line and page sizes powers of two, at least one stream, line ahead, "
                                "confirmation and line of stride");
  shift_ = log2u(p.line);
}

void A9Prefetcher::run_ahead(Stream& s, std::vector<uint32_t>& out) {
  // Line numbers of accesses are never negative and a page's lines are a power of two: two
  // lines share a page when they agree above its line bits.
  const int32_t page_lines = int32_t(p_.page >> shift_);
  while (strides_below(s.next - s.last, s.stride, int32_t(p_.depth) + 1)) {
    if (s.next < 0 || (s.next ^ s.last) >= page_lines) {  // the page ends: the stream stops
      s.valid = s.active = false;
      return;
    }
    out.push_back(uint32_t(s.next) << shift_);
    s.next += s.stride;
  }
}

void A9Prefetcher::miss(uint32_t addr, std::vector<uint32_t>& out) {
  const int32_t ln = int32_t(addr >> shift_);
  ++clock_;
  // A stream the miss continues (its next line on the stride) ...
  for (Stream& s : s_)
    if (s.valid && s.stride && ln == s.last + s.stride) {
      s.last = ln;
      s.used_at = clock_;
      if (++s.count >= p_.confirm) {
        if (!s.active || strides_below(s.next - ln, s.stride, 1)) s.next = ln + s.stride;
        s.active = true;
        run_ahead(s, out);
      }
      return;
    }
  // ... one it starts a new stride on (a miss within max_stride lines of its last) ...
  for (Stream& s : s_) {
    if (!s.valid) continue;
    const int32_t d = ln - s.last;
    if (d == 0) return;
    if (uint32_t(d < 0 ? -d : d) <= p_.max_stride) {
      s.stride = d;
      s.count = 1;
      s.active = false;
      s.last = ln;
      s.used_at = clock_;
      if (s.count >= p_.confirm) {
        s.next = ln + d;
        s.active = true;
        run_ahead(s, out);
      }
      return;
    }
  }
  // ... or a new stream in place of the least recently used one.
  Stream* v = &s_[0];
  for (Stream& s : s_)
    if (!s.valid || (v->valid && s.used_at < v->used_at)) {
      v = &s;
      if (!s.valid) break;
    }
  *v = Stream();
  v->valid = true;
  v->last = ln;
  v->used_at = clock_;
}

void A9Prefetcher::used(uint32_t addr, std::vector<uint32_t>& out) {
  const int32_t ln = int32_t(addr >> shift_);
  ++clock_;
  for (Stream& s : s_) {
    if (!s.active) continue;
    const int32_t d = ln - s.last;
    if (strides_below(d, s.stride, 1) || strides_below(s.next - ln, s.stride, 1) ||
        (d != s.stride && d % s.stride))
      continue;
    s.last = ln;
    s.used_at = clock_;
    run_ahead(s, out);
    return;
  }
}

A9BranchPredictor::A9BranchPredictor(const BranchPredictorParams& p) {
  if (!pow2(p.ghb_entries) || !pow2(p.btac_entries) || !p.return_stack)
    throw std::invalid_argument("branch predictor: GHB and BTAC entries must be powers of two, the return "
                                "stack at least one entry");
  ghb_.assign(p.ghb_entries, 1);  // weakly not taken
  btac_pc_.assign(p.btac_entries, ~0u);
  btac_target_.assign(p.btac_entries, 0);
  stack_.assign(p.return_stack, 0);
  ghb_mask_ = p.ghb_entries - 1;
  btac_mask_ = p.btac_entries - 1;
}

bool A9BranchPredictor::indirect(uint32_t pc, uint32_t target) {
  const uint32_t i = (pc >> 1) & btac_mask_;
  const bool ok = btac_pc_[i] == pc && btac_target_[i] == target;
  btac_pc_[i] = pc;
  btac_target_[i] = target;
  return ok;
}

void A9BranchPredictor::call(uint32_t return_addr) {
  stack_[sp_] = return_addr;
  sp_ = (sp_ + 1) % stack_.size();
  if (depth_ < stack_.size()) ++depth_;
}

bool A9BranchPredictor::ret(uint32_t target) {
  if (!depth_) return false;
  sp_ = (sp_ + stack_.size() - 1) % stack_.size();
  --depth_;
  return stack_[sp_] == target;
}

}  // namespace zvp
