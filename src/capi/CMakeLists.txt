# The C interface: its header is C99, its users may be C programs, so it hands on no C++ compile option.
add_library(semiactive_capi STATIC semiactive.cpp)
set_target_properties(semiactive_capi PROPERTIES EXPORT_NAME capi)
target_link_libraries(semiactive_capi PRIVATE semiactive_options semiactive_control_setup)
target_include_directories(semiactive_capi PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS semiactive_capi EXPORT semiactiveTargets)
