tt_test(tt_core_tests SOURCES config_test.cpp time_test.cpp log_test.cpp DEPS tt_core)
