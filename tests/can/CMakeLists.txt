# CAN bus, CANopen master and servo loop tests.
tt_test(tt_can_tests SOURCES sim_bus_test.cpp candump_log_test.cpp socketcan_bus_test.cpp DEPS tt_can)
tt_test(tt_canopen_tests SOURCES sdo_client_test.cpp canopen_test.cpp DEPS tt_canopen)
tt_test(tt_servo_tests SOURCES servo_unit_test.cpp DEPS tt_servo)
# On the simulated bus with the drive emulator (sim/ is absent in sanitizer builds).
if(TARGET tt_drive_sim)
  tt_test(tt_servo_sim_tests SOURCES servo_sim_test.cpp DEPS tt_servo tt_drive_sim)
endif()
