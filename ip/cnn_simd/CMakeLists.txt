add_library(zvp_ip_cnn_simd STATIC cnn_layout.cpp cnn_ref.cpp cnn_simd_core.cpp)
target_link_libraries(zvp_ip_cnn_simd PUBLIC zvp_sim)
target_include_directories(zvp_ip_cnn_simd PUBLIC ${CMAKE_SOURCE_DIR})
