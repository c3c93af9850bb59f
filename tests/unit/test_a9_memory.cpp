// Tag-only cache and branch predictor models of the Cortex-A9 (platform/sim/a9_memory.h).
#include <gtest/gtest.h>

#include "platform/sim/a9_memory.h"

#include <iterator>
#include <map>

namespace zvp {
namespace {

TEST(CacheTags, HitsMissesAndRoundRobinVictims) {
  CacheTags c(256, 2, 32);  // 4 sets of 2 ways: set = bits 5-6 of the address
  EXPECT_FALSE(c.access(0x000, false).hit);
  EXPECT_TRUE(c.access(0x01C, false).hit);  // the same line
  EXPECT_FALSE(c.access(0x080, true).evicted);  // set 0, way 1 (invalid before), dirty
  // A third line in set 0: both ways valid, round-robin evicts way 0 (clean: no write-back).
  CacheTags::Access a = c.access(0x100, false);
  EXPECT_FALSE(a.hit);
  EXPECT_FALSE(a.writeback);
  EXPECT_TRUE(a.evicted);
  EXPECT_EQ(a.victim, 0x000u);
  EXPECT_FALSE(c.contains(0x000));
  // The next victim in set 0 is way 1, the dirty line 0x080: written back.
  a = c.access(0x180, false);
  EXPECT_TRUE(a.writeback);
  EXPECT_EQ(a.victim, 0x080u);
  EXPECT_EQ(c.hits, 1u);
  EXPECT_EQ(c.misses, 4u);
  EXPECT_EQ(c.writebacks, 1u);
  EXPECT_TRUE(c.contains(0x100));
  EXPECT_TRUE(c.contains(0x180));
}

TEST(CacheTags, CleanAndInvalidateByAddress) {
  CacheTags c(1024, 4, 32);
  c.access(0x40, true);
  EXPECT_TRUE(c.clean(0x44));    // dirty: written back, now clean
  EXPECT_FALSE(c.clean(0x40));   // clean already
  c.access(0x40, true);
  EXPECT_TRUE(c.invalidate(0x40));  // was dirty
  EXPECT_FALSE(c.contains(0x40));
  EXPECT_FALSE(c.invalidate(0x40));
}

TEST(CacheTags, RefusesSizesThatAreNotPowersOfTwo) {
  EXPECT_THROW(CacheTags(3000, 4, 32), std::invalid_argument);
  EXPECT_THROW(CacheTags(1024, 3, 32), std::invalid_argument);
}

TEST(A9BranchPredictor, LearnsALoopAndMissesItsExit) {
  A9BranchPredictor bp{BranchPredictorParams{}};
  unsigned wrong = 0;
  for (int i = 0; i < 100; ++i) wrong += !bp.conditional(0x1000, true);
  // Every history value up to all ones is new (12 bits of history: 12 counters start weakly
  // not taken, the all-ones one too): 13 misses, then the loop is predicted.
  EXPECT_EQ(wrong, 13u);
  EXPECT_FALSE(bp.conditional(0x1000, false));  // the exit
}

TEST(A9BranchPredictor, BtacAndReturnStack) {
  A9BranchPredictor bp{BranchPredictorParams{}};
  EXPECT_FALSE(bp.indirect(0x2000, 0x3000));  // cold
  EXPECT_TRUE(bp.indirect(0x2000, 0x3000));
  EXPECT_FALSE(bp.indirect(0x2000, 0x4000));  // another target
  bp.call(0x104);
  bp.call(0x204);
  EXPECT_TRUE(bp.ret(0x204));
  EXPECT_TRUE(bp.ret(0x104));
  EXPECT_FALSE(bp.ret(0x104));  // empty
}

// The L1 data prefetcher (defaults: two streams, three misses confirm, two lines ahead, 4 KB
// pages, 32-byte lines).
TEST(A9Prefetcher, ConfirmsAStreamAfterThreeMissesAndRunsTwoLinesAhead) {
  A9Prefetcher pf{PrefetcherParams{}};
  std::vector<uint32_t> out;
  pf.miss(0x1000, out);  // a new stream
  pf.miss(0x1020, out);  // stride +1 line, once
  EXPECT_TRUE(out.empty());
  pf.miss(0x1040, out);  // the same stride again: confirmed, lines +1 and +2 fetched
  EXPECT_EQ(out, (std::vector<uint32_t>{0x1060, 0x1080}));
  out.clear();
  pf.used(0x1060, out);  // the program uses the first: one more line, two ahead again
  EXPECT_EQ(out, (std::vector<uint32_t>{0x10A0}));
  out.clear();
  pf.used(0x3000, out);  // a line of no stream: nothing
  EXPECT_TRUE(out.empty());
}

TEST(A9Prefetcher, DescendingStrideAndTheEndOfThePage) {
  A9Prefetcher pf{PrefetcherParams{}};
  std::vector<uint32_t> out;
  // Descending by two lines from the top of a page.
  for (uint32_t a : {0x2FC0u, 0x2F80u, 0x2F40u}) pf.miss(a, out);
  EXPECT_EQ(out, (std::vector<uint32_t>{0x2F00, 0x2EC0}));
  // Ascending near the end of a page: the line after 0x1FE0 is on the next page, the stream stops.
  out.clear();
  A9Prefetcher up{PrefetcherParams{}};
  for (uint32_t a : {0x1F80u, 0x1FA0u, 0x1FC0u}) up.miss(a, out);
  EXPECT_EQ(out, (std::vector<uint32_t>{0x1FE0}));
  out.clear();
  up.used(0x1FE0, out);  // stopped: nothing more, and the next page trains a new stream
  EXPECT_TRUE(out.empty());
  up.miss(0x2000, out);
  up.miss(0x2020, out);
  EXPECT_TRUE(out.empty());
}

TEST(A9Prefetcher, TwoInterleavedStreamsAndAThirdReplacingTheOldest) {
  A9Prefetcher pf{PrefetcherParams{}};
  std::vector<uint32_t> out;
  for (uint32_t k = 0; k < 3; ++k) {
    pf.miss(0x10000 + 32 * k, out);
    pf.miss(0x20000 + 32 * k, out);
  }
  EXPECT_EQ(out, (std::vector<uint32_t>{0x10060, 0x10080, 0x20060, 0x20080}));
  // A miss more than 8 lines from both is a new stream; with two streams it replaces the least
  // recently used (the one at 0x10000), whose next use then fetches nothing.
  out.clear();
  pf.miss(0x40000, out);
  pf.used(0x10060, out);
  EXPECT_TRUE(out.empty());
  pf.used(0x20060, out);
  EXPECT_EQ(out, (std::vector<uint32_t>{0x200A0}));
}

// The stream's comparisons without a division give the division's answers.
TEST(A9Prefetcher, StrideComparisonsEqualTheDivisions) {
  for (int32_t stride = -20; stride <= 20; ++stride) {
    if (!stride) continue;
    for (int32_t k = 1; k <= 20; ++k)
      for (int32_t x = -3000; x <= 3000; ++x)
        ASSERT_EQ(A9Prefetcher::strides_below(x, stride, k), x / stride < k) << x << " " << stride << " " << k;
  }
  for (int32_t x : {(1 << 27) - 1, -(1 << 27), (1 << 27) - 7})
    for (int32_t stride : {1, -1, 7, -8, 8})
      for (int32_t k : {1, 2, 3, 17}) EXPECT_EQ(A9Prefetcher::strides_below(x, stride, k), x / stride < k);
}

// The open-addressing table against std::map over random puts, look-ups, erases and purges
// (keys clustered as line numbers are, so probe runs collide and erases shift records back).
TEST(LineTable, AgreesWithAnOrderedMap) {
  LineTable<uint64_t> t;
  std::map<uint32_t, uint64_t> ref;
  uint64_t x = 88172645463325252ull;
  auto rnd = [&x] {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return x;
  };
  for (int step = 0; step < 200000; ++step) {
    const uint32_t key = uint32_t(rnd() % 3000) * ((step / 50000) % 2 ? 1024u : 1u);
    switch (rnd() % 8) {
      case 0: case 1: case 2: {
        const uint64_t v = rnd();
        t.put(key, v);
        ref[key] = v;
        break;
      }
      case 3: case 4: {
        uint64_t* v = t.find(key);
        if (v) t.erase(v);
        ASSERT_EQ(v != nullptr, ref.erase(key) == 1) << step;
        break;
      }
      case 7:
        if (step % 1000 == 7) {
          const uint64_t cut = rnd();
          t.erase_if([cut](uint32_t, uint64_t v) { return v < cut; });
          for (auto it = ref.begin(); it != ref.end();) it = it->second < cut ? ref.erase(it) : std::next(it);
          break;
        }
        [[fallthrough]];
      default: {
        const uint64_t* v = t.find(key);
        const auto it = ref.find(key);
        ASSERT_EQ(v != nullptr, it != ref.end()) << step;
        if (v) {
          ASSERT_EQ(*v, it->second) << step;
        }
      }
    }
    ASSERT_EQ(t.size(), ref.size()) << step;
  }
  for (const auto& kv : ref) ASSERT_TRUE(t.find(kv.first) && *t.find(kv.first) == kv.second);
}

}  // namespace
}  // namespace zvp
