# Fuzz harnesses of the file readers, one LLVMFuzzerTestOneInput each, with their seed corpora from data/.
# Always built: a replay program per harness (any compiler) that runs it on every seed and every saved input
# of fuzz/corpus/<harness>/, a test of the suite (Fuzz.<harness>.CorpusReplay).
# With SEMIACTIVE_FUZZ and clang++ with libFuzzer on the machine: the libFuzzer programs <harness>_fuzzer and
# a bounded run of each in the suite (Fuzz.<harness>.BoundedRun, label fuzz, SEMIACTIVE_FUZZ_SECONDS).
# clang compiles only the harnesses and the readers' sources, instrumented (coverage, AddressSanitizer,
# UBSan), and links them with the project's libraries as the project's compiler built them: the objects
# come before the archives, so the instrumented readers take the place of the archives' copies, and the
# rest (Eigen-heavy numerics a reader's fuzzing cannot reach) is not compiled a second time. Both
# compilers use libstdc++; they must agree on the vector extensions, which set Eigen's alignment.
set(fuzz_harnesses vehicle_file scenario ocp_qp gain_file csv_road crg_road)
set(fuzz_libs_vehicle_file semiactive_io semiactive_model)
set(fuzz_libs_scenario semiactive_sim)
set(fuzz_libs_ocp_qp semiactive_ocp_qp_io)
set(fuzz_libs_gain_file semiactive_observer_design)
set(fuzz_libs_csv_road semiactive_road)
set(fuzz_libs_crg_road semiactive_road)
set(fuzz_seeds_vehicle_file ${PROJECT_SOURCE_DIR}/data/vehicles)
set(fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/data/scenarios ${PROJECT_SOURCE_DIR}/data/study)
set(fuzz_seeds_ocp_qp ${PROJECT_SOURCE_DIR}/data/qp)
set(fuzz_seeds_gain_file ${PROJECT_SOURCE_DIR}/data/observers)
set(fuzz_seeds_csv_road ${PROJECT_SOURCE_DIR}/data/roads)
set(fuzz_seeds_crg_road ${PROJECT_SOURCE_DIR}/data/roads)
# The readers' sources by component (one instrumented object library each) and the ones a harness reaches.
set(fuzz_readers_io io/toml_table.cpp io/vehicle_file.cpp io/json_matrix.cpp)
set(fuzz_readers_model model/vehicle_parameters.cpp)
set(fuzz_readers_road road/csv_road.cpp road/road_segment.cpp road/crg_reader.cpp road/crg_data.cpp
                      road/crg_surface.cpp road/crg_road.cpp)
set(fuzz_readers_ocp_qp_io ocp_qp_io/ocp_qp_json.cpp)
set(fuzz_readers_observer_design observer_design/gain_file.cpp)
set(fuzz_readers_control_setup control_setup/control_setup.cpp)
set(fuzz_readers_sim sim/scenario.cpp sim/fault.cpp)
set(fuzz_reaches_vehicle_file io model)
set(fuzz_reaches_scenario io model road observer_design control_setup sim)
set(fuzz_reaches_ocp_qp ocp_qp_io)
set(fuzz_reaches_gain_file io observer_design)
set(fuzz_reaches_csv_road road)
set(fuzz_reaches_crg_road road)

foreach(harness IN LISTS fuzz_harnesses)
  add_executable(${harness}_fuzz_replay ${harness}_fuzzer.cpp replay_main.cpp)
  target_link_libraries(${harness}_fuzz_replay PRIVATE semiactive_options ${fuzz_libs_${harness}})
  if(SEMIACTIVE_BUILD_TESTS)
    add_test(NAME Fuzz.${harness}.CorpusReplay
             COMMAND ${harness}_fuzz_replay ${fuzz_seeds_${harness}} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
    set_tests_properties(Fuzz.${harness}.CorpusReplay PROPERTIES
                         ENVIRONMENT "SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  endif()
endforeach()

if(NOT SEMIACTIVE_FUZZ)
  return()
endif()

# clang++ with libFuzzer (Debian: clang, libclang-rt-14-dev), checked by building a harness of one line.
find_program(SEMIACTIVE_FUZZ_CLANG NAMES clang++ clang++-14 DOC "clang++ of the libFuzzer programs")
set(fuzz_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
file(MAKE_DIRECTORY ${fuzz_probe_dir})
file(WRITE ${fuzz_probe_dir}/probe.cpp
     "#include <cstddef>\n#include <cstdint>\n"
     "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
set(fuzz_clang_works FALSE)
if(SEMIACTIVE_FUZZ_CLANG)
  execute_process(COMMAND ${SEMIACTIVE_FUZZ_CLANG} -fsanitize=fuzzer,address,undefined probe.cpp -o probe
                  WORKING_DIRECTORY ${fuzz_probe_dir} RESULT_VARIABLE fuzz_probe_status OUTPUT_QUIET ERROR_QUIET)
  if(fuzz_probe_status EQUAL 0)
    set(fuzz_clang_works TRUE)
  endif()
endif()
if(NOT fuzz_clang_works)
  message(STATUS "fuzz: no clang++ with libFuzzer (apt-get install clang libclang-rt-14-dev): "
                 "the bounded fuzz runs are left out, the corpus replays stay")
  return()
endif()

# The vector extensions each compiler enables with the project's flags: Eigen's alignment follows them, so
# objects of the two compilers can share Eigen types only when they agree.
set(fuzz_arch_flags)
set(fuzz_extensions)
if(SEMIACTIVE_NATIVE)
  set(fuzz_arch_flags -march=native)
endif()
foreach(compiler IN ITEMS ${CMAKE_CXX_COMPILER} ${SEMIACTIVE_FUZZ_CLANG})
  execute_process(COMMAND ${compiler} ${fuzz_arch_flags} -dM -E -x c++ /dev/null
                  OUTPUT_VARIABLE macros RESULT_VARIABLE status ERROR_QUIET)
  string(REGEX MATCHALL "__(SSE[0-9_]*|AVX[0-9A-Z_]*|FMA)__" extensions "${macros}")
  list(SORT extensions)
  list(JOIN extensions " " extensions)
  list(APPEND fuzz_extensions "${extensions}")
endforeach()
list(GET fuzz_extensions 0 fuzz_project_extensions)
list(GET fuzz_extensions 1 fuzz_clang_extensions)
if(NOT fuzz_project_extensions STREQUAL fuzz_clang_extensions)
  message(STATUS "fuzz: ${CMAKE_CXX_COMPILER} and ${SEMIACTIVE_FUZZ_CLANG} enable other vector extensions "
                 "(${fuzz_project_extensions} | ${fuzz_clang_extensions}): the bounded fuzz runs are left out")
  return()
endif()

set(SEMIACTIVE_FUZZ_SECONDS 30 CACHE STRING "Length of each bounded libFuzzer run of the test suite [s]")
set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -O1
               -Wno-unknown-warning-option)
set(fuzz_launcher "${CMAKE_CURRENT_SOURCE_DIR}/with_clang.sh ${CMAKE_CXX_COMPILER} ${SEMIACTIVE_FUZZ_CLANG}")
foreach(component IN ITEMS io model road ocp_qp_io observer_design control_setup sim)
  list(TRANSFORM fuzz_readers_${component} PREPEND ${PROJECT_SOURCE_DIR}/src/ OUTPUT_VARIABLE sources)
  add_library(fuzz_readers_${component} OBJECT ${sources})
  target_link_libraries(fuzz_readers_${component} PRIVATE semiactive_${component})
  # The component's own definitions too (io's install layout, observer_design's back end).
  target_compile_definitions(fuzz_readers_${component}
                             PRIVATE $<TARGET_PROPERTY:semiactive_${component},COMPILE_DEFINITIONS>)
  target_compile_options(fuzz_readers_${component} PRIVATE ${fuzz_flags})
  set_target_properties(fuzz_readers_${component} PROPERTIES RULE_LAUNCH_COMPILE "${fuzz_launcher}")
endforeach()

foreach(harness IN LISTS fuzz_harnesses)
  add_executable(${harness}_fuzzer ${harness}_fuzzer.cpp)
  foreach(component IN LISTS fuzz_reaches_${harness})
    target_sources(${harness}_fuzzer PRIVATE $<TARGET_OBJECTS:fuzz_readers_${component}>)
  endforeach()
  target_link_libraries(${harness}_fuzzer PRIVATE semiactive_options ${fuzz_libs_${harness}})
  target_compile_options(${harness}_fuzzer PRIVATE ${fuzz_flags})
  target_link_options(${harness}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${harness}_fuzzer PROPERTIES RULE_LAUNCH_COMPILE "${fuzz_launcher}"
                                                     RULE_LAUNCH_LINK "${fuzz_launcher}")
  list(APPEND fuzzers ${harness}_fuzzer)
  if(SEMIACTIVE_BUILD_TESTS)
    set(seeds ${fuzz_seeds_${harness}})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
      list(APPEND seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
    endif()
    add_test(NAME Fuzz.${harness}.BoundedRun
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${harness}_fuzzer>
                     ${CMAKE_CURRENT_BINARY_DIR}/runs/${harness} ${SEMIACTIVE_FUZZ_SECONDS} ${seeds})
    set_tests_properties(Fuzz.${harness}.BoundedRun PROPERTIES LABELS fuzz
                         ENVIRONMENT "SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  endif()
endforeach()
add_custom_target(fuzzers DEPENDS ${fuzzers})
