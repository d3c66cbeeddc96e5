# Tests of the ball detector, stereo triangulation and calibration.
tt_test(tt_detection_tests
  SOURCES ellipse_fit_test.cpp detector_test.cpp detector_config_test.cpp
  DEPS tt_detection)
# Own binary: tt_alloc_counter replaces the global operator new.
tt_test(tt_detection_alloc_tests SOURCES detector_alloc_test.cpp DEPS tt_detection tt_alloc_counter)
tt_test(tt_stereo_tests SOURCES stereo_test.cpp DEPS tt_stereo opencv_calib3d)
