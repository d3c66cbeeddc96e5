# tt_wire: framing, validation rules and clock-offset arithmetic; no I/O, so
# it is unit-testable and fuzzable.
tt_library(tt_wire
  SOURCES src/framing.cpp src/observation.cpp src/clock_sync.cpp src/validation.cpp
          src/envelope_parser.cpp
  DEPS tt_core tt_proto)
