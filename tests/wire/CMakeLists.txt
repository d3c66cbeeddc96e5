tt_test(tt_wire_tests
  SOURCES framing_test.cpp clock_sync_test.cpp validation_test.cpp
  DEPS tt_wire
  LABELS unit)
