tt_test(tt_wire_tests
  SOURCES framing_test.cpp clock_sync_test.cpp validation_test.cpp
  DEPS tt_wire
  LABELS unit)
# Separate binary: tt_alloc_counter replaces the global operator new.
tt_test(tt_wire_alloc_tests SOURCES wire_alloc_test.cpp DEPS tt_wire tt_alloc_counter LABELS unit)
