# The motion_node ball-to-stroke pipeline (motion_node/pipeline, docs/pipeline.md).
pipeline:
  # No re-planning closer than this to the predicted strike (s): the last
  # plan is executed as is (the arm cannot absorb a late change of its goal).
  commit_time_s: 0.12
  # The stroke starts at most this long before the strike (s); until then
  # the arm waits at rest and every re-plan starts from rest there. A real
  # ball is first predicted sharply enough 0.5-0.8 s before it arrives: the
  # whole of that time is given to far strokes.
  approach_time_s: 1.0
  # The swing from rest at the backswing posture q_s - qd_s * tau / 2 (q_s,
  # qd_s the stroke joint state) lasts tau, chosen per stroke by the posture
  # search (posture: below); this is the fixed-choice default (docs/pipeline.md).
  backswing_time_s: 0.3
  # Re-plans while the arm moves start from the executed plan's state this
  # long after the estimate (s): no later than the servo's lead (3 cycles =
  # 9 ms) after the publish, so the servo never samples before the new start.
  replan_delay_s: 0.006
  # Less time than this before the strike (s): the ball is not played.
  min_stroke_time_s: 0.1
  # strategy: per ball, the policy of config/strategy.yaml picks the pattern
  # and the target from what the ball brings and what the arm can make;
  # fixed: always `pattern` at `target` (for tests and comparisons).
  choice: strategy
  strategy: strategy.yaml
  # With choice fixed: the landing point (x, y) on the opponent's half (m)...
  target: [-0.8, 0.0]
  # ... and the pattern: push_block | chop | loop | drive | smash (config/strokes.yaml).
  pattern: push_block
  # Where along the predicted path the ball is struck (after its bounce on
  # the robot's half). window: the planner picks among `planes` planes
  # x = const from x_first to x_last the one whose stroke uses the least of
  # the joint limits (the paper's virtual hitting plane, chosen per ball);
  # fixed_plane: the estimator's plane of ball.yaml only (the paper's 1.25 m).
  # The shoulder is at x = 1.5 m, the table's end at 1.37 m.
  hitting:
    mode: window
    x_first: 1.05
    x_last: 1.55
    planes: 6
    # The ball centre must be at least this far above the table surface at
    # contact (m): the racket face (75 mm radius) then clears the table.
    min_ball_height_m: 0.1
  # Candidate (plane, pattern) evaluations per observation: each is a return
  # plan and a posture search (about 0.1-0.3 ms); the search resumes at the
  # next observation, so the run-loop thread never holds a ball for long.
  # 6 returned 40 % of 100 real balls where 3 returned 37 % (tt_rally_sim).
  evaluations_per_observation: 6
  # Racket, forearm and upper arm keep this far from the table, the net and
  # the torso over every 3 ms sample of a stroke (m).
  collision_margin_m: 0.02
  # The postures the arm waits in between balls; a stroke returns to the one
  # nearest its contact posture (with one, always to it). At start-up the arm
  # moves from robot.yaml's ready to the first.
  # One home posture in front of the body: racket at (1.25, -0.20, 0.40) m,
  # face toward the opponent, 16 % of each joint range from its stops. Found
  # by `tt_rally_sim --ready-search --serves 100 --seed 7` (139 candidate
  # postures, each alone, ranked by the balls a perfectly predicted stroke
  # can play from rest there: 44 of 100; robot.yaml's forehand ready 22,
  # the session-5 backhand posture 41). Closed loop on other balls
  # (`tt_rally_sim --serves 100 --seed 20261213`, with session 6's ball
  # model): 57 of 99 reachable returned, where the forehand ready (with the
  # backhand as second) returned 33 and the backhand as first 52. Two postures, forehand [1.034, -0.2248,
  # 1.108, 1.329, 0.9405, 1.123, 0.5444] and backhand [-1.4772, 0.4554,
  # 0.4903, 1.4221, -0.7472, -0.8342, -0.5975], leave the arm on the side of
  # its last stroke, where the next ball is often out of reach in time.
  ready_postures:
    - name: home
      joints: [-0.9918, 0.1909, 0.3680, 2.0343, 1.0558, 0.9257, 1.3079]
  # With a value > 0 the side is picked once a prediction of the hitting
  # point is this sharp (1-sigma, m), and the arm moves to the ready posture
  # nearest to it before the stroke is planned. Off (0): measured on 100 real
  # balls, picking at 0.15 m returned 32 % where returning after each stroke
  # to the ready posture nearest its contact posture returned 37 %: a stroke
  # planned from a moving repositioning is slower than one from rest.
  side_choice_sigma_m: 0.0
  # The search for the posture at contact (motion_node/kinematics/stroke_posture.hpp):
  # face rolls about the normal and arm angles tried per interval, the share of
  # the joint speed and acceleration limits a stroke may plan with (1.0
  # returned 45 % of 100 real balls where 0.95 returned 40 %, but over 500
  # balls its strokes drove the shoulder-yaw drive past its I2t current limit
  # once (EMCY 0x2310, config/drive_emulator.yaml), and the quick stop let the
  # hand touch the torso: 0.95 leaves the drives their thermal margin),
  # the swing's duration bounds, and the weight of the
  # distance to the position limits.
  posture:
    roll_samples: 12
    psi_samples: 4
    limit_use: 0.95
    min_backswing_time_s: 0.12
    max_backswing_time_s: 0.35
    limit_distance_weight: 0.2
  # Stroke points beyond this fraction of the arm's reach from the shoulder
  # are refused before IK ("not reachable").
  reach_fraction: 0.95
  # Largest 1-sigma of the predicted stroke point (m) worth planning on: an
  # early plan starts the arm moving, and the re-plans correct it. With
  # ball.yaml's spin bounce law the prediction before the bounce carries the
  # spin's uncertainty: 0.1 returned 41 of 99 real balls, 0.2 63, 0.35 66,
  # 0.6 67 (`tt_rally_sim --serves 100`, session 7).
  max_prediction_sigma_m: 0.35
  # The joint stroke (motion_node/kinematics/joint_stroke.hpp): the
  # follow-through to rest after contact (s); the return to the ready posture
  # takes return_time_margin times its shortest duration, at least
  # min_return_time_s; limit_use of the speed and acceleration limits is what
  # every 3 ms sample is checked against; the jerk bound of the time-optimal
  # approach is jerk_per_acceleration times the acceleration limit (1/s).
  # A gentle return (margin 2: a quarter of the acceleration) leaves the
  # shoulder drives their heat budget: with 1.15 a 50-ball main job tripped
  # the shoulder-yaw drive's I2t limit (EMCY 0x2310) at ball 40.
  stroke:
    follow_through_time_s: 0.25
    min_return_time_s: 0.3
    return_time_margin: 2.0
    limit_use: 1.0
    jerk_per_acceleration: 100.0
  # Samples per planned trajectory (3 ms each: approach, follow-through, return).
  trajectory_capacity: 2048
