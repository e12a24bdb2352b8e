# CSDP (Debian libsdp-dev) solves the observer's LMIs; it is a static or shared C library that needs LAPACK/BLAS.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
find_package(LAPACK REQUIRED)
semiactive_add_component(observer DEPENDS semiactive_model semiactive_io nlohmann_json::nlohmann_json
                         ${CSDP_LIBRARY} ${LAPACK_LIBRARIES} m)
target_include_directories(semiactive_observer PRIVATE ${CSDP_INCLUDE_DIR})
