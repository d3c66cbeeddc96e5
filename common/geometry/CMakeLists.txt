# tt_geometry: rotations (ZYZ Euler angles and their rate map), rotation error
# and homogeneous transforms. Header-light, Eigen only, allocation free.
tt_library(tt_geometry
  SOURCES src/euler_zyz.cpp src/pose.cpp
  DEPS Eigen3::Eigen)
