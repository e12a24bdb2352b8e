semiactive_add_test(ecu_server_test SOURCES ecu_server_test.cpp
                    LIBS semiactive_ecu_link semiactive_hil semiactive_sim semiactive_io semiactive_test_support)
