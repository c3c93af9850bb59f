add_library(zvp_ip_cca_2dtable STATIC cca_2dtable_core.cpp)
target_link_libraries(zvp_ip_cca_2dtable PUBLIC zvp_sim)
target_include_directories(zvp_ip_cca_2dtable PUBLIC ${CMAKE_SOURCE_DIR})

# SystemC shell.
add_library(zvp_ip_cca_2dtable_sc STATIC cca_2dtable.cpp cca_2dtable_block.cpp)
target_link_libraries(zvp_ip_cca_2dtable_sc PUBLIC zvp_ip_cca_2dtable zvp_platform)
