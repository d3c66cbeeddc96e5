# Servo loop figures (docs/benchmarks/can.md).
if(TARGET tt_drive_sim)
  tt_benchmark(servo_cycle_bench SOURCES servo_cycle_bench.cpp DEPS tt_servo tt_drive_sim)
  tt_executable(servo_timing SOURCES servo_timing.cpp DEPS tt_servo tt_drive_sim CLI11::CLI11 fmt::fmt)
  target_compile_definitions(servo_timing PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
endif()
