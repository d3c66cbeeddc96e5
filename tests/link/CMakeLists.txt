tt_test(tt_link_unit_tests SOURCES link_unit_test.cpp DEPS tt_link LABELS unit)
tt_test(tt_link_loopback_tests SOURCES loopback_test.cpp DEPS tt_link LABELS integration
        TIMEOUT 120)
