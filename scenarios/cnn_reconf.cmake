# The reconfigurable CNN accelerator system on the XCZU9EG (thesis section 5.4).
if(TARGET zvp_ip_cnn_reconf_sc AND TARGET zvp_ip_axi_dma_sc)
  zvp_scenario(cnn_reconf zvp_design zvp_ip_cnn_reconf_sc zvp_ip_axi_dma_sc)
endif()
if(TARGET zvp_ip_cnn_reconf)
  zvp_scenario(cnn_reconf_dse zvp_ip_cnn_reconf zvp_image zvp_opencv)
endif()
