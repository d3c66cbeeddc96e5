# tt_can: CAN frames, the Bus interface, SocketCAN and an in-process bus, and
# candump-format logs.
tt_library(tt_can
  SOURCES src/bus.cpp src/sim_bus.cpp src/socketcan_bus.cpp src/tx_batch_bus.cpp src/candump_log.cpp
  DEPS tt_core Threads::Threads)

# can_record: candump -L in bursts (one recvmmsg per 64 frames), for the vcan
# test under user-mode Linux where candump's per-frame system calls are costly.
tt_executable(can_record SOURCES tools/can_record.cpp DEPS tt_can CLI11::CLI11)
