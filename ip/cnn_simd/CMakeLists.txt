add_library(zvp_ip_cnn_simd STATIC cnn_layout.cpp cnn_ref.cpp cnn_simd_core.cpp)
target_link_libraries(zvp_ip_cnn_simd PUBLIC zvp_sim)
target_include_directories(zvp_ip_cnn_simd PUBLIC ${CMAKE_SOURCE_DIR})

# SystemC shell and the stream glue of the system of Figure 5.12.
add_library(zvp_ip_cnn_simd_sc STATIC cnn_simd.cpp cnn_stream_glue.cpp cnn_simd_block.cpp)
target_link_libraries(zvp_ip_cnn_simd_sc PUBLIC zvp_ip_cnn_simd zvp_platform)
