# The SIMD CNN accelerator system (thesis sections 5.2-5.3) running VGG-16.
if(TARGET zvp_ip_cnn_simd_sc AND TARGET zvp_ip_axi_dma_sc AND TARGET zvp_fw_kernels)
  zvp_scenario(cnn_vgg16 zvp_ip_cnn_simd_sc zvp_ip_axi_dma_sc zvp_fw_kernels)
endif()
