set(ecu_libs semiactive_ecu semiactive_hil semiactive_sim semiactive_io semiactive_test_support)
semiactive_add_test(packet_test SOURCES packet_test.cpp LIBS ${ecu_libs})
semiactive_add_test(control_unit_test SOURCES control_unit_test.cpp LIBS ${ecu_libs})
