# tt_detection: the paper's ball detector (enhance, HSV domains, shape-chosen
# area of interest, subpixel edge, robust ellipse fit) with a preallocated
# per-frame path.
tt_library(tt_detection
  SOURCES src/ellipse_fit.cpp src/color_classifier.cpp src/blob_finder.cpp
          src/subpixel_edge.cpp src/detector.cpp src/detector_config.cpp
  DEPS tt_core opencv_core opencv_imgproc Eigen3::Eigen)
