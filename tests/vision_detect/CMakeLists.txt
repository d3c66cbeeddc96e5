# Tests of the ball detector, stereo triangulation and calibration.
tt_test(tt_detection_tests
  SOURCES ellipse_fit_test.cpp detector_test.cpp detector_config_test.cpp
  DEPS tt_detection)
# Own binary: tt_alloc_counter replaces the global operator new.
tt_test(tt_detection_alloc_tests SOURCES detector_alloc_test.cpp DEPS tt_detection tt_alloc_counter)
tt_test(tt_stereo_tests SOURCES stereo_test.cpp DEPS tt_stereo opencv_calib3d)
tt_test(tt_calibration_tests SOURCES table_registration_test.cpp DEPS tt_calibration)
# Real images from the opencv-doc package (skips cleanly without it); slowish.
tt_test(tt_calibration_opencv_tests SOURCES stereo_calibration_test.cpp DEPS tt_calibration
  opencv_imgcodecs LABELS integration)
# sim/ is absent in the sanitizer build.
if(TARGET tt_synthetic_stereo)
  tt_test(tt_vision_detect_sequence_tests SOURCES synthetic_recall_test.cpp
    DEPS tt_detection tt_stereo tt_synthetic_stereo tt_ball LABELS integration TIMEOUT 600)
endif()
