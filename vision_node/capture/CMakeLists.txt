# tt_capture: camera sources behind one interface (live V4L2, recorded
# sequences; the synthetic one lives in sim/synthetic_stereo) and stereo pair
# assembly.
tt_library(tt_capture
  SOURCES src/pair_assembler.cpp src/recording.cpp src/live_source.cpp src/capture_config.cpp
  DEPS tt_core tt_camera opencv_core opencv_imgcodecs opencv_videoio fmt::fmt)
