semiactive_add_test(vehicle_file_test SOURCES vehicle_file_test.cpp LIBS semiactive_io)
semiactive_add_test(vehicle_json_test SOURCES vehicle_json_test.cpp LIBS semiactive_io)
semiactive_add_test(toml_table_test SOURCES toml_table_test.cpp LIBS semiactive_io)
semiactive_add_test(qp_dump_recorder_test SOURCES qp_dump_recorder_test.cpp
                    LIBS semiactive_io semiactive_ocp_qp_io semiactive_catalogue semiactive_test_support)
semiactive_add_test(ecu_counters_json_test SOURCES ecu_counters_json_test.cpp LIBS semiactive_io)
