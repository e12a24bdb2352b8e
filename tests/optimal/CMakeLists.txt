if(SEMIACTIVE_WITH_IPOPT)
  semiactive_add_test(optimal_mpc_test SOURCES optimal_mpc_test.cpp
                      LIBS semiactive_optimal semiactive_io semiactive_test_support)
endif()
