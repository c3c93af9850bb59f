// The AXI DMA as a block-design IP (type axi_dma); interfaces in platform/design/dma_block.h.
#include "ip/axi_dma/axi_dma.h"
#include "platform/design/dma_block.h"

namespace zvp {
namespace bd {

std::unique_ptr<IpBlock> make_axi_dma_block() {
  return std::make_unique<DmaBlock<AxiDma, AxiDmaConfig, read_axi_dma_config>>();
}

}  // namespace bd
}  // namespace zvp
