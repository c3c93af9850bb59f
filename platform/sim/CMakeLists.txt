add_library(zvp_sim STATIC stats.cpp axis.cpp cycle_engine.cpp)
target_include_directories(zvp_sim PUBLIC ${CMAKE_SOURCE_DIR})
