# Ball physics, serve generation and estimator settings (world frame of
# DESIGN.md section 3, SI units, radians). Loaded by tt::ball::loadBallConfig;
# unknown keys are rejected.

flight:
  # MPI-IS players (RobotLearning/optimpoly, include/player/constants.h).
  gravity: 9.802
  # k_d = rho C_D A / (2 m): C_D 0.47-0.50, rho 1.18-1.29 kg/m^3 gives
  # 0.13-0.15 1/m (DESIGN.md section 5); MPI's 0.1414.
  drag_kd: 0.1414
  # k_m = rho C_L A r / (2 m) with rho 1.18, A = pi 0.02^2, r 0.02, m 2.7 g:
  # 5.5e-3 C_L. C_L about 0.2 at table-tennis spin ratios (Nakashima et al.,
  # 2010) gives 1.1e-3. 0 disables the Magnus term (the paper's model).
  magnus_km: 0.0011
  # RK4 step; event times (table, net, plane) are located exactly inside a step.
  # 5 ms keeps the RK4 error below 1e-6 m over a flight (tests compare with 1e-5 s).
  step_s: 0.005

bounce:
  # linear: the paper's v+ = K v- + b. spin: restitution + Coulomb friction
  # impulse model that also changes spin. The spin law predicts what a
  # spinning ball does at the bounce, which the linear law cannot: on 100
  # real rally balls flown with the world's physics (`tt_rally_sim --serves
  # 100`, session 7) the landing error of the returns fell from 313 to
  # 138 mm median with it (and 67 % returned against 59 %, with the wider
  # max_prediction_sigma_m its less certain early predictions need,
  # pipeline.yaml). Its restitution and friction below are learned online.
  model: spin
  linear:
    # MPI's restitution 0.88 and tangential 0.68 (x), 0.72 (y) (DESIGN.md
    # section 5); b = 0. tools/fit_ball refits these to recorded flights.
    k: [0.68, 0.72, -0.88]
    b: [0.0, 0.0, 0.0]
    # Optional spin_gain (default 0): the spin given by the bounce's friction
    # impulse (hollow sphere: dw = -3/(2r) n x dv_t), scaled: 0 leaves the
    # spin unchanged (the paper), 1 is the impulse's own. Real balls leave
    # the table rolling forward (tools/eval_prediction fits 0.74 on the MPI
    # flights); the paper's model is kept here.
  spin:
    restitution: 0.88
    # ball on table (Nakashima et al., 2010: mu about 0.25).
    friction: 0.25

racket:
  # Racket restitution about 0.78 (DESIGN.md section 5); rubber friction high
  # enough that most strokes end rolling (inverted-rubber measurements 0.3-0.6).
  restitution: 0.78
  friction: 0.4

table:
  # ITTF table and ball (DESIGN.md section 3).
  length: 2.74
  width: 1.525
  net_height: 0.1525
  net_overhang: 0.1525
  ball_radius: 0.02
  floor_z: -0.76

serve:
  # Launch box behind and above the opponent's end line (x < -1.37).
  x: [-1.6, -1.3]
  y: [-0.4, 0.4]
  z: [0.15, 0.40]
  # Launch speed and direction of a typical incoming rally ball / launcher.
  speed: [4.0, 7.5]
  elevation: [-0.05, 0.30]
  azimuth: [-0.12, 0.12]
  # rad/s, > 0 topspin; amateur strokes carry up to ~150 rad/s (~25 rev/s).
  topspin: [-100.0, 100.0]
  sidespin: [-30.0, 30.0]
  stroke_plane_x: 1.25
  # Still at least this high above the surface when it reaches the stroke plane.
  min_height_at_plane: 0.05
  max_attempts: 5000

estimator:
  # Paper section 4.2: vision RMS error below 5 mm.
  measurement_sigma_m: 0.005
  # White acceleration noise density covering unmodelled drag/spin variation.
  # Suited to the simulator, whose model is exact; the real MPI flights need
  # more (tt::ball_fit::realFlightSettings: 0.8, 0.15 and a 4 mm contact
  # height sigma, chosen on their fit split, docs/benchmarks/ball.md).
  accel_noise: 0.3
  # Added to the velocity covariance at each bounce (bounce model spread).
  bounce_velocity_sigma: 0.25
  # Optional bounce_height_sigma_m (default 0): uncertainty of the height
  # where the ball turns at a bounce. 0 suits the simulator, whose contact
  # is exact; real balls deform (the real-flight settings use 0.004).
  # Mahalanobis gate of one observation, chi^2 with 3 dof at 99.9 %.
  gate_chi2: 16.27
  # This many rejected observations in a row restart the track.
  max_consecutive_rejections: 3
  init_velocity_sigma: 3.0
  # Spin prior at track start (mean 0): rally balls carry up to ~150 rad/s.
  # The spin is observable through the Magnus curvature (magnus_km > 0).
  init_spin_sigma: 100.0
  # Spin random walk (rad/s per sqrt(s)): spin decays slowly in flight.
  spin_noise: 5.0
  max_gap_s: 0.1
  stroke_plane_x: 1.25
  prediction_horizon_s: 2.0
  # Slow online estimation of the table bounce across the balls of a day's
  # play (0 off): after each bounce the track saw with 6 observations on both
  # sides, the bounce law (linear k, or the spin law's restitution and, on a
  # sliding bounce, friction) moves this fraction of the way to the measured
  # one, at most 0.15 from the values above. On real balls flown with the
  # world's physics (bench/ball tt_sim_ball_eval) it takes the 200 ms-lead
  # p90 from 38 to 30 mm (docs/benchmarks/ball.md); with the model exact it
  # learns what it already has.
  online_bounce_rate: 0.1
  # Slow online estimation of the drag (0 off): each track's flight before a
  # bounce measures k_D from the speed it loses, and k_D moves this fraction
  # of the way there, within 30 % of drag_kd above. Over 100 real balls
  # flown with the world's k_D 0.1212 it learns 0.1217 from 0.1414.
  online_drag_rate: 0.2
