// SystemC side of the video path: the AXI IIC register stub as an AXI4-Lite slave, and the
// config readers of the camera and the video output.
#pragma once
#include <string>
#include <utility>
#include <vector>
#include <systemc>

#include "ip/video/video_core.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/reg_target.h"

namespace zvp {

class Config;

CameraConfig read_camera_config(Config& cfg, const std::string& section,
                                const CameraConfig& defaults = CameraConfig());
VideoOutConfig read_video_out_config(Config& cfg, const std::string& section,
                                     const VideoOutConfig& defaults = VideoOutConfig());

class AxiIic final : public sc_core::sc_module {
 public:
  AxiIic(sc_core::sc_module_name name, ClockDomain& dom);
  AxiIicStub core;
  RegTarget s_axi_lite;
};

// The camera and the video output as named modules of a block design (types camera and
// video_out): the core runs in its pixel clock's domain.
class Camera final : public sc_core::sc_module {
 public:
  Camera(sc_core::sc_module_name n, const CameraConfig& c, AxisFifo* m_axis, std::vector<uint8_t> luma)
      : sc_module(n), cfg(c), core(c, m_axis, std::move(luma)) {}
  const CameraConfig cfg;
  CameraCore core;
};

class VideoOut final : public sc_core::sc_module {
 public:
  VideoOut(sc_core::sc_module_name n, const VideoOutConfig& c, AxisFifo* s_axis)
      : sc_module(n), cfg(c), core(c, s_axis) {}
  const VideoOutConfig cfg;
  VideoOutCore core;
};

}  // namespace zvp
