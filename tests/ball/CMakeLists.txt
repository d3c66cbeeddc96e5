# Ball physics, estimation and return-planning tests.
tt_test(tt_ball_tests SOURCES ball_physics_test.cpp DEPS tt_ball tt_core LABELS unit)
tt_test(tt_estimation_tests SOURCES estimator_test.cpp DEPS tt_estimation LABELS unit)
tt_test(tt_estimation_alloc_tests SOURCES estimator_alloc_test.cpp
  DEPS tt_estimation tt_alloc_counter LABELS unit)
tt_test(tt_strike_tests SOURCES strike_test.cpp DEPS tt_strike tt_ball tt_core LABELS unit)
