add_library(zvp_ip_axis_infra STATIC axis_infra_core.cpp)
target_link_libraries(zvp_ip_axis_infra PUBLIC zvp_sim)

# Block-design adapters (platform/design/ip_block.h).
add_library(zvp_ip_axis_infra_sc STATIC axis_infra_block.cpp axis_dwidth_converter_block.cpp)
target_link_libraries(zvp_ip_axis_infra_sc PUBLIC zvp_ip_axis_infra zvp_platform)
target_include_directories(zvp_ip_axis_infra_sc PUBLIC ${CMAKE_SOURCE_DIR})
