# Tests of the camera model, synthetic stereo source, capture and vision app.
tt_test(tt_camera_tests SOURCES camera_model_test.cpp stereo_rig_test.cpp
  DEPS tt_camera opencv_calib3d)
