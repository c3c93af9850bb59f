# Stereo disparity accelerator of thesis chapter 3: golden algorithm + cycle-stepped core.
add_library(zvp_ip_stereo STATIC stereo_algo.cpp stereo_core.cpp)
target_link_libraries(zvp_ip_stereo PUBLIC zvp_sim)

# SystemC shell.
add_library(zvp_ip_stereo_sc STATIC stereo.cpp stereo_block.cpp)
target_link_libraries(zvp_ip_stereo_sc PUBLIC zvp_ip_stereo zvp_platform)
