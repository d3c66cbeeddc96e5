# Tests of the camera model, capture (pairing, recordings, live-device errors),
# the synthetic stereo source and the vision app.
tt_test(tt_camera_tests SOURCES camera_model_test.cpp stereo_rig_test.cpp
  DEPS tt_camera opencv_calib3d)
tt_test(tt_capture_tests SOURCES pair_assembler_test.cpp recording_test.cpp live_source_test.cpp
  DEPS tt_capture)
tt_test(tt_capture_alloc_tests SOURCES pair_assembler_alloc_test.cpp
  DEPS tt_capture tt_alloc_counter)
# sim/ is absent in the sanitizer build.
if(TARGET tt_synthetic_stereo)
  tt_test(tt_synthetic_stereo_tests SOURCES synthetic_stereo_test.cpp
    DEPS tt_synthetic_stereo opencv_imgproc LABELS integration)
endif()
# The vision_node job end to end; needs the synthetic source from sim/.
if(TARGET tt_synthetic_stereo)
  tt_test(tt_vision_app_tests SOURCES vision_app_test.cpp
    DEPS tt_vision_app tt_link LABELS integration TIMEOUT 600)
endif()
