// SystemC shell of the stereo Capture module (StereoCaptureCore) in the camera's pixel clock
// domain; the streams are FIFOs of that domain given by the system (s_axis from the camera,
// m_axis usually the source side of an AxisCdc towards the VDMA). The module has no register
// interface.
#pragma once
#include <string>

#include <systemc>

#include "ip/stereo_capture/stereo_capture_core.h"
#include "platform/sc/clock_domain.h"

namespace zvp {

class Config;

// Reads [section] keys (width, height) into a StereoCaptureConfig and validates it.
StereoCaptureConfig read_stereo_capture_config(Config& cfg, const std::string& section,
                                               const StereoCaptureConfig& defaults =
                                                   StereoCaptureConfig());

class StereoCapture final : public sc_core::sc_module {
 public:
  StereoCapture(sc_core::sc_module_name name, ClockDomain& dom, const StereoCaptureConfig& cfg,
                AxisFifo& s_axis, AxisFifo& m_axis);

  StereoCaptureCore core;

  // Per-cycle frame counter for the VCD (only with tracing on).
  void trace(sc_core::sc_trace_file* tf, const std::string& prefix);
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;
  double mhz() const { return dom_.mhz(); }

 private:
  ClockDomain& dom_;
  sc_core::sc_signal<uint32_t> frames_sig_{"frames"};
};

}  // namespace zvp
