semiactive_add_test(semiactive_capi_test SOURCES semiactive_capi_test.cpp
                    LIBS semiactive_capi semiactive_io semiactive_test_support)
