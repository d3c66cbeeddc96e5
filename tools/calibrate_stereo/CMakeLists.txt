# tt_calibrate_stereo: chessboard stereo calibration -> config/cameras.yaml.
tt_executable(tt_calibrate_stereo SOURCES main.cpp
  DEPS tt_calibration tt_camera opencv_imgcodecs CLI11::CLI11)
