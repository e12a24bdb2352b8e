# The C interface: its header is C99, its users may be C programs, so it hands on no C++ compile option.
add_library(semiactive_capi STATIC semiactive.cpp)
target_link_libraries(semiactive_capi PRIVATE semiactive_options semiactive_ecu)
target_include_directories(semiactive_capi PUBLIC ${PROJECT_SOURCE_DIR}/include)
