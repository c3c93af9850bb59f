# The block-design builder: elaborates a system described in its config from the IP types of
# the catalog (every IP folder that is built).
add_library(zvp_design STATIC builder.cpp xparameters.cpp ip_catalog.cpp)
target_link_libraries(zvp_design PUBLIC zvp_platform)
target_compile_definitions(zvp_design PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(_ip ${ZVP_IP_LIST})
  if(TARGET zvp_ip_${_ip}_sc)
    target_link_libraries(zvp_design PUBLIC zvp_ip_${_ip}_sc)
    target_compile_definitions(zvp_design PRIVATE ZVP_HAS_IP_${_ip})
  endif()
endforeach()
