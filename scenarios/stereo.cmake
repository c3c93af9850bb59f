# Stereo vision system of thesis chapter 3 (Figure 3.5) and the accuracy study of Table 3.1.
if(TARGET zvp_ip_stereo_sc AND TARGET zvp_ip_stereo_rect_sc AND TARGET zvp_ip_stereo_refine_sc
   AND TARGET zvp_ip_axi_dma_sc AND TARGET zvp_ip_axi_timer_sc AND TARGET zvp_fw_kernels
   AND TARGET zvp_ip_axi_vdma_sc AND TARGET zvp_ip_video_sc AND TARGET zvp_ip_stereo_capture_sc)
  zvp_scenario(stereo zvp_ip_stereo_sc zvp_ip_stereo_rect_sc zvp_ip_stereo_refine_sc
               zvp_ip_axi_dma_sc zvp_ip_axi_timer_sc zvp_ip_axi_vdma_sc zvp_ip_video_sc
               zvp_ip_stereo_capture_sc zvp_fw_kernels zvp_image zvp_opencv)
  target_sources(stereo PRIVATE stereo_camera.cpp ${CMAKE_SOURCE_DIR}/firmware/apps/stereo/stereo_app.cpp
                              ${CMAKE_SOURCE_DIR}/firmware/apps/stereo/stereo_camera_app.cpp)
  target_link_libraries(stereo PRIVATE zvp_design)
  target_compile_definitions(stereo PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                           ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
  # cpu.mode = iss (stereo.source = ddr) runs the ARM build of its firmware (firmware/arm, stereo.elf).
  if(TARGET zvp_firmware_arm)
    add_dependencies(stereo zvp_firmware_arm)
  endif()
endif()
if(TARGET zvp_ip_stereo)
  zvp_scenario(stereo_accuracy zvp_ip_stereo zvp_image)
  target_compile_definitions(stereo_accuracy PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
