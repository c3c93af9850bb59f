# Connected component analysis (thesis chapter 4): cca2d (2D-table design, Figure 4.7) and
# cca1s (one-scan design, Figure 4.15).
if(TARGET zvp_ip_cca_2dtable_sc AND TARGET zvp_ip_axi_dma_sc)
  zvp_scenario(cca2d zvp_ip_cca_2dtable_sc zvp_ip_axi_dma_sc zvp_opencv)
  target_compile_definitions(cca2d PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
if(TARGET zvp_ip_cca_onescan_sc AND TARGET zvp_ip_axi_dma_sc AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cca1s.cpp)
  zvp_scenario(cca1s zvp_ip_cca_onescan_sc zvp_ip_axi_dma_sc zvp_opencv)
  target_compile_definitions(cca1s PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
