add_library(zvp_ip_axi_timer STATIC axi_timer_core.cpp)
target_link_libraries(zvp_ip_axi_timer PUBLIC zvp_sim)

# SystemC shell.
add_library(zvp_ip_axi_timer_sc STATIC axi_timer.cpp axi_timer_block.cpp)
target_link_libraries(zvp_ip_axi_timer_sc PUBLIC zvp_ip_axi_timer zvp_platform)
