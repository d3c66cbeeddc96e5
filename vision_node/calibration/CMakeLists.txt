# tt_calibration: chessboard stereo calibration (OpenCV) into tt_camera's rig,
# and the table registration that fixes the world frame.
tt_library(tt_calibration
  SOURCES src/stereo_calibration.cpp src/table_registration.cpp
  DEPS tt_camera tt_stereo opencv_core opencv_imgproc opencv_calib3d Eigen3::Eigen)
