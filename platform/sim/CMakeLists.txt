add_library(zvp_sim STATIC stats.cpp axis.cpp cycle_engine.cpp config.cpp a9_issue.cpp a9_memory.cpp output_file.cpp timeline.cpp time_series.cpp)
target_include_directories(zvp_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(zvp_sim PUBLIC Boost::program_options nlohmann_json::nlohmann_json)

# Image files (PNG through libpng, PGM/PPM): the scenarios' inputs and outputs.
add_library(zvp_image STATIC image_read.cpp)
target_link_libraries(zvp_image PUBLIC zvp_sim PRIVATE PkgConfig::PNG)
