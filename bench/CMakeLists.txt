# One benchmark program per file bench/<name>_bench.cpp, each linked against the whole library.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  semiactive_add_benchmark(${name} SOURCES ${source} LIBS semiactive)
endforeach()
