# The observer's offline design (H2 / D-stability LMIs solved by CSDP when semiactive is built with it,
# the Riccati cross-check) and its gain files.
if(SEMIACTIVE_WITH_CSDP)
  semiactive_add_component(observer_design DEPENDS semiactive_observer semiactive_io nlohmann_json::nlohmann_json
                           PRIVATE_DEPENDS semiactive_files ${CSDP_LIBRARY} ${LAPACK_LIBRARIES} m)
  target_include_directories(semiactive_observer_design PRIVATE ${CSDP_INCLUDE_DIR})
  target_compile_definitions(semiactive_observer_design PRIVATE SEMIACTIVE_WITH_CSDP=1)
else()
  semiactive_add_component(observer_design DEPENDS semiactive_observer semiactive_io nlohmann_json::nlohmann_json
                           PRIVATE_DEPENDS semiactive_files)
  target_compile_definitions(semiactive_observer_design PRIVATE SEMIACTIVE_WITH_CSDP=0)
endif()
