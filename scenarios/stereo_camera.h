// The stereo system of scenarios/stereo.cpp fed by the capture path of thesis Figure 3.5
// (stereo.source = camera): two OV7670-like cameras (640x480 YCbCr 4:2:2 at their pixel clock)
// -> Capture modules keeping the luma Y -> AxisCdc -> VDMA0 / VDMA1 S2MM on S_AXI_HP0 / HP1
// (three frame stores each, circular: triple buffering); the MM2S channels of the same VDMAs
// feed the pipeline (the PS-rectified ping-pong frames, or the latest captured frames in the
// hw variant); VDMA2 on S_AXI_HP2 writes the disparity stream (S2MM) and reads the refined map
// to the video output (MM2S, parked on the last complete frame) through an AxisCdc.
// This path is still wired here rather than from a block design; its firmware uses the PS
// pieces of firmware/apps/stereo (timer, accelerator, refinement) through the same kind of
// parameter table.
#pragma once
#include <memory>

#include <systemc>

#include "firmware/apps/stereo/stereo_app.h"
#include "platform/sc/scenario.h"

namespace zvp {

class StereoCameraImpl;

class StereoCamera {
 public:
  // `p`: the system keys read by the scenario (frames, images, calibration, variant ...);
  // `fifo`: the stream FIFO depth between the cores.
  StereoCamera(ScenarioEnv& env, fw::StereoAppParams& p, unsigned fifo);
  ~StereoCamera();
  void trace(sc_core::sc_trace_file* tf);
  void finish();

 private:
  std::unique_ptr<StereoCameraImpl> impl_;
};

}  // namespace zvp
