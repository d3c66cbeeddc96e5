# Ball physics, estimation and return-planning tests.
tt_test(tt_ball_tests SOURCES ball_physics_test.cpp DEPS tt_ball tt_core LABELS unit)
