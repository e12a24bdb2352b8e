# optimal-mpc, the offline yardstick of the LPV MPC, solved by IPOPT when semiactive is built with it.
if(SEMIACTIVE_WITH_IPOPT)
  semiactive_add_component(optimal DEPENDS semiactive_control semiactive_io PRIVATE_DEPENDS PkgConfig::IPOPT)
  target_compile_definitions(semiactive_optimal PRIVATE SEMIACTIVE_WITH_IPOPT=1)
else()
  semiactive_add_component(optimal DEPENDS semiactive_control semiactive_io)
  target_compile_definitions(semiactive_optimal PRIVATE SEMIACTIVE_WITH_IPOPT=0)
endif()
