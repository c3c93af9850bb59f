# Hardware rectification core of the all-hardware stereo variants (thesis 3.4.2).
add_library(zvp_ip_stereo_rect STATIC stereo_rect_core.cpp)
target_link_libraries(zvp_ip_stereo_rect PUBLIC zvp_sim zvp_fw_kernels)

# SystemC shell.
add_library(zvp_ip_stereo_rect_sc STATIC stereo_rect.cpp stereo_rect_block.cpp)
target_link_libraries(zvp_ip_stereo_rect_sc PUBLIC zvp_ip_stereo_rect zvp_platform)
