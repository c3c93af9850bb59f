# Hardware refinement core of the all-hardware stereo variants (thesis 3.2.3 / 3.4.2).
add_library(zvp_ip_stereo_refine STATIC stereo_refine_core.cpp)
target_link_libraries(zvp_ip_stereo_refine PUBLIC zvp_sim zvp_ip_stereo)
target_include_directories(zvp_ip_stereo_refine PUBLIC ${CMAKE_SOURCE_DIR})

# SystemC shell.
add_library(zvp_ip_stereo_refine_sc STATIC stereo_refine.cpp stereo_refine_block.cpp)
target_link_libraries(zvp_ip_stereo_refine_sc PUBLIC zvp_ip_stereo_refine zvp_platform)
