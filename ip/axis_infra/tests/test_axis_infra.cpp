// AXI4-Stream combiner, broadcaster and width converter: data against a plain byte-level
// golden model, TKEEP/TLAST handling, throttled outputs and starved inputs to the cycle.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "ip/axis_infra/axis_infra_core.h"

using namespace zvp;

namespace {

uint8_t byte_of(const AxisBeat& b, unsigned i) { return (b.data[i / 8] >> (8 * (i % 8))) & 0xFF; }

// Beats of `w` bytes numbered so that byte j of beat i is (seed + i * w + j) & 0xFF.
std::vector<AxisBeat> beats(unsigned n, unsigned w, unsigned seed, unsigned line = 0) {
  std::vector<AxisBeat> v(n);
  for (unsigned i = 0; i < n; ++i) {
    v[i].data.fill(0);
    for (unsigned j = 0; j < w; ++j)
      v[i].data[j / 8] |= uint64_t((seed + i * w + j) & 0xFF) << (8 * (j % 8));
    v[i].keep = (1ull << w) - 1;
    v[i].last = line && (i + 1) % line == 0;
    v[i].user = i == 0;
  }
  return v;
}

struct Comb {
  CycleEngine eng;
  std::vector<std::unique_ptr<AxisFifo>> in;
  std::vector<std::unique_ptr<VectorSource>> src;
  AxisFifo out{"out", 8, 2};
  std::unique_ptr<AxisCombiner> c;
  std::unique_ptr<VectorSink> sink;
  Comb(unsigned n, unsigned src_interval, unsigned sink_interval) {
    for (unsigned k = 0; k < 4; ++k) {
      in.push_back(std::make_unique<AxisFifo>("in" + std::to_string(k), 2, 2));
      src.push_back(std::make_unique<VectorSource>(*in[k], beats(n, 2, 40 * k, 8),
                                                   k == 2 ? src_interval : 1));
      eng.add(src[k].get());
      eng.add(in[k].get());
    }
    c = std::make_unique<AxisCombiner>(
        std::vector<AxisFifo*>{in[0].get(), in[1].get(), in[2].get(), in[3].get()}, &out);
    sink = std::make_unique<VectorSink>(out, sink_interval, n);
    eng.add(c.get());
    eng.add(sink.get());
    eng.add(&out);
  }
  uint64_t run(size_t n) {
    return eng.run_until([&] { return sink->beats.size() >= n; }, 100000);
  }
};

}  // namespace

TEST(AxisCombiner, BeatIOfEachInputSideBySide) {
  Comb t(32, 1, 1);
  t.run(32);
  ASSERT_EQ(t.sink->beats.size(), 32u);
  for (unsigned i = 0; i < 32; ++i) {
    const AxisBeat& b = t.sink->beats[i];
    for (unsigned k = 0; k < 4; ++k)
      for (unsigned j = 0; j < 2; ++j)
        ASSERT_EQ(byte_of(b, k * 2 + j), (40 * k + i * 2 + j) & 0xFF) << "beat " << i;
    EXPECT_EQ(b.keep, 0xFFu);
    EXPECT_EQ(b.last, (i + 1) % 8 == 0);
    EXPECT_EQ(b.user, i == 0 ? 0xFu : 0u);
  }
  EXPECT_EQ(t.c->tlast_mismatch, 0u);
}

TEST(AxisCombiner, ThrottledOutputSetsThePaceAndCountsStalls) {
  const unsigned n = 40, k = 3;
  Comb t(n, 1, k);
  t.run(n);
  // The sink takes one beat every k cycles from its first, which is beat 0 of cycle 2
  // (source -> FIFO -> combiner -> FIFO).
  EXPECT_EQ(t.sink->cycles.back() - t.sink->cycles.front(), uint64_t(k) * (n - 1));
  EXPECT_EQ(t.c->beats, n);
  EXPECT_GT(t.c->stall_cycles, 0u);
  EXPECT_EQ(t.out.stall_cycles, t.c->stall_cycles);
}

TEST(AxisCombiner, StarvedInputSetsThePaceAndOthersWait) {
  const unsigned n = 40, k = 4;
  Comb t(n, k, 1);
  t.run(n);
  EXPECT_EQ(t.sink->cycles.back() - t.sink->cycles.front(), uint64_t(k) * (n - 1));
  // Input 2 sends one beat every k cycles; every other cycle the combiner waits for it.
  EXPECT_EQ(t.c->wait_cycles + t.c->beats, t.sink->cycles.back() - t.sink->cycles.front() + 1);
}

TEST(AxisBroadcaster, EachOutputGetsItsSliceOfEveryBeat) {
  CycleEngine eng;
  AxisFifo in("in", 8, 2), o0("o0", 4, 2), o1("o1", 2, 2), o2("o2", 8, 2);
  VectorSource src(in, beats(20, 8, 5, 4));
  AxisBroadcaster b(&in, {&o0, &o1, &o2}, {4, 1, 0});
  VectorSink s0(o0), s1(o1, 3), s2(o2);
  for (Tickable* t : std::vector<Tickable*>{&src, &b, &s0, &s1, &s2}) eng.add(t);
  for (AxisFifo* f : {&in, &o0, &o1, &o2}) eng.add(f);
  eng.run_until([&] { return s1.beats.size() >= 20; }, 10000);
  ASSERT_EQ(s0.beats.size(), 20u);
  ASSERT_EQ(s2.beats.size(), 20u);
  for (unsigned i = 0; i < 20; ++i) {
    for (unsigned j = 0; j < 4; ++j) EXPECT_EQ(byte_of(s0.beats[i], j), (5 + i * 8 + 4 + j) & 0xFF);
    for (unsigned j = 0; j < 2; ++j) EXPECT_EQ(byte_of(s1.beats[i], j), (5 + i * 8 + 1 + j) & 0xFF);
    for (unsigned j = 0; j < 8; ++j) EXPECT_EQ(byte_of(s2.beats[i], j), (5 + i * 8 + j) & 0xFF);
    EXPECT_EQ(s0.beats[i].keep, 0xFu);
    EXPECT_EQ(s1.beats[i].keep, 0x3u);
    EXPECT_EQ(s1.beats[i].last, (i + 1) % 4 == 0);
  }
  // The slowest output (one beat every 3 cycles) paces all of them.
  EXPECT_EQ(s1.cycles.back() - s1.cycles.front(), 3u * 19);
  EXPECT_EQ(s0.cycles[19] - s0.cycles[9], 3u * 10);  // after the FIFOs filled
  EXPECT_GT(b.stall_cycles, 0u);
}

TEST(AxisBroadcaster, SliceOutsideTheInputIsRejected) {
  AxisFifo in("in", 4, 2), o("o", 4, 2);
  EXPECT_THROW(AxisBroadcaster(&in, {&o}, {1}), std::invalid_argument);
}

// Upsizing 2 -> 8 bytes: four beats per output; a TLAST after 2 beats of a 6-beat packet
// closes the second output beat with the upper 4 bytes' TKEEP low.
TEST(AxisWidthConverter, UpsizerPacksLittleEndianAndClosesAtTlast) {
  CycleEngine eng;
  AxisFifo in("in", 2, 2), out("out", 8, 2);
  std::vector<AxisBeat> v = beats(12, 2, 0, 6);
  VectorSource src(in, v);
  AxisWidthConverter c(&in, &out);
  VectorSink sink(out);
  eng.add(&src);
  eng.add(&c);
  eng.add(&sink);
  eng.add(&in);
  eng.add(&out);
  eng.run_until([&] { return sink.beats.size() >= 4; }, 1000);
  ASSERT_EQ(sink.beats.size(), 4u);
  const uint64_t keeps[4] = {0xFF, 0x0F, 0xFF, 0x0F};
  const unsigned first[4] = {0, 4, 6, 10};  // first input beat in each output beat
  for (unsigned i = 0; i < 4; ++i) {
    EXPECT_EQ(sink.beats[i].keep, keeps[i]) << i;
    EXPECT_EQ(sink.beats[i].last, i % 2 == 1) << i;
    const unsigned nb = keeps[i] == 0xFF ? 8 : 4;
    for (unsigned j = 0; j < nb; ++j)
      EXPECT_EQ(byte_of(sink.beats[i], j), (first[i] * 2 + j) & 0xFF);
  }
}

// Downsizing 8 -> 2 bytes: four beats per input; a beat whose upper half has TKEEP low gives
// two beats, the second with TLAST.
TEST(AxisWidthConverter, DownsizerSplitsAndPutsTlastOnTheLastValidSlice) {
  CycleEngine eng;
  AxisFifo in("in", 8, 2), out("out", 2, 2);
  std::vector<AxisBeat> v = beats(3, 8, 9, 0);
  v[1].keep = 0x0F;
  v[1].last = true;
  VectorSource src(in, v);
  AxisWidthConverter c(&in, &out);
  VectorSink sink(out);
  eng.add(&src);
  eng.add(&c);
  eng.add(&sink);
  eng.add(&in);
  eng.add(&out);
  eng.run_until([&] { return sink.beats.size() >= 10; }, 1000);
  ASSERT_EQ(sink.beats.size(), 10u);
  for (unsigned i = 0; i < 10; ++i) {
    const unsigned in_beat = i < 4 ? 0 : (i < 6 ? 1 : 2);
    const unsigned slice = i < 4 ? i : (i < 6 ? i - 4 : i - 6);
    for (unsigned j = 0; j < 2; ++j)
      EXPECT_EQ(byte_of(sink.beats[i], j), (9 + in_beat * 8 + slice * 2 + j) & 0xFF) << i;
    EXPECT_EQ(sink.beats[i].last, i == 5) << i;
  }
  // One output beat per cycle: 10 beats in 10 consecutive cycles.
  EXPECT_EQ(sink.cycles.back() - sink.cycles.front(), 9u);
}

TEST(AxisWidthConverter, ThrottledOutputAndStarvedInputTakeWhatTheyImply) {
  for (int mode = 0; mode < 2; ++mode) {
    CycleEngine eng;
    AxisFifo in("in", 2, 2), out("out", 8, 2);
    const unsigned n = 64, k = 3;
    VectorSource src(in, beats(n, 2, 1, 0), mode == 0 ? 1 : k);
    AxisWidthConverter c(&in, &out);
    VectorSink sink(out, mode == 0 ? 4 * k : 1);
    eng.add(&src);
    eng.add(&c);
    eng.add(&sink);
    eng.add(&in);
    eng.add(&out);
    eng.run_until([&] { return sink.beats.size() >= n / 4; }, 10000);
    ASSERT_EQ(sink.beats.size(), n / 4);
    // Throttled: one output every 4k cycles. Starved: four inputs, one every k cycles.
    EXPECT_EQ(sink.cycles.back() - sink.cycles.front(), uint64_t(4 * k) * (n / 4 - 1)) << mode;
    if (mode == 0)
      EXPECT_GT(c.stall_cycles, 0u);
    else
      EXPECT_EQ(c.starve_cycles, uint64_t(n / 4) * 3 * (k - 1)) << "partial beats waiting";
  }
}
