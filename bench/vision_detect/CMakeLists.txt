# Processing time per stereo pair (ROI tracking, full-frame acquisition, a
# plain OpenCV pipeline) and 3D accuracy on the synthetic serves. Needs the
# synthetic stereo source (sim/), absent when tools are not built.
if(TARGET tt_synthetic_stereo)
  tt_executable(tt_vision_detect_bench SOURCES vision_detect_bench.cpp
    DEPS tt_detection tt_stereo tt_synthetic_stereo tt_ball opencv_imgproc CLI11::CLI11)
  target_include_directories(tt_vision_detect_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/vision_detect)
  target_compile_definitions(tt_vision_detect_bench PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
endif()
