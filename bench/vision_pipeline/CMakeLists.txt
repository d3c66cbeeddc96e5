# Table-printing benchmark of the vision pipeline on the synthetic source
# (accuracy vs truth, link latency, render time); needs sim/.
if(TARGET tt_synthetic_stereo)
  tt_executable(tt_vision_pipeline_bench SOURCES vision_pipeline_bench.cpp
    DEPS tt_vision_app tt_link CLI11::CLI11 fmt::fmt)
  target_compile_definitions(tt_vision_pipeline_bench PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
endif()
