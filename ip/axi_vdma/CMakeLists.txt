add_library(zvp_ip_axi_vdma STATIC axi_vdma_core.cpp)
target_link_libraries(zvp_ip_axi_vdma PUBLIC zvp_ip_axi_dma zvp_sim)

# SystemC shells (single VDMA and the N-channel stride array).
add_library(zvp_ip_axi_vdma_sc STATIC axi_vdma.cpp axi_vdma_block.cpp)
target_link_libraries(zvp_ip_axi_vdma_sc PUBLIC zvp_ip_axi_vdma zvp_platform)
