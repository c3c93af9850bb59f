add_library(zvp_ip_axi_cdma STATIC axi_cdma_core.cpp)
target_link_libraries(zvp_ip_axi_cdma PUBLIC zvp_ip_axi_dma zvp_sim)

# SystemC shell.
add_library(zvp_ip_axi_cdma_sc STATIC axi_cdma.cpp)
target_link_libraries(zvp_ip_axi_cdma_sc PUBLIC zvp_ip_axi_cdma zvp_platform)
