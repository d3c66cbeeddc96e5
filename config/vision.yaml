# Vision parameters: the ball detector (tt_detection) and the stereo
# triangulation checks (tt_stereo). Pixels and 8-bit digital numbers (DN);
# hue in OpenCV's 8-bit scale [0, 180). Tune the segmentation with
# tt_tune_hsv on sample frames (docs/vision_detection.md).
detector:
  # Full-frame (re)acquisition looks at every 2nd pixel of every 2nd row; a
  # ball of radius >= 3 px still covers >= 7 grid cells.
  acquire_stride: 2
  # With a predicted position, search a full frame when the ROI is empty.
  fallback_full_frame: true
  # Largest frame accepted; buffers are preallocated for it.
  max_width: 1280
  max_height: 1024
  segmentation:
    # Enhancement in RGB: per-channel gains (white balance), b' = min(255, g_b b).
    gain_bgr: [1.0, 1.0, 1.0]
    # Orange ball: hue 5..25 (10..50 degrees), strongly saturated, not dark.
    # For a white ball set use_hue false, sat_max ~60, val_min ~170 and
    # signal_weights_bgr [0.333, 0.333, 0.333].
    use_hue: true
    hue_min: 5
    hue_max: 25
    sat_min: 120
    sat_max: 255
    val_min: 90
    val_max: 255
    # Edge signal w . (b, g, r): red minus blue separates orange from the
    # blue table, the green/grey floor and skin (skin is rejected by sat_min).
    signal_weights_bgr: [-1.0, 0.0, 1.0]
    # Contrast domain: the signal must reach this (DN) for a ball pixel.
    signal_min: 60.0
  shape:
    # Ball radius in pixels over the working range (f ~ 800 px, 40 mm ball,
    # 1.2 m .. 6 m from the cameras: 2.7 .. 13 px; margin both ways).
    min_radius_px: 2.5
    max_radius_px: 30.0
    # With a predicted radius r: accept r (1 +- 0.4).
    radius_tolerance: 0.4
    # Blobs: sqrt(minor/major second-moment eigenvalue); motion blur of a few
    # radii at 10 m/s still passes.
    min_axis_ratio: 0.45
    # Blob area over the area of its moment-equivalent ellipse.
    min_fill: 0.75
    max_candidates: 4
  edge:
    # Rays cast from the blob centre, sampled bilinearly every step_px; the
    # edge is where the signal crosses halfway between the ball and the
    # background. Second pass: both levels are taken rim_offset_px inside and
    # outside the first fit's rim on each ray, so the shaded (darker) side of
    # the ball keeps its own, lower level and is not pulled inward.
    rays: 64
    rim_offset_px: 1.5
    step_px: 0.25
    # Inside minus background of the edge signal along a ray (DN).
    min_contrast: 25.0
    min_points: 16
  fit:
    max_iterations: 20
    # Tukey biweight cut-off, in MAD standard deviations.
    tukey_c: 4.685
    # Rejects an ellipse whose inlier RMS distance exceeds this (px).
    max_rms_px: 0.6
    min_inlier_fraction: 0.5
    # Share of the pixels inside 0.7 x the fitted radius that must pass the
    # segmentation: the ball's core is ball-coloured, a ring of clutter is not.
    min_core_fill: 0.5
stereo:
  # A pair is a match only if the undistorted centres lie this close to each
  # other's epipolar lines (px, symmetric distance).
  max_epipolar_px: 2.0
  # Reject a triangulated point whose refined RMS reprojection residual exceeds this (px).
  max_reprojection_px: 1.5
  # Gauss-Newton iterations refining the linear (DLT) point.
  refine_iterations: 10
  # Ball radius (m) and the largest relative difference between a camera's
  # detected image radius and the one expected at the triangulated distance:
  # a round orange object of the wrong size for its depth is not the ball.
  ball_radius_m: 0.02
  max_radius_error: 0.35
  # Points must be in front of both cameras, inside this working volume
  # (world, m): above the floor's orange mat, in front of the back wall.
  min_world: [-3.0, -2.5, -0.3]
  max_world: [4.0, 2.5, 3.0]
