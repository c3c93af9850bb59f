# Standard-IP scenario: camera -> VDMA S2MM -> frame stores -> VDMA MM2S -> video out.
if(TARGET zvp_ip_video_sc AND TARGET zvp_ip_axi_vdma_sc AND TARGET zvp_ip_axi_timer_sc)
  zvp_scenario(vdma_frames zvp_design)
  target_compile_definitions(vdma_frames PRIVATE ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
endif()

# tests/platform/test_std_ips_sc.cpp uses the shells of the four standard IPs; a build without
# them compiles it to a skipped test (tests/ is configured later, hence the deferred call).
function(zvp_std_ip_test_guard)
  if(TARGET test_std_ips_sc AND NOT (TARGET zvp_ip_axi_vdma_sc AND TARGET zvp_ip_axi_cdma_sc
                                     AND TARGET zvp_ip_axi_timer_sc AND TARGET zvp_ip_axi_dma_sc))
    target_compile_definitions(test_std_ips_sc PRIVATE ZVP_NO_STD_IPS)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL zvp_std_ip_test_guard)
