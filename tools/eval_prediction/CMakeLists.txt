# tt_eval_prediction: prediction error vs lead time on recorded flights.
tt_executable(tt_eval_prediction SOURCES src/main.cpp DEPS tt_ball_fit CLI11::CLI11)
target_compile_definitions(tt_eval_prediction PRIVATE
  TT_CONFIG_DIR="${TT_CONFIG_DIR}" TT_SHARED_DATA_DIR="${TT_SHARED_DATA_DIR}")
