# tt_ball: ball flight (gravity, drag, Magnus), table bounce and racket
# rebound models, event-located trajectory simulation and the serve generator.
tt_library(tt_ball
  SOURCES src/flight_model.cpp src/bounce_model.cpp src/racket_model.cpp src/trajectory.cpp
          src/serve.cpp src/config.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS tt_core)
