// StereoRefineCore against the golden stereo_refine() (uniqueness check, filling, 5x5 median),
// and its streaming timing.
#include <gtest/gtest.h>

#include <random>

#include "ip/stereo/stereo_algo.h"
#include "ip/stereo_refine/stereo_refine_core.h"
#include "platform/sim/cycle_engine.h"

namespace {

using namespace zvp;

std::vector<uint8_t> noisy_map(unsigned w, unsigned h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> d(static_cast<size_t>(w) * h);
  for (unsigned r = 0; r < h; ++r)
    for (unsigned c = 0; c < w; ++c) {
      unsigned v = (c / 9 + r / 5) % 32;
      if (rng() % 5 == 0) v = rng() % 32;  // collisions for the uniqueness check
      d[r * w + c] = static_cast<uint8_t>(v);
    }
  return d;
}

struct CoreRun {
  std::vector<uint8_t> out;
  uint64_t cycles = 0, first_out = 0;
};

// `score` given: keep_best on the scored stream (disparity | score << 8).
CoreRun run_core(unsigned w, unsigned h, const std::vector<uint8_t>& in_px, unsigned src_interval,
                 const std::vector<uint32_t>* score = nullptr) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("in", score ? 4 : 1, 4);
  AxisFifo& out = eng.make_fifo("out", 1, 4);
  StereoRefineConfig cfg;
  cfg.width = w, cfg.height = h;
  if (score) cfg.uniqueness = StereoUniqueness::kKeepBest;
  StereoRefineCore core(cfg, in, out);
  std::vector<AxisBeat> beats(in_px.size());
  for (size_t i = 0; i < in_px.size(); ++i) {
    beats[i].data[0] = score ? stereo_stream::pack(in_px[i], (*score)[i]) : in_px[i];
    beats[i].keep = score ? 0xF : 1;
  }
  VectorSource src(in, beats, src_interval);
  VectorSink sink(out, 1, in_px.size());
  eng.add(&src);
  eng.add(&core);
  eng.add(&sink);
  core.start();
  CoreRun r;
  r.cycles = eng.run_until([&] { return sink.beats.size() >= in_px.size() && !core.busy(); },
                           50ull * in_px.size() + 10000);
  for (auto& b : sink.beats) r.out.push_back(static_cast<uint8_t>(b.data[0]));
  if (!sink.cycles.empty()) r.first_out = sink.cycles.front();
  EXPECT_EQ(sink.beats.front().user, 1u);
  EXPECT_TRUE(sink.beats.back().last);
  return r;
}

TEST(StereoRefineCore, BitExactWithGoldenRefinement) {
  for (auto [w, h, seed] : {std::tuple{96u, 40u, 1u}, std::tuple{37u, 9u, 2u}, std::tuple{5u, 5u, 3u}}) {
    const auto d = noisy_map(w, h, seed);
    const auto ref = stereo_refine(d, w, h);
    const CoreRun r = run_core(w, h, d, 1);
    EXPECT_EQ(r.out, ref) << w << "x" << h;
  }
}

// The median over the whole byte range: large values (no uniqueness collisions: every pixel
// claims its own candidate d = 0, or none) and rows wider than one pass of the median.
TEST(StereoRefineCore, MedianOverTheByteRange) {
  const unsigned w = 150, h = 12;
  std::mt19937 rng(7);
  std::vector<uint8_t> d(static_cast<size_t>(w) * h);
  for (unsigned r = 0; r < h; ++r)
    for (unsigned c = 0; c < w; ++c) d[r * w + c] = rng() % 3 ? static_cast<uint8_t>(c + 1 + rng() % 100) : 0;
  for (auto& x : d)
    if (x == kStereoInvalid) x = 254;
  const auto ref = stereo_refine(d, w, h);
  EXPECT_EQ(run_core(w, h, d, 1).out, ref);
  unsigned big = 0;
  for (uint8_t v : ref) big += v > 128;
  EXPECT_GT(big, ref.size() / 10);
}

TEST(StereoRefineCore, KeepBestBitExactWithGoldenRefinement) {
  StereoRefineOptions best;
  best.uniqueness = StereoUniqueness::kKeepBest;
  for (auto [w, h, seed] : {std::tuple{96u, 40u, 1u}, std::tuple{37u, 9u, 2u}, std::tuple{5u, 5u, 3u}}) {
    const auto d = noisy_map(w, h, seed);
    std::mt19937 rng(seed + 100);
    std::vector<uint32_t> score(d.size());
    for (auto& x : score) x = rng() % 6;  // ties: the first claimant of the row wins
    const auto ref = stereo_refine(d, &score, w, h, best);
    const CoreRun r = run_core(w, h, d, 1, &score);
    EXPECT_EQ(r.out, ref) << w << "x" << h;
    if (w == 96) EXPECT_NE(ref, stereo_refine(d, w, h));  // the variants differ on this map
  }
  // keep_best reads 4-byte words.
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("in", 1, 4);
  AxisFifo& out = eng.make_fifo("out", 1, 4);
  StereoRefineConfig cfg;
  cfg.uniqueness = StereoUniqueness::kKeepBest;
  EXPECT_THROW(StereoRefineCore(cfg, in, out), std::invalid_argument);
}

TEST(StereoRefineCore, StreamsAtTheInputRateWithARowPipelineLatency) {
  const unsigned w = 64, h = 16, interval = 4;  // a disparity every h = 4 cycles (Pl = 8)
  const auto d = noisy_map(w, h, 5);
  const CoreRun r = run_core(w, h, d, interval);
  EXPECT_EQ(r.out, stereo_refine(d, w, h));
  // First output after rows 0..2 are in (3 rows of input) and filled (2*m cycles).
  EXPECT_GE(r.first_out, (3ull * w - 1) * interval + 2 * w);
  EXPECT_LE(r.first_out, (3ull * w) * interval + 2 * w + 8);
  // The frame ends 2*m (fill) + 3 rows (median rows n-3..n-1) after the last input.
  EXPECT_LE(r.cycles, uint64_t(w) * h * interval + 2 * w + 3 * w + 16);
}

}  // namespace
