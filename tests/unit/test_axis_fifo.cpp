#include <gtest/gtest.h>

#include "platform/sim/bus_if.h"
#include "platform/sim/cycle_engine.h"

using namespace zvp;

namespace {
std::vector<AxisBeat> make_beats(size_t n) {
  std::vector<AxisBeat> v(n);
  for (size_t i = 0; i < n; ++i) {
    v[i].data[0] = i * 3 + 1;
    v[i].last = (i + 1 == n);
  }
  return v;
}
}  // namespace

// N beats, depth 2, consumer accepts one beat every second cycle: the consumer sees the first
// beat in cycle 1 (registered FIFO), then one every 2 cycles; the producer stalls whenever the
// two slots are full.
TEST(AxisFifo, HalfRateConsumerDepth2) {
  const size_t n = 10;
  CycleEngine eng;
  AxisFifo& f = eng.make_fifo("s", 8, 2);
  VectorSource src(f, make_beats(n));
  VectorSink sink(f, 2, n);
  eng.add(&src);
  eng.add(&sink);
  eng.run_until([&] { return sink.beats.size() == n; }, 1000);
  ASSERT_EQ(sink.beats.size(), n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(sink.cycles[i], 1 + 2 * i);
    EXPECT_EQ(sink.beats[i].data[0], i * 3 + 1);
  }
  EXPECT_EQ(eng.cycle(), 2 * n);
  EXPECT_EQ(f.stall_cycles, n - 3);
  EXPECT_EQ(f.starve_cycles, 1u);
  EXPECT_EQ(f.beats, n);
  EXPECT_EQ(f.bytes, 8 * n);
  EXPECT_TRUE(sink.beats.back().last);
}

// Depth 1 without bypass halves the rate even with a full-rate consumer.
TEST(AxisFifo, Depth1IsHalfRate) {
  const size_t n = 6;
  CycleEngine eng;
  AxisFifo& f = eng.make_fifo("s", 4, 1);
  VectorSource src(f, make_beats(n));
  VectorSink sink(f, 1, n);
  eng.add(&sink);  // registration order must not matter
  eng.add(&src);
  eng.run_until([&] { return sink.beats.size() == n; }, 1000);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(sink.cycles[i], 1 + 2 * i);
  EXPECT_EQ(f.stall_cycles, n - 1);
  EXPECT_EQ(f.starve_cycles, n);  // cycle 0 and every cycle between two beats
}

TEST(AxisFifo, Depth2IsFullRate) {
  const size_t n = 50;
  CycleEngine eng;
  AxisFifo& f = eng.make_fifo("s", 4, 2);
  VectorSource src(f, make_beats(n));
  VectorSink sink(f, 1, n);
  eng.add(&src);
  eng.add(&sink);
  eng.run_until([&] { return sink.beats.size() == n; }, 1000);
  EXPECT_EQ(sink.cycles.back(), n);
  EXPECT_EQ(f.stall_cycles, 0u);
  EXPECT_EQ(f.starve_cycles, 1u);
}

TEST(AxisFifo, RejectsBadGeometry) {
  EXPECT_THROW(AxisFifo("x", 0, 2), std::invalid_argument);
  EXPECT_THROW(AxisFifo("x", 65, 2), std::invalid_argument);
  EXPECT_THROW(AxisFifo("x", 8, 0), std::invalid_argument);
}

TEST(FixedLatencyMemory, OutOfRangeIsDecErrAndUntouched) {
  FixedLatencyMemory mem(0x1000, 256, 5);
  uint8_t buf[16] = {1, 2, 3};
  BusRequest r;
  r.addr = 0x10F8;  // runs past the end
  r.len = 16;
  r.beats = 2;
  r.write = true;
  r.data = buf;
  mem.issue(&r, 0);
  EXPECT_EQ(r.resp, BusResp::DecErr);
  for (uint8_t b : mem.bytes()) EXPECT_EQ(b, 0);
  EXPECT_EQ(mem.poll(r.done_cycle - 1), nullptr);
  EXPECT_EQ(mem.poll(r.done_cycle), &r);
}
