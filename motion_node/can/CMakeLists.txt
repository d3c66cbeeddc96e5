# tt_can: CAN frames, the Bus interface, SocketCAN and an in-process bus, and
# candump-format logs.
tt_library(tt_can
  SOURCES src/bus.cpp src/sim_bus.cpp src/socketcan_bus.cpp src/candump_log.cpp
  DEPS tt_core Threads::Threads)
