# tt_core: time, configuration loading and logging setup, used by everything.
tt_library(tt_core
  SOURCES src/time.cpp src/config.cpp src/log.cpp
  DEPS yaml-cpp spdlog::spdlog fmt::fmt Threads::Threads)
