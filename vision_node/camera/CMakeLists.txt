# tt_camera: calibrated camera model (OpenCV conventions), stereo rig and its
# YAML form (config/cameras.yaml).
tt_library(tt_camera
  SOURCES src/camera_model.cpp src/stereo_rig.cpp src/opencv_interop.cpp
  DEPS tt_core Eigen3::Eigen opencv_core opencv_calib3d)
