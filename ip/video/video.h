// SystemC side of the video path: the AXI IIC register stub as an AXI4-Lite slave, and the
// config readers of the camera and the video output.
#pragma once
#include <string>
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

}  // namespace zvp
