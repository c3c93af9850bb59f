add_library(zvp_ip_video STATIC video_core.cpp video_image.cpp)
target_link_libraries(zvp_ip_video PUBLIC zvp_sim zvp_image zvp_opencv)

# SystemC side (IIC register slave, config readers).
add_library(zvp_ip_video_sc STATIC video.cpp video_block.cpp)
target_link_libraries(zvp_ip_video_sc PUBLIC zvp_ip_video zvp_platform)
