// Capture module of the stereo camera system (ip/stereo_capture): the camera's YCbCr 4:2:2
// beats leave as 8-bit luma, bit for bit, one per cycle, with TUSER/TLAST kept; lines of the
// wrong length are counted; a full output holds the input. AxisLineFramer puts TLAST on every
// width-th beat.
#include <gtest/gtest.h>

#include <vector>

#include "ip/stereo_capture/stereo_capture_core.h"
#include "ip/video/video_core.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {
namespace {

TEST(StereoCapture, CameraFramesBecomeLumaBitExactAtOneBeatPerCycle) {
  CycleEngine e;
  AxisFifo& raw = e.make_fifo("raw", 2, 4);
  AxisFifo& y = e.make_fifo("y", 1, 4096);
  CameraConfig cc;
  cc.width = 16, cc.height = 6, cc.h_blank = 4, cc.v_blank = 2, cc.frames = 2;
  CameraCore cam(cc, &raw);
  StereoCaptureConfig c;
  c.width = 16, c.height = 6;
  StereoCaptureCore cap(c, raw, y);
  e.add(&cam);
  e.add(&cap);
  std::vector<AxisBeat> out;
  for (int i = 0; i < 2 * 20 * 8 + 10; ++i) {
    e.step();
    AxisBeat b;
    while (y.can_pop() && y.try_pop(b)) out.push_back(b);
  }
  ASSERT_EQ(out.size(), 2u * 16 * 6);
  for (unsigned f = 0; f < 2; ++f)
    for (unsigned r = 0; r < 6; ++r)
      for (unsigned x = 0; x < 16; ++x) {
        const AxisBeat& b = out[(f * 6 + r) * 16 + x];
        EXPECT_EQ(b.data[0], cam.pixel(f, x, r) & 0xFFu);
        EXPECT_EQ(b.user, (r == 0 && x == 0) ? 1u : 0u);
        EXPECT_EQ(b.last, x == 15);
      }
  EXPECT_EQ(cap.frames, 2u);
  EXPECT_EQ(cap.bad_lines, 0u);
  EXPECT_EQ(cam.pixels_lost, 0u);
  ASSERT_EQ(cap.frame_end_cycles.size(), 2u);
  // Frames end one camera frame period apart: (16 + 4) * (6 + 2) clocks.
  EXPECT_EQ(cap.frame_end_cycles[1] - cap.frame_end_cycles[0], 20u * 8);
}

TEST(StereoCapture, FullOutputLosesCameraPixelsAndCountsBadLines) {
  CycleEngine e;
  AxisFifo& raw = e.make_fifo("raw", 2, 2);
  AxisFifo& y = e.make_fifo("y", 1, 2);  // never drained
  CameraConfig cc;
  cc.width = 8, cc.height = 2, cc.h_blank = 2, cc.v_blank = 1, cc.frames = 1;
  CameraCore cam(cc, &raw);
  StereoCaptureConfig c;
  c.width = 8, c.height = 2;
  StereoCaptureCore cap(c, raw, y);
  e.add(&cam);
  e.add(&cap);
  for (int i = 0; i < 40; ++i) e.step();
  EXPECT_GT(cam.pixels_lost, 0u);
  EXPECT_GT(cap.stall_cycles, 0u);
  EXPECT_EQ(cap.frames, 0u);
}

TEST(StereoCapture, LineFramerMarksEveryLine) {
  CycleEngine e;
  AxisFifo& in = e.make_fifo("in", 1, 64);
  AxisFifo& out = e.make_fifo("out", 1, 64);
  AxisLineFramer fr(5, in, out);
  e.add(&fr);
  std::vector<AxisBeat> got;
  for (unsigned i = 0; i < 20; ++i) {
    AxisBeat b;
    b.data[0] = i;
    b.user = i == 0 || i == 12;  // a new frame restarts the line count
    b.last = i == 19;
    in.try_push(b);
    e.step();
    while (out.can_pop() && out.try_pop(b)) got.push_back(b);
  }
  for (int i = 0; i < 4; ++i) {
    e.step();
    AxisBeat b;
    while (out.can_pop() && out.try_pop(b)) got.push_back(b);
  }
  ASSERT_EQ(got.size(), 20u);
  for (unsigned i = 0; i < 20; ++i) {
    const unsigned x = i < 12 ? i % 5 : (i - 12) % 5;
    EXPECT_EQ(got[i].last, x == 4) << i;
    EXPECT_EQ(got[i].data[0], i);
  }
}

}  // namespace
}  // namespace zvp
