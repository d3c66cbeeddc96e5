# tt_register_table: the world frame from table corners seen by both cameras.
tt_executable(tt_register_table SOURCES main.cpp DEPS tt_calibration tt_camera tt_core CLI11::CLI11)
