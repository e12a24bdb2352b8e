semiactive_add_test(controller_factory_test SOURCES controller_factory_test.cpp
                    LIBS semiactive_catalogue semiactive_io)
