add_library(zvp_ip_iim STATIC iim_core.cpp iim_sw.cpp)
target_link_libraries(zvp_ip_iim PUBLIC zvp_sim)
target_include_directories(zvp_ip_iim PUBLIC ${CMAKE_SOURCE_DIR})

# SystemC shell.
add_library(zvp_ip_iim_sc STATIC iim.cpp iim_block.cpp)
target_link_libraries(zvp_ip_iim_sc PUBLIC zvp_ip_iim zvp_platform)
