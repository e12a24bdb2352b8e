# The real-time core (model, solver, control, observer, ecu: the control unit) names no I/O in its public
# headers: no JSON or TOML library, no <fstream>, no socket header, no header of a library above it. The
# first test checks the source tree's headers, the second that the check fails when one does.
set(core_folders model solver control observer ecu)
# No exception: ocp-qp/1 reading and writing is the library ocp_qp_io, above the solver.
set(core_header_exceptions "")
add_test(NAME CoreHeaders.NameNoIoJsonTomlOrSocket
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include "-DFOLDERS=${core_folders}"
                 "-DCORE=${core_folders}" "-DEXCEPTIONS=${core_header_exceptions}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_headers.cmake)
add_test(NAME CoreHeaders.CheckFailsOnAHeaderThatIncludesIo
         COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/check_core_headers.cmake
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/offence -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fails_on_offence.cmake)
