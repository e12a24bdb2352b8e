# Fuzz harnesses of the file readers, one LLVMFuzzerTestOneInput each, with their seed corpora from data/.
# Always built: a replay program per harness (any compiler) that runs it on every seed and every saved input
# of fuzz/corpus/<harness>/, a test of the suite. With SEMIACTIVE_FUZZ (clang only: `make fuzz` configures
# build-fuzz so): the libFuzzer programs <harness>_fuzzer, with AddressSanitizer and UBSan. Only the readers'
# sources are instrumented (coverage and sanitizers): the rest of the libraries (Eigen-heavy numerics) would
# take most of an hour to compile so and add nothing a reader's fuzzing can reach.
set(fuzz_harnesses vehicle_file scenario ocp_qp gain_file csv_road)
set(fuzz_libs_vehicle_file semiactive_io semiactive_model)
set(fuzz_libs_scenario semiactive_sim)
set(fuzz_libs_ocp_qp semiactive_solver)
set(fuzz_libs_gain_file semiactive_observer_design)
set(fuzz_libs_csv_road semiactive_road)
set(fuzz_seeds_vehicle_file ${PROJECT_SOURCE_DIR}/data/vehicles)
set(fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/data/scenarios ${PROJECT_SOURCE_DIR}/data/study)
set(fuzz_seeds_ocp_qp ${PROJECT_SOURCE_DIR}/data/qp)
set(fuzz_seeds_gain_file ${PROJECT_SOURCE_DIR}/data/observers)
set(fuzz_seeds_csv_road ${PROJECT_SOURCE_DIR}/data/roads)

if(SEMIACTIVE_FUZZ)
  set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  foreach(source IN ITEMS io/toml_table.cpp io/vehicle_file.cpp io/json_matrix.cpp model/vehicle_parameters.cpp
                          road/csv_road.cpp road/road_segment.cpp solver/ocp_qp_json.cpp observer_design/gain_file.cpp
                          sim/scenario.cpp sim/fault.cpp)
    get_filename_component(folder ${PROJECT_SOURCE_DIR}/src/${source} DIRECTORY)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/${source} DIRECTORY ${folder}
                                PROPERTIES COMPILE_OPTIONS "${fuzz_flags}")
  endforeach()
endif()

foreach(harness IN LISTS fuzz_harnesses)
  add_executable(${harness}_fuzz_replay ${harness}_fuzzer.cpp replay_main.cpp)
  target_link_libraries(${harness}_fuzz_replay PRIVATE semiactive_options ${fuzz_libs_${harness}})
  if(SEMIACTIVE_BUILD_TESTS)
    add_test(NAME Fuzz.${harness}.CorpusReplay
             COMMAND ${harness}_fuzz_replay ${fuzz_seeds_${harness}} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
    set_tests_properties(Fuzz.${harness}.CorpusReplay PROPERTIES
                         ENVIRONMENT "SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  endif()
  if(SEMIACTIVE_FUZZ)
    add_executable(${harness}_fuzzer ${harness}_fuzzer.cpp)
    target_link_libraries(${harness}_fuzzer PRIVATE semiactive_options ${fuzz_libs_${harness}})
    target_compile_options(${harness}_fuzzer PRIVATE ${fuzz_flags})
    target_link_options(${harness}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    list(APPEND fuzzers ${harness}_fuzzer)
  endif()
endforeach()
if(SEMIACTIVE_FUZZ)
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()
