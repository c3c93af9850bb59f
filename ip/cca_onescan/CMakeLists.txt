add_library(zvp_ip_cca_onescan STATIC cca_onescan_types.cpp cca_onescan_model.cpp
                                      cca_onescan_core.cpp)
target_include_directories(zvp_ip_cca_onescan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zvp_ip_cca_onescan PUBLIC zvp_sim)

# SystemC shell.
add_library(zvp_ip_cca_onescan_sc STATIC cca_onescan.cpp cca_onescan_block.cpp)
target_link_libraries(zvp_ip_cca_onescan_sc PUBLIC zvp_ip_cca_onescan zvp_platform)
target_include_directories(zvp_ip_cca_onescan_sc PUBLIC ${CMAKE_SOURCE_DIR})
