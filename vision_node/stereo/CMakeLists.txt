# tt_stereo: undistortion and triangulation of the two ball centres (linear
# DLT, then reprojection-error refinement), epipolar match check, quality.
tt_library(tt_stereo
  SOURCES src/triangulator.cpp src/stereo_config.cpp
  DEPS tt_camera tt_core Eigen3::Eigen)
