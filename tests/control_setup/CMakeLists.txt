semiactive_add_test(control_setup_test SOURCES control_setup_test.cpp
                    LIBS semiactive_control_setup semiactive_sim)
