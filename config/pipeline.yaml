# The motion_node ball-to-stroke pipeline (motion_node/pipeline, docs/pipeline.md).
pipeline:
  # No re-planning closer than this to the predicted strike (s): the last
  # plan is executed as is (the arm cannot absorb a late change of its goal).
  commit_time_s: 0.12
  # The stroke starts this long before the strike (s); until then the arm
  # waits at the ready posture and every re-plan starts from rest there.
  approach_time_s: 0.6
  # The last backswing_time_s of the approach is the swing from rest at the
  # backswing posture q_s - qd_s * backswing_time_s / 2 (q_s, qd_s the stroke
  # joint state; docs/pipeline.md): the racket speed at contact has this long
  # to build up, wherever the stroke point is.
  backswing_time_s: 0.3
  # Re-plans while the arm moves start from the executed plan's state this
  # long after the estimate (s): no later than the servo's lead (3 cycles =
  # 9 ms) after the publish, so the servo never samples before the new start.
  replan_delay_s: 0.006
  # Less time than this before the strike (s): the ball is not played.
  min_stroke_time_s: 0.1
  # Landing point (x, y) on the opponent's half, world frame (m).
  target: [-0.8, 0.0]
  # push_block | chop | loop | drive | smash (config/strokes.yaml). The push
  # (about 1.8 m/s racket speed) is what this arm can make over its forehand
  # region; drive and faster patterns exceed the joint speed limits at most
  # stroke points (docs/pipeline.md).
  pattern: push_block
  # Stroke points beyond this fraction of the arm's reach from the shoulder
  # are refused before IK ("not reachable").
  reach_fraction: 0.95
  # Largest 1-sigma of the predicted stroke point (m) worth planning on.
  max_prediction_sigma_m: 0.05
  # Samples per planned trajectory (3 ms each: approach, follow-through, return).
  trajectory_capacity: 1024
