add_library(zvp_ip_cnn_reconf STATIC cnn_reconf_convmac.cpp cnn_reconf_core.cpp cnn_reconf_dots.cpp
                                     cnn_reconf_layout.cpp)
target_link_libraries(zvp_ip_cnn_reconf PUBLIC zvp_sim zvp_ip_cnn_simd)
target_include_directories(zvp_ip_cnn_reconf PUBLIC ${CMAKE_SOURCE_DIR})

# SystemC shell (the PL part of the system of Figure 5.16).
add_library(zvp_ip_cnn_reconf_sc STATIC cnn_reconf.cpp cnn_reconf_block.cpp)
target_link_libraries(zvp_ip_cnn_reconf_sc PUBLIC zvp_ip_cnn_reconf zvp_platform)
