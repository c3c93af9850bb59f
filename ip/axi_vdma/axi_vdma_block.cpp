// The AXI VDMA as a block-design IP (type axi_vdma); interfaces in platform/design/dma_block.h.
#include "ip/axi_vdma/axi_vdma.h"
#include "platform/design/dma_block.h"

namespace zvp {
namespace bd {

std::unique_ptr<IpBlock> make_axi_vdma_block() {
  return std::make_unique<DmaBlock<AxiVdma, AxiVdmaConfig, read_axi_vdma_config>>();
}

}  // namespace bd
}  // namespace zvp
