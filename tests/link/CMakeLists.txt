tt_test(tt_link_unit_tests SOURCES link_unit_test.cpp DEPS tt_link LABELS unit)
tt_test(tt_link_loopback_tests SOURCES loopback_test.cpp DEPS tt_link LABELS integration
        TIMEOUT 120)
tt_test(tt_record_replay_tests SOURCES record_replay_test.cpp DEPS tt_motion_app tt_link
        LABELS integration TIMEOUT 120)
# Two network namespaces + veth (root); runs the real motion_node binary.
if(TARGET motion_node)
  tt_test(tt_link_netns_tests SOURCES netns_test.cpp DEPS tt_link LABELS integration TIMEOUT 120)
  add_dependencies(tt_link_netns_tests motion_node)
endif()
