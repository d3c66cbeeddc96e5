tt_test(tt_geometry_tests SOURCES euler_zyz_test.cpp pose_test.cpp DEPS tt_geometry)
