semiactive_add_test(controller_factory_test SOURCES controller_factory_test.cpp
                    LIBS semiactive_catalogue semiactive_io)
semiactive_add_test(replay_law_test SOURCES replay_law_test.cpp LIBS semiactive_catalogue)
semiactive_add_test(law_defaults_test SOURCES law_defaults_test.cpp LIBS semiactive_catalogue semiactive_io)
