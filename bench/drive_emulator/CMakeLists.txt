# Figures of the drive emulator (docs/benchmarks/drive_emulator.md).
if(TARGET tt_drive_sim)
  tt_benchmark(tt_drive_sim_bench SOURCES emulator_bench.cpp DEPS tt_drive_sim)
  tt_executable(wakeup_latency_bench SOURCES wakeup_latency_bench.cpp DEPS tt_can CLI11::CLI11)
  tt_executable(drive_response_bench SOURCES drive_response_bench.cpp DEPS tt_drive_sim CLI11::CLI11)
endif()
