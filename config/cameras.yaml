# Default stereo rig: two 640 x 480 colour cameras, hardware-triggered at
# 125 fps (paper, section 4.2), looking down the table from behind the robot.
#
# World frame (DESIGN.md section 3): origin at the centre of the table surface,
# +x toward the robot, +y to the robot's right, +z up; table top z = 0.
#
# Placement and why:
# - Both cameras stand 3.2 m along +x from the table centre (1.83 m behind the
#   robot's end line), 1.6 m above the table top (2.36 m above the floor), so
#   they look over the robot's head and see the whole table, the net and the
#   stroke plane x = 1.25 at once.
# - Left (robot's left, y = -0.9) and right (y = +0.9): baseline 1.8 m. A wide
#   baseline keeps depth accurate at the far end (rays converge at about 20
#   degrees on the opponent's end line, 4.7 m away).
# - Each camera aims at (0.2, -+0.1, 0): slightly toward the other side so the
#   image covers the table corners and the stroke plane with a margin
#   (checked by tt_camera_tests StereoRigTest.DefaultRigCoversTableAndStrokePlane).
# - Focal length 760 px (about a 5.7 mm lens on a 1/3" 7.5 um-pixel sensor;
#   horizontal field of view 45 degrees): the largest that keeps all of that in
#   view. The 40 mm ball is then about 3 px in radius at the far end line and
#   about 7 px at the stroke plane.
# - Distortion: mild barrel of such a lens (k1 = -0.12), a small tangential term
#   and a principal point a few pixels off centre, as a real calibration gives.
#
# Hand-written rigs may give `position` + `look_at` (world points, metres)
# instead of `rotation` + `translation`; tools/ calibration writes the latter
# (p_camera = R p_world + t, R row-major).
cameras:
  left:
    width: 640
    height: 480
    fx: 760.0
    fy: 760.5
    cx: 322.5
    cy: 237.8
    distortion: [-0.12, 0.09, 0.0004, -0.0003, 0.0]
    position: [3.2, -0.9, 1.6]
    look_at: [0.2, 0.1, 0.0]
  right:
    width: 640
    height: 480
    fx: 759.2
    fy: 759.6
    cx: 317.9
    cy: 241.6
    distortion: [-0.118, 0.087, -0.0002, 0.0005, 0.0]
    position: [3.2, 0.9, 1.6]
    look_at: [0.2, -0.1, 0.0]
