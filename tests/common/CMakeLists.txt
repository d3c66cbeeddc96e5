tt_test(tt_core_tests SOURCES config_test.cpp time_test.cpp log_test.cpp random_test.cpp DEPS tt_core)
tt_test(tt_alloc_counter_tests SOURCES alloc_counter_test.cpp DEPS tt_alloc_counter)
