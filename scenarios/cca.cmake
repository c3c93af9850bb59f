# Connected component analysis (thesis chapter 4): cca2d (2D-table design, Figure 4.7) and
# cca1s (one-scan design, Figure 4.15), both block designs (scenarios/designs/cca*.ini) with
# their input frames, design build and rate report in scenarios/common/cca_scenario.*.
if(TARGET zvp_ip_axi_dma_sc AND (TARGET zvp_ip_cca_2dtable_sc OR TARGET zvp_ip_cca_onescan_sc))
  add_library(zvp_cca_scenario STATIC common/cca_scenario.cpp)
  target_link_libraries(zvp_cca_scenario PUBLIC zvp_design zvp_image zvp_opencv)
  target_include_directories(zvp_cca_scenario PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_definitions(zvp_cca_scenario PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                     ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
  # cpu.mode = iss runs the ARM build of the firmware (firmware/arm, cca1s.elf / cca2d.elf).
  if(TARGET zvp_firmware_arm)
    add_dependencies(zvp_cca_scenario zvp_firmware_arm)
  endif()
endif()
if(TARGET zvp_ip_cca_2dtable_sc AND TARGET zvp_ip_axi_dma_sc)
  zvp_scenario(cca2d zvp_cca_scenario zvp_ip_cca_2dtable_sc zvp_ip_axi_dma_sc zvp_opencv)
endif()
if(TARGET zvp_ip_cca_onescan_sc AND TARGET zvp_ip_axi_dma_sc AND TARGET zvp_ip_axis_infra_sc)
  zvp_scenario(cca1s zvp_cca_scenario zvp_ip_cca_onescan_sc zvp_ip_axi_dma_sc zvp_opencv)
endif()
