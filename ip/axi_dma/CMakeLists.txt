add_library(zvp_ip_axi_dma STATIC axi_datamover.cpp axi_dma_core.cpp)
target_link_libraries(zvp_ip_axi_dma PUBLIC zvp_sim)
