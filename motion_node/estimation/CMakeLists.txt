# tt_estimation: ball state EKF on the physical model, bounce segmentation,
# outlier gating and the stroke-point prediction.
tt_library(tt_estimation
  SOURCES src/linearization.cpp src/stroke_prediction.cpp src/ball_estimator.cpp
  DEPS tt_ball tt_core Eigen3::Eigen)
