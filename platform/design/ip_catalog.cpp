// The one place an IP type is registered with the block-design builder: its type name (the
// value of bd.<instance>.type) and the factory its folder provides (<ip>_block.cpp). An IP
// left out of the build (ZVP_IPS) is left out here.
#include "platform/design/ip_catalog.h"

#include <stdexcept>
#include <utility>

namespace zvp {
namespace bd {

std::unique_ptr<IpBlock> make_traffic_gen_block();
#ifdef ZVP_HAS_IP_axi_dma
std::unique_ptr<IpBlock> make_axi_dma_block();
#endif
#ifdef ZVP_HAS_IP_axi_timer
std::unique_ptr<IpBlock> make_axi_timer_block();
#endif
#ifdef ZVP_HAS_IP_axi_vdma
std::unique_ptr<IpBlock> make_axi_vdma_block();
#endif
#ifdef ZVP_HAS_IP_axis_infra
std::unique_ptr<IpBlock> make_axis_combiner_block();
#endif
#ifdef ZVP_HAS_IP_iim
std::unique_ptr<IpBlock> make_iim_block();
std::unique_ptr<IpBlock> make_iim_stream_tb_block();
#endif
#ifdef ZVP_HAS_IP_video
std::unique_ptr<IpBlock> make_axi_iic_block();
std::unique_ptr<IpBlock> make_camera_block();
std::unique_ptr<IpBlock> make_video_out_block();
#endif

namespace {
using Entry = std::pair<const char*, IpFactory>;
const std::vector<Entry>& catalog() {
  static const std::vector<Entry> c = {
      {"traffic_gen", make_traffic_gen_block},
#ifdef ZVP_HAS_IP_video
      {"axi_iic", make_axi_iic_block},
#endif
#ifdef ZVP_HAS_IP_axi_dma
      {"axi_dma", make_axi_dma_block},
#endif
#ifdef ZVP_HAS_IP_axi_timer
      {"axi_timer", make_axi_timer_block},
#endif
#ifdef ZVP_HAS_IP_axi_vdma
      {"axi_vdma", make_axi_vdma_block},
#endif
#ifdef ZVP_HAS_IP_axis_infra
      {"axis_combiner", make_axis_combiner_block},
#endif
#ifdef ZVP_HAS_IP_video
      {"camera", make_camera_block},
#endif
#ifdef ZVP_HAS_IP_iim
      {"iim", make_iim_block},
      {"iim_stream_tb", make_iim_stream_tb_block},
#endif
#ifdef ZVP_HAS_IP_video
      {"video_out", make_video_out_block},
#endif
  };
  return c;
}
}  // namespace

std::vector<std::string> ip_types() {
  std::vector<std::string> v;
  for (const auto& e : catalog()) v.push_back(e.first);
  return v;
}

std::unique_ptr<IpBlock> make_ip(const std::string& type) {
  for (const auto& e : catalog())
    if (type == e.first) return e.second();
  throw std::logic_error("bd::make_ip: unknown IP type " + type);
}

}  // namespace bd
}  // namespace zvp
