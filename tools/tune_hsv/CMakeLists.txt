# tt_tune_hsv: HSV histogram of the ball pixels on sample frames, suggested
# thresholds for config/vision.yaml, and a PNG plot (gnuplot).
if(TARGET tt_synthetic_stereo)
  tt_executable(tt_tune_hsv SOURCES main.cpp hsv_histogram.cpp
    DEPS tt_detection tt_synthetic_stereo tt_camera opencv_imgproc opencv_imgcodecs CLI11::CLI11)
  target_compile_definitions(tt_tune_hsv PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
endif()
