add_library(zvp_ip_axi_dma STATIC axi_datamover.cpp axi_dma_core.cpp)
target_link_libraries(zvp_ip_axi_dma PUBLIC zvp_sim)

# SystemC shell.
add_library(zvp_ip_axi_dma_sc STATIC axi_dma.cpp axi_dma_block.cpp)
target_link_libraries(zvp_ip_axi_dma_sc PUBLIC zvp_ip_axi_dma zvp_platform)
