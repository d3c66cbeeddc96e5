# CAN bus, CANopen master and servo loop tests.
tt_test(tt_can_tests SOURCES sim_bus_test.cpp candump_log_test.cpp socketcan_bus_test.cpp DEPS tt_can)
tt_test(tt_canopen_tests SOURCES sdo_client_test.cpp canopen_test.cpp DEPS tt_canopen)
