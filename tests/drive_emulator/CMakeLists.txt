# Tests of the drive emulator (sim/drive_emulator). sim/ is not built in the
# sanitizer flavour, so everything here depends on its target existing.
if(TARGET tt_drive_sim)
  tt_test(tt_drive_sim_tests
    SOURCES
      object_dictionary_test.cpp
      sdo_server_test.cpp
      power_state_machine_test.cpp
      joint_dynamics_test.cpp
    DEPS tt_drive_sim)
endif()
