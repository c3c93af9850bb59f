# The SIMD CNN accelerator system (thesis sections 5.2-5.3) running VGG-16.
if(TARGET zvp_ip_cnn_simd_sc AND TARGET zvp_ip_axi_dma_sc AND TARGET zvp_fw_kernels)
  zvp_scenario(cnn_vgg16 zvp_design zvp_ip_cnn_simd_sc zvp_ip_axi_dma_sc zvp_fw_kernels)
  target_compile_definitions(cnn_vgg16 PRIVATE ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
endif()

# Simulation speed of a full VGG-16 inference beside the plain int8 reference (no SystemC here:
# it runs cnn_vgg16 as a child process).
if(TARGET cnn_vgg16)
  add_executable(cnn_bench cnn_bench.cpp)
  target_link_libraries(cnn_bench PRIVATE zvp_ip_cnn_simd nlohmann_json::nlohmann_json)
  target_compile_definitions(cnn_bench PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(cnn_bench cnn_vgg16)
endif()
