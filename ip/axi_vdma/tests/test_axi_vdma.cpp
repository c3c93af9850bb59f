// AXI VDMA (PG020): register semantics, frame/line addressing with stride, TUSER/TLAST,
// frame stores in circular and park mode, frame-count interrupt, EOL errors, exact timing,
// and the four-channel stride-4 row interleave of the integral-image system.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "ip/axi_vdma/axi_vdma_core.h"
#include "platform/sim/stats.h"

using namespace zvp;
using namespace zvp::axi_vdma;

namespace {
constexpr uint64_t kBase = 0x01000000;

struct Rig {
  explicit Rig(AxiVdmaConfig c = {}, unsigned lat = 10, unsigned sink_k = 1, size_t mem = 1 << 20)
      : memory(kBase, mem, lat),
        out("mm2s", c.mm2s_stream_bits / 8, 2),
        in("s2mm", c.s2mm_stream_bits / 8, 2),
        v(c, &memory, &memory, &out, &in),
        sink(out, sink_k) {
    eng.add(&v);
    eng.add(&sink);
    eng.add(&out);
    eng.add(&in);
    for (size_t i = 0; i < mem; ++i) memory.bytes()[i] = static_cast<uint8_t>(i * 5 + (i >> 7));
  }
  uint32_t rd(uint32_t off) {
    uint32_t x = 0;
    EXPECT_EQ(v.regs().read(off, x), RegStatus::Ok);
    return x;
  }
  void wr(uint32_t off, uint32_t x) { EXPECT_EQ(v.regs().write(off, x), RegStatus::Ok); }
  // PG020 programming order: VDMACR, start addresses, stride, HSIZE, then VSIZE (starts).
  void mm2s(uint32_t cr, std::vector<uint64_t> addrs, uint32_t h, uint32_t vs, uint32_t stride) {
    wr(kMm2sVdmacr, cr | kCrRs);
    for (size_t i = 0; i < addrs.size(); ++i)
      wr(mm2s_start_address(i + 1), static_cast<uint32_t>(addrs[i]));
    wr(kMm2sFrmdlyStride, stride);
    wr(kMm2sHsize, h);
    wr(kMm2sVsize, vs);
  }
  void s2mm(uint32_t cr, std::vector<uint64_t> addrs, uint32_t h, uint32_t vs, uint32_t stride) {
    wr(kS2mmVdmacr, cr | kCrRs);
    for (size_t i = 0; i < addrs.size(); ++i)
      wr(s2mm_start_address(i + 1), static_cast<uint32_t>(addrs[i]));
    wr(kS2mmFrmdlyStride, stride);
    wr(kS2mmHsize, h);
    wr(kS2mmVsize, vs);
  }
  uint8_t* mem(uint64_t a) { return memory.bytes().data() + (a - kBase); }
  // Stream bytes split into lines at TLAST; each line remembers whether it began with TUSER.
  struct Line {
    std::vector<uint8_t> bytes;
    bool sof = false;
  };
  std::vector<Line> lines(const std::vector<AxisBeat>& beats, unsigned w) const {
    std::vector<Line> ls(1);
    for (const auto& b : beats) {
      if (ls.back().bytes.empty()) ls.back().sof = b.user & 1;
      else EXPECT_EQ(b.user & 1, 0u);
      const uint8_t* p = reinterpret_cast<const uint8_t*>(b.data.data());
      for (unsigned i = 0; i < w; ++i)
        if ((b.keep >> i) & 1) ls.back().bytes.push_back(p[i]);
      if (b.last) ls.emplace_back();
    }
    ls.pop_back();
    return ls;
  }
  CycleEngine eng;
  FixedLatencyMemory memory;
  AxisFifo out, in;
  AxiVdmaCore v;
  VectorSink sink;
};

// Beats of `frames` frames of vs lines of h bytes, TUSER on the first beat of each frame.
std::vector<AxisBeat> video(unsigned frames, unsigned h, unsigned vs, unsigned w,
                            std::vector<uint8_t>* bytes) {
  std::vector<AxisBeat> out;
  for (unsigned f = 0; f < frames; ++f)
    for (unsigned y = 0; y < vs; ++y)
      for (unsigned x = 0; x < h; x += w) {
        AxisBeat b;
        const unsigned n = std::min(w, h - x);
        uint8_t* p = reinterpret_cast<uint8_t*>(b.data.data());
        for (unsigned i = 0; i < n; ++i) {
          p[i] = static_cast<uint8_t>(f * 71 + y * 13 + x + i);
          if (bytes) bytes->push_back(p[i]);
        }
        b.keep = (1ull << n) - 1;
        b.last = x + w >= h;
        b.user = (y == 0 && x == 0) ? 1 : 0;
        out.push_back(b);
      }
  return out;
}
}  // namespace

TEST(AxiVdma, ResetValues) {
  Rig r;
  EXPECT_EQ(r.rd(kMm2sVdmacr), 0x00010002u);
  EXPECT_EQ(r.rd(kMm2sVdmasr), 0x00010001u);
  EXPECT_EQ(r.rd(kS2mmVdmacr), 0x00010002u);
  EXPECT_EQ(r.rd(kS2mmVdmasr), 0x00010001u);
  EXPECT_EQ(r.rd(kParkPtrReg), 0u);
  EXPECT_EQ(r.rd(kVdmaVersion), kVersionValue);
  EXPECT_EQ(r.rd(kMm2sVsize), 0u);
  r.wr(kMm2sVdmasr, 0xFFFFFFFF);
  EXPECT_EQ(r.rd(kMm2sVdmasr), 0x00010001u);
  r.wr(mm2s_start_address(4), 0x1234);  // only 3 frame stores configured
  EXPECT_EQ(r.rd(mm2s_start_address(4)), 0u);
  r.wr(kParkPtrReg, 0xFFFFFFFF);  // frame-store fields are read only
  EXPECT_EQ(r.rd(kParkPtrReg), 0x00001F1Fu);
  uint32_t x;
  EXPECT_EQ(r.v.regs().read(0x08, x), RegStatus::AddressError);
}

TEST(AxiVdma, Mm2sFrameLinesStrideTuserTlast) {
  AxiVdmaConfig c;
  c.mm2s_stream_bits = 32;
  Rig r(c);
  const uint32_t h = 100, vs = 5, stride = 128;
  r.mm2s(kCrFrameCntEn | kCrFrmCntIrqEn, {kBase + 0x1000}, h, vs, stride);
  r.eng.run_until([&] { return r.v.mm2s_frames == 1; }, 10000);
  r.eng.run_until([&] { return r.sink.beats.size() == vs * 25; }, 100);
  const auto ls = r.lines(r.sink.beats, 4);
  ASSERT_EQ(ls.size(), vs);
  for (unsigned y = 0; y < vs; ++y) {
    EXPECT_EQ(ls[y].sof, y == 0);
    const uint8_t* p = r.mem(kBase + 0x1000 + y * stride);
    EXPECT_EQ(ls[y].bytes, std::vector<uint8_t>(p, p + h)) << "line " << y;
  }
  // FrameCntEn with IRQFrameCount = 1: FrmCnt_Irq, counter reloaded, channel halted.
  r.eng.step();
  EXPECT_EQ(r.rd(kMm2sVdmasr), 0x00010000u | kSrFrmCntIrq | kSrHalted);
  EXPECT_TRUE(r.v.mm2s_introut());
  r.wr(kMm2sVdmasr, kSrFrmCntIrq);
  EXPECT_FALSE(r.v.mm2s_introut());
}

TEST(AxiVdma, VsizeWriteStarts) {
  Rig r;
  r.wr(kMm2sVdmacr, kCrRs);
  r.wr(mm2s_start_address(1), kBase);
  r.wr(kMm2sHsize, 64);
  r.wr(kMm2sFrmdlyStride, 64);
  for (int i = 0; i < 100; ++i) r.eng.step();
  EXPECT_TRUE(r.sink.beats.empty());
  EXPECT_EQ(r.rd(kMm2sVdmasr) & kSrHalted, 0u);  // running, waiting for VSIZE
  r.wr(kMm2sVsize, 2);
  r.eng.run_until([&] { return r.v.mm2s_frames == 1; }, 1000);
  EXPECT_EQ(r.v.mm2s_frames, 1u);
}

TEST(AxiVdma, VsizeWhileHaltedIgnored) {
  Rig r;
  r.wr(mm2s_start_address(1), kBase);
  r.wr(kMm2sHsize, 64);
  r.wr(kMm2sFrmdlyStride, 64);
  r.wr(kMm2sVsize, 2);
  for (int i = 0; i < 100; ++i) r.eng.step();
  EXPECT_TRUE(r.sink.beats.empty());
  EXPECT_EQ(r.rd(kMm2sVdmasr), kSrResetValue);
}

TEST(AxiVdma, CircularFrameStoresAndFrameCount) {
  Rig r;
  const uint64_t fb[3] = {kBase, kBase + 0x4000, kBase + 0x8000};
  const uint32_t h = 64, vs = 3;
  r.mm2s(kCrCircularPark | kCrFrameCntEn | (4u << kCrIrqFrameCountShift),
         {fb[0], fb[1], fb[2]}, h, vs, h);
  r.eng.run_until([&] { return r.v.mm2s_frames == 4; }, 100000);
  r.eng.run_until([&] { return r.sink.beats.size() == 4 * vs * 8; }, 100);
  const auto ls = r.lines(r.sink.beats, 4 * 2);
  ASSERT_EQ(ls.size(), 4 * vs);
  for (unsigned f = 0; f < 4; ++f)
    for (unsigned y = 0; y < vs; ++y) {
      const uint8_t* p = r.mem(fb[f % 3] + y * h);
      EXPECT_EQ(ls[f * vs + y].bytes, std::vector<uint8_t>(p, p + h));
      EXPECT_EQ(ls[f * vs + y].sof, y == 0);
    }
  r.eng.step();
  EXPECT_TRUE(r.rd(kMm2sVdmasr) & kSrFrmCntIrq);
  EXPECT_TRUE(r.rd(kMm2sVdmasr) & kSrHalted);
  EXPECT_EQ((r.rd(kParkPtrReg) >> kParkRdStoreShift) & 0x1F, 1u);  // next store: 4 % 3
}

TEST(AxiVdma, ParkModeRepeatsOneStore) {
  Rig r;
  const uint64_t fb[3] = {kBase, kBase + 0x4000, kBase + 0x8000};
  r.wr(kParkPtrReg, 2u << kParkRdRefShift);
  r.mm2s(kCrFrameCntEn | (2u << kCrIrqFrameCountShift), {fb[0], fb[1], fb[2]}, 64, 2, 64);
  r.eng.run_until([&] { return r.v.mm2s_frames == 2; }, 100000);
  r.eng.run_until([&] { return r.sink.beats.size() == 2 * 2 * 8; }, 100);
  const auto ls = r.lines(r.sink.beats, 8);
  ASSERT_EQ(ls.size(), 4u);
  for (unsigned i = 0; i < 4; ++i) {
    const uint8_t* p = r.mem(fb[2] + (i % 2) * 64);
    EXPECT_EQ(ls[i].bytes, std::vector<uint8_t>(p, p + 64));
  }
  EXPECT_EQ((r.rd(kParkPtrReg) >> kParkRdStoreShift) & 0x1F, 2u);
}

TEST(AxiVdma, S2mmFramesToStoresWithStride) {
  AxiVdmaConfig c;
  c.s2mm_stream_bits = 32;
  Rig r(c);
  const uint32_t h = 40, vs = 6, stride = 64;
  std::vector<uint8_t> bytes;
  auto beats = video(2, h, vs, 4, &bytes);
  // Junk before the first start of frame is dropped.
  AxisBeat junk;
  junk.data[0] = 0xDEADBEEF;
  beats.insert(beats.begin(), 3, junk);
  VectorSource src(r.in, beats);
  r.eng.add(&src);
  const uint64_t fb[2] = {kBase + 0x10000, kBase + 0x20000};
  r.s2mm(kCrCircularPark | kCrFrameCntEn | (2u << kCrIrqFrameCountShift) | kCrFrmCntIrqEn,
         {fb[0], fb[1]}, h, vs, stride);
  r.eng.run_until([&] { return r.v.s2mm_frames == 2; }, 100000);
  ASSERT_EQ(r.v.s2mm_frames, 2u);
  for (unsigned f = 0; f < 2; ++f)
    for (unsigned y = 0; y < vs; ++y) {
      const uint8_t* p = r.mem(fb[f] + y * stride);
      const auto* q = bytes.data() + (f * vs + y) * h;
      EXPECT_EQ(std::vector<uint8_t>(p, p + h), std::vector<uint8_t>(q, q + h));
    }
  EXPECT_EQ(r.v.s2mm_mover().dropped_beats, 3u);
  EXPECT_TRUE(r.v.s2mm_introut());
  EXPECT_EQ(r.rd(kS2mmVdmasr) & (kSrEolEarlyErr | kSrEolLateErr), 0u);
}

TEST(AxiVdma, S2mmEolEarlyAndLate) {
  AxiVdmaConfig c;
  c.s2mm_stream_bits = 32;
  Rig r(c);
  // Line 0: 32 bytes (TLAST early for HSIZE 40); line 1: 48 bytes (no TLAST at 40).
  std::vector<AxisBeat> beats;
  for (unsigned n : {8u, 12u})
    for (unsigned i = 0; i < n; ++i) {
      AxisBeat b;
      b.data[0] = 0x01010101u * (i + 1);
      b.user = (beats.empty()) ? 1 : 0;
      b.last = i + 1 == n;
      beats.push_back(b);
    }
  VectorSource src(r.in, beats);
  r.eng.add(&src);
  r.s2mm(kCrFrameCntEn | kCrErrIrqEn, {kBase}, 40, 2, 64);
  r.eng.run_until([&] { return r.v.s2mm_frames == 1; }, 10000);
  EXPECT_EQ(r.rd(kS2mmVdmasr) & (kSrEolEarlyErr | kSrEolLateErr | kSrErrIrq),
            kSrEolEarlyErr | kSrEolLateErr | kSrErrIrq);
  EXPECT_EQ(r.v.eol_early, 1u);
  EXPECT_EQ(r.v.eol_late, 1u);
  EXPECT_EQ(r.v.s2mm_mover().dropped_beats, 2u);  // beyond HSIZE on line 1
  r.wr(kS2mmVdmasr, kSrEolEarlyErr | kSrEolLateErr | kSrErrIrq);  // non-fatal errors are W1C
  EXPECT_EQ(r.rd(kS2mmVdmasr) & (kSrEolEarlyErr | kSrEolLateErr | kSrErrIrq), 0u);
}

TEST(AxiVdma, HsizeZeroIsVdmaIntErr) {
  Rig r;
  r.mm2s(kCrErrIrqEn, {kBase}, 0, 4, 64);
  r.eng.step();
  r.eng.step();
  EXPECT_EQ(r.rd(kMm2sVdmasr) & 0xFFFF, kSrHalted | kSrVdmaIntErr | kSrErrIrq);
  EXPECT_TRUE(r.v.mm2s_introut());
  EXPECT_EQ(r.rd(kMm2sVdmacr) & kCrRs, 0u);
}

TEST(AxiVdma, DecodeErrorHalts) {
  Rig r({}, 10, 1, 1 << 16);
  r.mm2s(0, {kBase + (1 << 20)}, 256, 4, 256);
  r.eng.run_until([&] { return (r.rd(kMm2sVdmasr) & kSrHalted) != 0; }, 10000);
  EXPECT_EQ(r.rd(kMm2sVdmasr) & 0xFFFF, kSrHalted | kSrVdmaDecErr | kSrErrIrq);
  EXPECT_FALSE(r.v.mm2s_introut());  // Err_IrqEn off
}

TEST(AxiVdma, SoftReset) {
  Rig r;
  r.mm2s(0, {kBase}, 0, 4, 64);  // latch VDMAIntErr
  r.eng.step();
  r.wr(kMm2sVdmacr, kCrReset);
  r.eng.step();
  EXPECT_EQ(r.rd(kMm2sVdmacr), kCrResetValue);
  EXPECT_EQ(r.rd(kMm2sVdmasr), kSrResetValue);
}

// 8-byte stream = memory width, lines of 512 bytes contiguous (stride = HSIZE): the line
// commands keep the read channel busy, so the frame streams like one 2 KB transfer:
// done = L + 16 + N - 1 for N = 256 beats.
TEST(AxiVdma, Mm2sFrameTimingExact) {
  AxiVdmaConfig c;
  c.mm2s_stream_bits = 64;
  const unsigned lat = 12;
  Rig r(c, lat);
  r.mm2s(kCrFrameCntEn, {kBase}, 512, 4, 512);
  r.eng.run_until([&] { return r.v.mm2s_frames == 1; }, 10000);
  EXPECT_EQ(r.v.mm2s_last_frame_cycle, lat + 16 + 256 - 1u);
  EXPECT_EQ(r.v.mm2s_mover().bursts, 16u);
}

// Throttled output, sink every 3 cycles, depth-2 stream (see the AXI DMA test for the
// derivation): the last beat leaves at 18 + L + 3 (N - 3).
TEST(AxiVdma, Mm2sThrottledOutput) {
  AxiVdmaConfig c;
  c.mm2s_stream_bits = 64;
  const unsigned lat = 12, k = 3;
  Rig r(c, lat, k);
  r.mm2s(kCrFrameCntEn, {kBase}, 256, 2, 256);
  const uint64_t n = 64;
  r.eng.run_until([&] { return r.v.mm2s_frames == 1; }, 10000);
  const uint64_t done = 18 + lat + k * (n - 3);
  EXPECT_EQ(r.v.mm2s_last_frame_cycle, done);
  const auto& m = r.v.mm2s_mover();
  EXPECT_EQ(m.beats + m.stream_stall_cycles + m.data_wait_cycles, done + 1);
  EXPECT_EQ(m.stream_stall_cycles, r.out.stall_cycles);
}

// Starved input, one beat every 3 cycles: the frame ends 16 + L after the last beat (popped at
// 3(N-1)+1); the channel waited 2N-1 cycles for beats.
TEST(AxiVdma, S2mmStarvedInput) {
  AxiVdmaConfig c;
  c.s2mm_stream_bits = 64;
  const unsigned lat = 12, k = 3;
  Rig r(c, lat);
  VectorSource src(r.in, video(1, 512, 2, 8, nullptr), k);
  r.eng.add(&src);
  r.s2mm(kCrFrameCntEn, {kBase}, 512, 2, 512);
  const uint64_t n = 128;
  r.eng.run_until([&] { return r.v.s2mm_frames == 1; }, 10000);
  EXPECT_EQ(r.v.s2mm_last_frame_cycle, k * (n - 1) + 1 + 16 + lat);
  EXPECT_EQ(r.v.s2mm_mover().stream_wait_cycles, 2 * n - 1);
}

// The integral-image system: four VDMA read channels with stride = 4 rows, channel k reading
// rows k, k+4, k+8, ..., two adjacent 8-bit pixels per 16-bit beat; four write channels put
// the rows back at the same interleave.
TEST(AxiVdma, FourChannelStrideFourInterleave) {
  const unsigned w = 64, h = 16, nch = 4;
  FixedLatencyMemory mem(kBase, 1 << 16, 8, 16);
  for (unsigned i = 0; i < w * h; ++i) mem.bytes()[i] = static_cast<uint8_t>(i * 3 + i / w);
  AxiVdmaConfig c;
  c.mm2s_stream_bits = 16;
  c.s2mm_stream_bits = 16;
  c.num_fstores = 1;
  CycleEngine eng;
  std::vector<std::unique_ptr<AxisFifo>> rd, wrs;
  std::vector<std::unique_ptr<AxiVdmaCore>> v;
  std::vector<std::unique_ptr<VectorSink>> sinks;
  for (unsigned k = 0; k < nch; ++k) {
    rd.push_back(std::make_unique<AxisFifo>("rd" + std::to_string(k), 2, 4));
    wrs.push_back(std::make_unique<AxisFifo>("wr" + std::to_string(k), 2, 4));
  }
  for (unsigned k = 0; k < nch; ++k) {
    v.push_back(std::make_unique<AxiVdmaCore>(c, &mem, &mem, rd[k].get(), wrs[k].get()));
    sinks.push_back(std::make_unique<VectorSink>(*rd[k]));
    eng.add(v[k].get());
    eng.add(sinks[k].get());
    eng.add(rd[k].get());
    eng.add(wrs[k].get());
    RegBank& r = v[k]->regs();
    r.write(kMm2sVdmacr, kCrRs | kCrFrameCntEn);
    r.write(mm2s_start_address(1), static_cast<uint32_t>(kBase + k * w));
    r.write(kMm2sFrmdlyStride, nch * w);
    r.write(kMm2sHsize, w);
    r.write(kMm2sVsize, h / nch);
  }
  eng.run_until(
      [&] {
        for (auto& s : sinks)
          if (s->beats.size() < (w / 2) * (h / nch)) return false;
        return true;
      },
      100000);
  for (unsigned k = 0; k < nch; ++k) {
    const auto& beats = sinks[k]->beats;
    ASSERT_EQ(beats.size(), (w / 2) * (h / nch));
    for (unsigned j = 0; j < h / nch; ++j) {
      const unsigned row = k + nch * j;
      for (unsigned x = 0; x < w; x += 2) {
        const AxisBeat& b = beats[j * (w / 2) + x / 2];
        const uint16_t px = static_cast<uint16_t>(mem.bytes()[row * w + x] |
                                                  (mem.bytes()[row * w + x + 1] << 8));
        EXPECT_EQ(b.data[0] & 0xFFFF, px) << "channel " << k << " row " << row << " x " << x;
        EXPECT_EQ(b.last, x + 2 == w);
        EXPECT_EQ(b.user & 1, (j == 0 && x == 0) ? 1u : 0u);
      }
    }
  }
  // Write the rows back through the four S2MM channels into a second image.
  const uint64_t out = kBase + 0x8000;
  std::vector<std::unique_ptr<VectorSource>> srcs;
  for (unsigned k = 0; k < nch; ++k) {
    srcs.push_back(std::make_unique<VectorSource>(*wrs[k], sinks[k]->beats));
    eng.add(srcs[k].get());
    RegBank& r = v[k]->regs();
    r.write(kS2mmVdmacr, kCrRs | kCrFrameCntEn);
    r.write(s2mm_start_address(1), static_cast<uint32_t>(out + k * w));
    r.write(kS2mmFrmdlyStride, nch * w);
    r.write(kS2mmHsize, w);
    r.write(kS2mmVsize, h / nch);
  }
  eng.run_until(
      [&] {
        for (auto& x : v)
          if (x->s2mm_frames < 1) return false;
        return true;
      },
      100000);
  EXPECT_EQ(std::memcmp(mem.bytes().data(), mem.bytes().data() + 0x8000, w * h), 0);
}

TEST(AxiVdma, ConfigValidation) {
  AxiVdmaConfig c;
  c.num_fstores = 17;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("num_fstores = 17"), std::string::npos);
  }
}
