// Camera source, video timing + AXI4-Stream-to-video-out, IIC register stub: frame timing to
// the clock, TUSER/TLAST placement, lost pixels, lock and underflow accounting.
#include <gtest/gtest.h>

#include <vector>

#include "ip/video/video_core.h"

using namespace zvp;

namespace {

CameraConfig small_cam() {
  CameraConfig c;
  c.width = 16;
  c.height = 4;
  c.h_blank = 6;
  c.v_blank = 2;
  return c;
}

VideoOutConfig small_vid() {
  VideoOutConfig v;
  v.h_active = 16;
  v.h_fp = 1;
  v.h_sync = 2;
  v.h_bp = 1;
  v.v_active = 4;
  v.v_fp = 1;
  v.v_sync = 1;
  v.v_bp = 1;
  return v;
}

}  // namespace

TEST(Camera, FramePeriodIsActivePlusBlankingAndMarksFrameAndLines) {
  CameraConfig c = small_cam();
  c.frames = 3;
  AxisFifo out("cam", 2, 4);
  CameraCore cam(c, &out);
  VectorSink sink(out);
  CycleEngine eng;
  eng.add(&cam);
  eng.add(&sink);
  eng.add(&out);
  eng.run_until([&] { return cam.idle() && out.occupancy() == 0 && sink.beats.size() >= 192; },
                10000);
  ASSERT_EQ(sink.beats.size(), 3u * 16 * 4);
  ASSERT_EQ(cam.sof_cycles.size(), 3u);
  EXPECT_EQ(cam.sof_cycles[1] - cam.sof_cycles[0], uint64_t(16 + 6) * (4 + 2));
  for (size_t i = 0; i < sink.beats.size(); ++i) {
    const unsigned f = unsigned(i / 64), y = unsigned(i % 64 / 16), x = unsigned(i % 16);
    EXPECT_EQ(sink.beats[i].user & 1, (x == 0 && y == 0) ? 1u : 0u);
    EXPECT_EQ(sink.beats[i].last, x == 15);
    EXPECT_EQ(sink.beats[i].data[0], cam.pixel(f, x, y));
  }
  // One line: 16 beats on consecutive clocks, then 6 blank clocks.
  EXPECT_EQ(sink.cycles[16] - sink.cycles[15], 7u);
  EXPECT_EQ(cam.pixels_lost, 0u);
}

TEST(Camera, GreyImageGivesYWithNeutralChroma) {
  CameraConfig c = small_cam();
  std::vector<uint8_t> img(64);
  for (unsigned i = 0; i < 64; ++i) img[i] = static_cast<uint8_t>(i * 4);
  AxisFifo out("cam", 2, 4);
  CameraCore cam(c, &out, img);
  EXPECT_EQ(cam.pixel(0, 3, 2), (128u << 8) | (2 * 16 + 3) * 4);
  EXPECT_THROW(CameraCore(c, &out, std::vector<uint8_t>(10)), std::invalid_argument);
}

// Starved output side: a sink taking one beat every 2 clocks cannot keep up with a camera,
// which cannot wait: half the pixels of each line are lost and every frame is damaged.
TEST(Camera, ACameraCannotBeStalledAndLosesPixels) {
  CameraConfig c = small_cam();
  c.frames = 2;
  c.h_blank = 0;
  c.v_blank = 0;
  AxisFifo out("cam", 2, 2);
  CameraCore cam(c, &out);
  VectorSink sink(out, 4);
  CycleEngine eng;
  eng.add(&cam);
  eng.add(&sink);
  eng.add(&out);
  eng.run_until([&] { return cam.idle(); }, 10000);
  EXPECT_EQ(cam.pixels_sent + cam.pixels_lost, 2u * 64);
  EXPECT_GT(cam.pixels_lost, 0u);
  EXPECT_EQ(cam.frames_damaged, 2u);
  EXPECT_EQ(out.stall_cycles, 0u) << "a camera never waits on a full stream";
}

TEST(Camera, BadConfigNamesTheParameter) {
  CameraConfig c;
  c.width = 641;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width = 641"), std::string::npos) << e.what();
  }
}

// A stream that always has data: the first start of frame arrives after the timing's first
// frame started, so the bridge locks one frame later and then shows every frame; the timing
// is h_total x v_total clocks per frame.
TEST(VideoOut, LocksOnStartOfFrameAndShowsEveryFrame) {
  VideoOutConfig v = small_vid();
  AxisFifo in("vid", 2, 4);
  CameraConfig c = small_cam();
  c.h_blank = 0;
  c.v_blank = 0;
  AxisFifo dummy("d", 2, 1);
  CameraCore golden(c, &dummy);
  std::vector<AxisBeat> frames;
  for (unsigned f = 0; f < 3; ++f)
    for (unsigned y = 0; y < 4; ++y)
      for (unsigned x = 0; x < 16; ++x) {
        AxisBeat b;
        b.data[0] = golden.pixel(f, x, y);
        b.user = x == 0 && y == 0;
        b.last = x == 15;
        frames.push_back(b);
      }
  VectorSource src(in, frames);
  VideoOutCore vo(v, &in);
  CycleEngine eng;
  eng.add(&src);
  eng.add(&vo);
  eng.add(&in);
  const uint64_t frame = uint64_t(v.h_total()) * v.v_total();
  eng.run_until([&] { return vo.frames_timed >= 4; }, 100000);
  EXPECT_EQ(vo.frames_shown, 3u);
  EXPECT_EQ(vo.frames_bad, 1u) << "the frame before the lock";
  EXPECT_EQ(vo.late_lines, 0u);
  EXPECT_EQ(vo.eol_errors, 0u);
  ASSERT_EQ(vo.frame_done_cycles.size(), 3u);
  EXPECT_EQ(vo.frame_done_cycles[1] - vo.frame_done_cycles[0], frame);
  for (unsigned y = 0; y < 4; ++y)
    for (unsigned x = 0; x < 16; ++x)
      EXPECT_EQ(vo.last_frame()[y * 16 + x], golden.pixel(2, x, y) & 0xFF);
}

// Starved input: beats arrive one every 2 clocks, slower than the pixel clock: the first
// line underflows, lock is lost, and the frame counts as bad with its late line.
TEST(VideoOut, StarvedStreamCountsLateLinesAndUnderflows) {
  VideoOutConfig v = small_vid();
  AxisFifo in("vid", 2, 2);
  std::vector<AxisBeat> beats(64);
  for (unsigned i = 0; i < 64; ++i) {
    beats[i].user = i == 0;
    beats[i].last = i % 16 == 15;
  }
  VectorSource src(in, beats, 2);
  VideoOutCore vo(v, &in);
  CycleEngine eng;
  eng.add(&src);
  eng.add(&vo);
  eng.add(&in);
  eng.run_until([&] { return vo.frames_timed >= 2; }, 100000);
  EXPECT_EQ(vo.frames_shown, 0u);
  EXPECT_EQ(vo.frames_bad, 2u);
  EXPECT_GE(vo.late_lines, 1u);
  EXPECT_GE(vo.underflow_pixels, 1u);
  EXPECT_EQ(vo.underflow_pixels, in.starve_cycles);
}

TEST(AxiIic, RegistersAnswerWithPg090ResetValuesAndSoftResetRestoresThem) {
  AxiIicStub iic;
  uint32_t v = 0;
  ASSERT_EQ(iic.regs().read(axi_iic::kSr, v), RegStatus::Ok);
  EXPECT_EQ(v, axi_iic::kSrResetValue);
  ASSERT_EQ(iic.regs().write(axi_iic::kCr, 0x1), RegStatus::Ok);
  iic.regs().read(axi_iic::kCr, v);
  EXPECT_EQ(v, 0x1u);
  iic.regs().write(axi_iic::kSoftr, axi_iic::kSoftrKey);
  iic.regs().read(axi_iic::kCr, v);
  EXPECT_EQ(v, 0u);
  EXPECT_EQ(iic.regs().read(0x200, v), RegStatus::AddressError);
}
